#include "core/reaction_model.h"

#include "core/rotation.h"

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
  mj_sensorAcc(m, d);  // runs mj_rnePostConstraint for the force/torque sensors
  return MeasuredReaction(d, arm);
}

ReactionModel ComputeReactionModel(const mjModel* m, mjData* d, const ArmIndex& arm,
                                   const BaseCoupling& coupling) {
  // w0: one force recursion at qdd_a = 0 (the base still accelerates by g on a floating base)
  ReactionModel out;
  Eigen::VectorXd zero = Eigen::VectorXd::Zero(arm.n());
  Wrench w0 = ReactionAt(m, d, arm, FullAcceleration(m, arm, coupling, zero));
  out.w0 << w0.force, w0.moment;

  // B: the acceleration part of -[dP/dt; dL_O/dt] of the arm (link1 subtree), from body COM
  // Jacobians: B_full = -[sum m J_c; sum (c - O) x m J_c + I_world J_w]   (6 x nv)
  using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  Eigen::Vector3d O = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * arm.mount_site);
  RowMatrix full = RowMatrix::Zero(6, m->nv);
  RowMatrix jacp(3, m->nv), jacr(3, m->nv);
  for (int b = arm.link1_body; b < m->nbody; ++b) {
    int a = b;
    while (a > arm.link1_body) a = m->body_parentid[a];
    if (a != arm.link1_body) continue;  // not in the arm's subtree
    mj_jacBodyCom(m, d, jacp.data(), jacr.data(), b);
    double mass = m->body_mass[b];
    Eigen::Vector3d r = Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * b) - O;
    RowMat3 R = Eigen::Map<const RowMat3>(d->ximat + 9 * b);
    Eigen::Matrix3d I = R * Eigen::Map<const Eigen::Vector3d>(m->body_inertia + 3 * b).asDiagonal() *
                        R.transpose();
    full.topRows<3>() -= mass * jacp;
    full.bottomRows<3>() -= mass * Skew(r) * jacp + I * jacr;
  }

  // arm columns, plus the base columns through the coupling on a floating base
  out.B.resize(6, arm.n());
  for (int i = 0; i < arm.n(); ++i) out.B.col(i) = full.col(arm.dofs[i]);
  if (arm.floating) out.B += full.middleCols(arm.free_dof, 6) * coupling.G;
  return out;
}

}  // namespace basereact
