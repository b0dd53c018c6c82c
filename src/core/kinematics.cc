#include "core/model.h"
#include "core/kinematics.h"

#include <Eigen/QR>

#include "core/rotation.h"

namespace basereact {

std::optional<TaskSpace> ParseTaskSpace(const std::string& name) {
  if (name == "position2d") return TaskSpace::kPosition2d;
  if (name == "pose2d") return TaskSpace::kPose2d;
  if (name == "position3d") return TaskSpace::kPosition3d;
  if (name == "pose3d") return TaskSpace::kPose3d;
  return std::nullopt;
}

std::vector<int> TaskRows(TaskSpace space) {
  switch (space) {
    case TaskSpace::kPosition2d: return {0, 1};
    case TaskSpace::kPose2d: return {0, 1, 5};
    case TaskSpace::kPosition3d: return {0, 1, 2};
    case TaskSpace::kPose3d: return {0, 1, 2, 3, 4, 5};
  }
  return {};
}

bool HasOrientation(TaskSpace space) {
  return space == TaskSpace::kPose2d || space == TaskSpace::kPose3d;
}

void EndEffectorPose(const mjData* d, const ArmIndex& arm, Eigen::Vector3d* p,
                     Eigen::Matrix3d* R) {
  *p = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * arm.ee_site);
  *R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat +
                                                                      9 * arm.ee_site);
}

void ComputeEndEffector(const mjModel* m, mjData* d, const ArmIndex& arm, EndEffector* ee) {
  // pose and Jacobian
  EndEffectorPose(d, arm, &ee->p, &ee->R);
  RowMatrix jac(6, m->nv);
  mj_jacSite(m, d, jac.data(), jac.data() + 3 * m->nv, arm.ee_site);
  ee->J = jac;

  // velocity [v; w]
  ee->vel = ee->J * Eigen::Map<const Eigen::VectorXd>(d->qvel, m->nv);

  // drift: site acceleration with qacc = 0 (MuJoCo returns [rot; lin], classical acceleration)
  mju_zero(d->qacc, m->nv);
  mjtNum acc[6];
  MujocoGuarded("EndEffector drift", [&] {
    mj_rnePostConstraint(m, d);
    mj_objectAcceleration(m, d, mjOBJ_SITE, arm.ee_site, acc, 0);
  });
  ee->drift << acc[3], acc[4], acc[5], acc[0], acc[1], acc[2];
}

Vector6d PoseError(const PoseSample& desired, const Eigen::Vector3d& p,
                   const Eigen::Matrix3d& R) {
  Vector6d e;
  e.head<3>() = desired.p - p;
  e.tail<3>() = LogSO3(desired.R * R.transpose());
  return e;
}

TaskModel ComputeTaskModel(const ArmIndex& arm, const EndEffector& ee, const BaseCoupling& coupling,
                           const std::vector<int>& rows) {
  // 6 x n arm columns (plus base columns through the coupling)
  Eigen::MatrixXd A6(6, arm.n());
  for (int i = 0; i < arm.n(); ++i) A6.col(i) = ee.J.col(arm.dofs[i]);
  Vector6d h6 = ee.drift;
  if (arm.floating) {
    Eigen::MatrixXd Jb = ee.J.middleCols(arm.free_dof, 6);
    A6 += Jb * coupling.G;
    h6 += Jb * coupling.g;
  }

  // select task rows
  TaskModel out;
  out.A.resize(rows.size(), arm.n());
  out.h.resize(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    out.A.row(r) = A6.row(rows[r]);
    out.h(r) = h6(rows[r]);
  }
  return out;
}

}  // namespace basereact

namespace basereact {

double SolveInverseKinematics(const mjModel* m, mjData* d, const ArmIndex& arm, TaskSpace space,
                              const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                              Eigen::VectorXd* qpos, int max_iterations) {
  std::vector<int> rows = TaskRows(space);
  PoseSample target;
  target.p = p;
  target.R = R;
  double error = 0;
  for (int it = 0; it <= max_iterations; ++it) {
    // task error at the current guess
    mju_copy(d->qpos, qpos->data(), m->nq);
    MujocoGuarded("inverse kinematics", [&] {
      mj_kinematics(m, d);
      mj_comPos(m, d);
    });
    Eigen::Vector3d pe;
    Eigen::Matrix3d Re;
    EndEffectorPose(d, arm, &pe, &Re);
    Vector6d e6 = PoseError(target, pe, Re);
    Eigen::VectorXd e(rows.size());
    for (size_t r = 0; r < rows.size(); ++r) e(r) = e6(rows[r]);
    error = e.norm();
    if (error < 1e-13 || it == max_iterations) break;

    // minimum-norm Newton step on the arm joints
    RowMatrix jac(6, m->nv);
    mj_jacSite(m, d, jac.data(), jac.data() + 3 * m->nv, arm.ee_site);
    Eigen::MatrixXd A(rows.size(), arm.n());
    for (size_t r = 0; r < rows.size(); ++r) {
      for (int i = 0; i < arm.n(); ++i) A(r, i) = jac(rows[r], arm.dofs[i]);
    }
    Eigen::VectorXd dq = A.completeOrthogonalDecomposition().solve(e);
    for (int i = 0; i < arm.n(); ++i) (*qpos)(arm.qpos[i]) += dq(i);
  }
  return error;
}

}  // namespace basereact
