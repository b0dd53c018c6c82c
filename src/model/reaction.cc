#include "model/reaction.h"
#include "model/model.h"

#include <vector>

#include "model/rotation.h"

namespace basereact {
namespace {

using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// Linear momentum P and angular momentum L about the mount point of the link1 subtree, and the
// mount point's velocity, at (qpos, qvel). Sums bodies: P = sum m v_c, L = sum (c - O) x m v_c +
// R I R^T w, with body COM velocities from Jacobians.
struct Momentum {
  Eigen::Vector3d P, L, vO;
};

Momentum ArmMomentum(const mjModel* m, mjData* d, const ArmIndex& arm, const double* qpos,
                     const double* qvel) {
  mju_copy(d->qpos, qpos, m->nq);
  MujocoGuarded("ArmMomentum", [&] {
    mj_kinematics(m, d);
    mj_comPos(m, d);
  });
  Eigen::Map<const Eigen::VectorXd> qd(qvel, m->nv);
  Eigen::Vector3d O = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * arm.mount_site);

  Momentum out{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp(3, m->nv), jacr(3, m->nv);
  mj_jacSite(m, d, jacp.data(), nullptr, arm.mount_site);
  out.vO = jacp * qd;
  for (int b = 1; b < m->nbody; ++b) {
    if (!InSubtree(m, b, arm.link1_body)) continue;

    mj_jacBodyCom(m, d, jacp.data(), jacr.data(), b);
    Eigen::Vector3d v = jacp * qd, w = jacr * qd;
    Eigen::Vector3d c = Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * b);
    RowMat3 R = Eigen::Map<const RowMat3>(d->ximat + 9 * b);
    Eigen::Vector3d I = Eigen::Map<const Eigen::Vector3d>(m->body_inertia + 3 * b);
    double mass = m->body_mass[b];
    out.P += mass * v;
    out.L += (c - O).cross(mass * v) + R * I.asDiagonal() * R.transpose() * w;
  }
  return out;
}

// Minus the force/torque sensor pair at `site`, in the world frame.
Wrench SensorPairReaction(const mjData* d, int site, int force_adr, int torque_adr) {
  RowMat3 R = Eigen::Map<const RowMat3>(d->site_xmat + 9 * site);
  Wrench w;
  w.force = -R * Eigen::Map<const Eigen::Vector3d>(d->sensordata + force_adr);
  w.moment = -R * Eigen::Map<const Eigen::Vector3d>(d->sensordata + torque_adr);
  return w;
}

}  // namespace

Wrench MeasuredReaction(const mjData* d, const ArmIndex& arm) {
  return SensorPairReaction(d, arm.mount_site, arm.force_adr, arm.torque_adr);
}

Wrench MeasuredBaseReaction(const mjModel* m, const mjData* d, const ArmIndex& arm) {
  if (arm.imu_site < 0) return MeasuredReaction(d, arm);
  const int b = arm.base_body;
  RowMat3 R = Eigen::Map<const RowMat3>(d->ximat + 9 * b);
  Eigen::Matrix3d I =
      R * Eigen::Map<const Eigen::Vector3d>(m->body_inertia + 3 * b).asDiagonal() * R.transpose();
  Eigen::Map<const Eigen::Vector3d> a(d->sensordata + arm.imu_linacc_adr);
  Eigen::Map<const Eigen::Vector3d> alpha(d->sensordata + arm.imu_angacc_adr);
  Eigen::Map<const Eigen::Vector3d> w(d->sensordata + arm.imu_angvel_adr);
  Eigen::Vector3d c = Eigen::Map<const Eigen::Vector3d>(d->xipos + 3 * b);
  Eigen::Vector3d O = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * arm.mount_site);
  Wrench out;
  out.force = m->body_mass[b] * a;
  out.moment = I * alpha + w.cross(I * w) + (c - O).cross(out.force);
  return out;
}

Wrench MeasuredArmReaction(const mjData* d, const ArmIndex& arm) {
  if (arm.arm_force_adr < 0) return MeasuredReaction(d, arm);
  return SensorPairReaction(d, arm.arm_site, arm.arm_force_adr, arm.arm_torque_adr);
}

double ReactionCost(const Wrench& w, double w_force, double w_moment) {
  return w_force * w.force.squaredNorm() + w_moment * w.moment.squaredNorm();
}

Wrench ReactionFromMomentum(const mjModel* m, mjData* scratch, const ArmIndex& arm,
                            const double* qpos, const double* qvel, const double* qacc,
                            double eps) {
  // d/dt = position derivative along qvel (central difference) + velocity part at qacc
  std::vector<double> qp(qpos, qpos + m->nq), qm(qpos, qpos + m->nq);
  mj_integratePos(m, qp.data(), qvel, eps);
  mj_integratePos(m, qm.data(), qvel, -eps);
  Momentum plus = ArmMomentum(m, scratch, arm, qp.data(), qvel);
  Momentum minus = ArmMomentum(m, scratch, arm, qm.data(), qvel);
  Momentum acc = ArmMomentum(m, scratch, arm, qpos, qacc);
  Momentum now = ArmMomentum(m, scratch, arm, qpos, qvel);

  Eigen::Vector3d dP = (plus.P - minus.P) / (2 * eps) + acc.P;
  Eigen::Vector3d dL = (plus.L - minus.L) / (2 * eps) + acc.L;
  Wrench w;
  w.force = -dP;
  w.moment = -(dL + now.vO.cross(now.P));
  return w;
}

BaseMotion MeasureBaseMotion(const mjData* d, const ArmIndex& arm, const Eigen::Vector3d& p0,
                             const Eigen::Matrix3d& R0) {
  BaseMotion out;
  Eigen::Vector3d p = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * arm.base_body);
  RowMat3 R = Eigen::Map<const RowMat3>(d->xmat + 9 * arm.base_body);
  out.displacement = p - p0;
  out.rotation = LogSO3(R * R0.transpose());
  // free joint: linear acceleration in world frame, angular in the body frame
  out.lin_acc = Eigen::Map<const Eigen::Vector3d>(d->qacc + arm.free_dof);
  out.ang_acc = R * Eigen::Map<const Eigen::Vector3d>(d->qacc + arm.free_dof + 3);
  return out;
}

}  // namespace basereact
