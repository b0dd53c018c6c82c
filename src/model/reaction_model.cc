#include "model/reaction_model.h"
#include "model/model.h"

#include <vector>

#include "model/rotation.h"

namespace basereact {

Wrench ReactionModel::Predict(const Eigen::VectorXd& qdd_a) const {
  Eigen::Matrix<double, 6, 1> w = B * qdd_a + w0;
  Wrench out;
  out.force = w.head<3>();
  out.moment = w.tail<3>();
  return out;
}

Wrench ReactionAt(const mjModel* m, mjData* d, const ArmIndex& arm, const Eigen::VectorXd& qacc) {
  mju_copy(d->qacc, qacc.data(), m->nv);
  // runs mj_rnePostConstraint for the force/torque sensors
  MujocoGuarded("mj_sensorAcc", [&] { mj_sensorAcc(m, d); });
  return MeasuredReaction(d, arm);
}

namespace {

// The mount's force/torque sensor pair as mj_sensorAcc computes it (MuJoCo 2.2.2: the site
// body's cfrc_int moved to the site and rotated into its frame, mju_transformSpatial) from
// d's current cfrc_int, i.e. without rerunning mj_rnePostConstraint; false (nothing written)
// where mj_sensorAcc would do more (sensors disabled, a cutoff on the pair).
bool MountSensorsFromCurrentForces(const mjModel* m, mjData* d, const ArmIndex& arm) {
  if (m->opt.disableflags & mjDSBL_SENSOR) return false;
  for (int i = 0; i < m->nsensor; ++i) {
    const bool pair = m->sensor_adr[i] == arm.force_adr || m->sensor_adr[i] == arm.torque_adr;
    if (pair && (m->sensor_cutoff[i] > 0 || m->sensor_objid[i] != arm.mount_site)) return false;
  }
  const int site = arm.mount_site, body = m->site_bodyid[site], root = m->body_rootid[body];
  mjtNum tmp[6];
  mju_transformSpatial(tmp, d->cfrc_int + 6 * body, 1, d->site_xpos + 3 * site,
                       d->subtree_com + 3 * root, d->site_xmat + 9 * site);
  mju_copy3(d->sensordata + arm.force_adr, tmp + 3);
  mju_copy3(d->sensordata + arm.torque_adr, tmp);
  return true;
}

// MuJoCo's mju_mulInertVec (not exported by 2.2.2): the spatial momentum [angular about the
// com-based frame's origin; linear] of the inertia i (com-based layout: Ixx Iyy Izz Ixy Ixz Iyz,
// m c, m) moving with the spatial velocity v = [w; velocity of the origin].
void MulInertVec(const mjtNum* i, const mjtNum* v, mjtNum* res) {
  res[0] = i[0] * v[0] + i[3] * v[1] + i[4] * v[2] - i[8] * v[4] + i[7] * v[5];
  res[1] = i[3] * v[0] + i[1] * v[1] + i[5] * v[2] + i[8] * v[3] - i[6] * v[5];
  res[2] = i[4] * v[0] + i[5] * v[1] + i[2] * v[2] - i[7] * v[3] + i[6] * v[4];
  res[3] = i[8] * v[1] - i[7] * v[2] + i[9] * v[3];
  res[4] = i[6] * v[2] - i[8] * v[0] + i[9] * v[4];
  res[5] = i[7] * v[0] - i[6] * v[1] + i[9] * v[5];
}

}  // namespace

void ArmMomentumColumns(const mjModel* m, const mjData* d, const ArmIndex& arm,
                        Eigen::Matrix<double, 6, Eigen::Dynamic>* arm_cols,
                        Eigen::Matrix<double, 6, 6>* base_cols) {
  // composite inertias of the arm's bodies (link1 subtree), com-based frame: children are
  // numbered after their parents, so one pass from the last body accumulates every subtree
  const int link1 = arm.link1_body;
  thread_local std::vector<mjtNum> composite;  // per-thread buffer (nbody x 10)
  composite.assign(10 * m->nbody, 0);
  for (int b = link1; b < m->nbody; ++b) {
    if (InSubtree(m, b, link1)) mju_copy(&composite[10 * b], d->cinert + 10 * b, 10);
  }
  for (int b = m->nbody - 1; b > link1; --b) {
    if (InSubtree(m, b, link1))
      mju_addTo(&composite[10 * m->body_parentid[b]], &composite[10 * b], 10);
  }
  // column of dof j: minus the momentum [p; L_O] of the arm bodies dof j moves, at unit qdd_j
  // (velocity-independent part): those in body_j's subtree when body_j is an arm body, the whole
  // arm when the dof is below link1 (the base's, a support's), L_O = L_P + (P - O) x p with P the
  // com-based frame's origin
  const Eigen::Vector3d O = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * arm.mount_site);
  const Eigen::Vector3d P =
      Eigen::Map<const Eigen::Vector3d>(d->subtree_com + 3 * m->body_rootid[link1]);
  auto column = [&](int dof, double* out) {
    const int body = m->dof_bodyid[dof];
    const int moved = InSubtree(m, body, link1) ? body : InSubtree(m, link1, body) ? link1 : -1;
    if (moved < 0) {
      mju_zero(out, 6);
      return;
    }
    mjtNum h[6];
    MulInertVec(&composite[10 * moved], d->cdof + 6 * dof, h);
    const Eigen::Map<const Eigen::Vector3d> L(h), p(h + 3);
    Eigen::Map<Eigen::Vector3d> force(out), moment(out + 3);
    force = -p;
    moment = -(L + (P - O).cross(p));
  };
  arm_cols->resize(6, arm.n());
  for (int i = 0; i < arm.n(); ++i) column(arm.dofs[i], arm_cols->col(i).data());
  if (base_cols) {
    for (int k = 0; k < 6; ++k) column(arm.free_dof + k, base_cols->col(k).data());
  }
}

void ComputeReactionModel(const mjModel* m, mjData* d, const ArmIndex& arm,
                          const BaseCoupling& coupling, bool after_drift, bool linear_floating_w0,
                          ReactionModel* out) {
  // B: the acceleration part of -[dP/dt; dL_O/dt] of the arm (link1 subtree), one column per
  // dof from the composite inertia of the arm bodies the dof moves (positions only: independent
  // of d's acceleration stage, which w0 below may rewrite)
  thread_local Eigen::Matrix<double, 6, Eigen::Dynamic> arm_cols;  // per-thread buffer
  Eigen::Matrix<double, 6, 6> base_cols;
  ArmMomentumColumns(m, d, arm, &arm_cols, arm.floating ? &base_cols : nullptr);

  // arm columns, plus the base columns through the coupling on a floating base (the product
  // into a buffer first and then added: what Eigen's aliasing-safe `+=` does, bit for bit,
  // without its heap temporary)
  out->B = arm_cols;
  if (arm.floating) {
    thread_local Eigen::Matrix<double, 6, Eigen::Dynamic> base_part;
    base_part.noalias() = base_cols * coupling.G;
    out->B += base_part;
  }

  // w0: one force recursion at qdd_a = 0 (the base still accelerates by g on a floating base);
  // on a mounted base that is the drift's, qacc = 0, when d still holds it; on a floating base
  // (linear_floating_w0) the drift's plus the base columns times g, as w is linear in qacc
  Wrench w0;
  if (after_drift && (!arm.floating || linear_floating_w0) &&
      MountSensorsFromCurrentForces(m, d, arm)) {
    w0 = MeasuredReaction(d, arm);
    out->w0 << w0.force, w0.moment;
    if (arm.floating) out->w0 += base_cols.lazyProduct(coupling.g);
  } else {
    Eigen::VectorXd zero = Eigen::VectorXd::Zero(arm.n());
    w0 = ReactionAt(m, d, arm, FullAcceleration(m, arm, coupling, zero));
    out->w0 << w0.force, w0.moment;
  }
}

ReactionModel ComputeReactionModel(const mjModel* m, mjData* d, const ArmIndex& arm,
                                   const BaseCoupling& coupling, bool after_drift,
                                   bool linear_floating_w0) {
  ReactionModel out;
  ComputeReactionModel(m, d, arm, coupling, after_drift, linear_floating_w0, &out);
  return out;
}

BaseWrenchModel ComputeBaseWrenchModel(const mjModel* m, mjData* d, const ArmIndex& arm) {
  using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  BaseWrenchModel out;
  const Eigen::Vector3d O = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * arm.mount_site);

  // w0: the force recursion at qacc = 0; cfrc_int[c] is [torque; force] that the base exerts on
  // child c's subtree, torque about the subtree COM of the root body
  mju_zero(d->qacc, m->nv);
  MujocoGuarded("mj_rnePostConstraint", [&] { mj_rnePostConstraint(m, d); });
  out.w0.setZero();
  for (int c = arm.base_body + 1; c < m->nbody; ++c) {
    if (m->body_parentid[c] != arm.base_body) continue;
    Eigen::Map<const Eigen::Vector3d> torque(d->cfrc_int + 6 * c), force(d->cfrc_int + 6 * c + 3);
    Eigen::Vector3d C = Eigen::Map<const Eigen::Vector3d>(d->subtree_com + 3 * m->body_rootid[c]);
    out.w0.head<3>() -= force;
    out.w0.tail<3>() -= torque + (C - O).cross(force);
  }

  // joint columns: minus the momentum rate's acceleration part, over every body on the base
  RowMatrix full = RowMatrix::Zero(6, m->nv);
  RowMatrix jacp(3, m->nv), jacr(3, m->nv);
  for (int b = arm.base_body + 1; b < m->nbody; ++b) {
    if (!InSubtree(m, b, arm.base_body)) continue;
    mj_jacBodyCom(m, d, jacp.data(), jacr.data(), b);
    Eigen::Vector3d r = Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * b) - O;
    RowMat3 R = Eigen::Map<const RowMat3>(d->ximat + 9 * b);
    Eigen::Matrix3d I =
        R * Eigen::Map<const Eigen::Vector3d>(m->body_inertia + 3 * b).asDiagonal() * R.transpose();
    full.topRows<3>() -= m->body_mass[b] * jacp;
    full.bottomRows<3>() -= m->body_mass[b] * Skew(r) * jacp + I * jacr;
  }
  out.B_arm.resize(6, arm.n());
  for (int i = 0; i < arm.n(); ++i) out.B_arm.col(i) = full.col(arm.dofs[i]);
  out.B_aux.resize(6, arm.n_aux());
  for (int i = 0; i < arm.n_aux(); ++i) out.B_aux.col(i) = full.col(arm.aux_dofs[i]);

  // thrusters: force R g_f at the site and torque R g_t, about O
  out.T.resize(6, arm.thrusters.size());
  for (size_t k = 0; k < arm.thrusters.size(); ++k) {
    const int a = arm.thrusters[k], site = m->actuator_trnid[2 * a];
    Eigen::Vector3d f, t;
    ThrusterUnitWrench(m, d, a, &f, &t);
    Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site);
    out.T.col(k) << f, t + (p - O).cross(f);
  }
  return out;
}

void ThrusterUnitWrench(const mjModel* m, const mjData* d, int actuator, Eigen::Vector3d* force,
                        Eigen::Vector3d* torque) {
  using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  RowMat3 R = Eigen::Map<const RowMat3>(d->site_xmat + 9 * m->actuator_trnid[2 * actuator]);
  *force = R * Eigen::Map<const Eigen::Vector3d>(m->actuator_gear + 6 * actuator);
  *torque = R * Eigen::Map<const Eigen::Vector3d>(m->actuator_gear + 6 * actuator + 3);
}

}  // namespace basereact
