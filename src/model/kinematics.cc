#include "model/kinematics.h"

#include "model/model.h"

#include <Eigen/SVD>

#include <Eigen/QR>

#include "model/rotation.h"
#include "sys/interrupt.h"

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
    case TaskSpace::kPosition2d:
      return {0, 1};
    case TaskSpace::kPose2d:
      return {0, 1, 5};
    case TaskSpace::kPosition3d:
      return {0, 1, 2};
    case TaskSpace::kPose3d:
      return {0, 1, 2, 3, 4, 5};
  }
  return {};
}

bool HasOrientation(TaskSpace space) {
  return space == TaskSpace::kPose2d || space == TaskSpace::kPose3d;
}

void EndEffectorPose(const mjData* d, const ArmIndex& arm, Eigen::Vector3d* p, Eigen::Matrix3d* R) {
  *p = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * arm.ee_site);
  *R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat +
                                                                      9 * arm.ee_site);
}

void BodyAccelerations(const mjModel* m, mjData* d, int last_body) {
  // mj_rnePostConstraint's world acceleration and forward pass, its cfrc lines left out:
  // cacc = cacc_parent + cdof_dot * qvel + cdof * qacc, with mju_mulDofVec written out by the
  // public kernels it calls (n = 1: mju_scl; n <= 0: zeros; else mju_mulMatTVec)
  auto mul_dof_vec = [](mjtNum* res, const mjtNum* dof, const mjtNum* vec, int n) {
    if (n == 1) {
      mju_scl(res, dof, vec[0], 6);
    } else if (n <= 0) {
      mju_zero(res, 6);
    } else {
      mju_mulMatTVec(res, dof, vec, n, 6);
    }
  };
  mju_zero(d->cacc, 6);
  if (!(m->opt.disableflags & mjDSBL_GRAVITY)) mju_scl3(d->cacc + 3, m->opt.gravity, -1);
  mjtNum cacc[6];
  for (int i = 1; i <= last_body; ++i) {
    const int bda = m->body_dofadr[i], n = m->body_dofnum[i];
    mul_dof_vec(cacc, d->cdof_dot + 6 * bda, d->qvel + bda, n);
    mju_add(d->cacc + 6 * i, d->cacc + 6 * m->body_parentid[i], cacc, 6);
    mul_dof_vec(cacc, d->cdof + 6 * bda, d->qacc + bda, n);
    mju_addTo(d->cacc + 6 * i, cacc, 6);
  }
}

void ComputeEndEffector(const mjModel* m, mjData* d, const ArmIndex& arm, EndEffector* ee,
                        bool drift_forces) {
  // pose and Jacobian
  EndEffectorPose(d, arm, &ee->p, &ee->R);
  thread_local RowMatrix jac;  // a per-thread buffer: no allocation per call
  jac.resize(6, m->nv);
  mj_jacSite(m, d, jac.data(), jac.data() + 3 * m->nv, arm.ee_site);
  ee->J = jac;

  // velocity [v; w]
  ee->vel.noalias() = ee->J * Eigen::Map<const Eigen::VectorXd>(d->qvel, m->nv);

  // drift: site acceleration with qacc = 0 (MuJoCo returns [rot; lin], classical acceleration);
  // mj_objectAcceleration reads the site body's cacc (and velocities), nothing else of the
  // recursion
  mju_zero(d->qacc, m->nv);
  mjtNum acc[6];
  MujocoGuarded("EndEffector drift", [&] {
    if (drift_forces) {
      mj_rnePostConstraint(m, d);
    } else {
      BodyAccelerations(m, d, m->site_bodyid[arm.ee_site]);
    }
    mj_objectAcceleration(m, d, mjOBJ_SITE, arm.ee_site, acc, 0);
  });
  ee->drift << acc[3], acc[4], acc[5], acc[0], acc[1], acc[2];
}

Vector6d PoseError(const PoseSample& desired, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  Vector6d e;
  e.head<3>() = desired.p - p;
  e.tail<3>() = LogSO3(desired.R * R.transpose());
  return e;
}

void ComputeTaskModel(const ArmIndex& arm, const EndEffector& ee, const BaseCoupling& coupling,
                      const std::vector<int>& rows, TaskModel* out) {
  // 6 x n arm columns (plus base columns through the coupling); per-thread buffers
  // (the products into buffers first and then added: what Eigen's aliasing-safe `+=` does, bit
  // for bit, without its heap temporaries)
  thread_local Eigen::MatrixXd A6, Jb, JbG;
  A6.resize(6, arm.n());
  for (int i = 0; i < arm.n(); ++i) A6.col(i) = ee.J.col(arm.dofs[i]);
  Vector6d h6 = ee.drift;
  if (arm.floating) {
    Jb = ee.J.middleCols(arm.free_dof, 6);
    JbG.noalias() = Jb * coupling.G;
    A6 += JbG;
    Vector6d Jbg;
    Jbg.noalias() = Jb * coupling.g;
    h6 += Jbg;
  }

  // select task rows
  out->A.resize(rows.size(), arm.n());
  out->h.resize(rows.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    out->A.row(r) = A6.row(rows[r]);
    out->h(r) = h6(rows[r]);
  }
}

TaskModel ComputeTaskModel(const ArmIndex& arm, const EndEffector& ee, const BaseCoupling& coupling,
                           const std::vector<int>& rows) {
  TaskModel out;
  ComputeTaskModel(arm, ee, coupling, rows, &out);
  return out;
}

}  // namespace basereact

namespace basereact {

// Task error e = [p_d - p; log(R_d R^T)] on `rows` toward `target`, and the task matrix A
// (rows x joints.size(), the columns of the arm joints `joints`) at qpos; `d` is scratch.
static void TaskErrorAt(const mjModel* m, mjData* d, const ArmIndex& arm,
                        const std::vector<int>& rows, const std::vector<int>& joints,
                        const PoseSample& target, const Eigen::VectorXd& qpos, Eigen::VectorXd* e,
                        Eigen::MatrixXd* A) {
  mju_copy(d->qpos, qpos.data(), m->nq);
  MujocoGuarded("inverse kinematics", [&] {
    mj_kinematics(m, d);
    mj_comPos(m, d);
  });
  Eigen::Vector3d pe;
  Eigen::Matrix3d Re;
  EndEffectorPose(d, arm, &pe, &Re);
  Vector6d e6 = PoseError(target, pe, Re);
  RowMatrix jac(6, m->nv);
  mj_jacSite(m, d, jac.data(), jac.data() + 3 * m->nv, arm.ee_site);
  e->resize(rows.size());
  A->resize(rows.size(), joints.size());
  for (size_t r = 0; r < rows.size(); ++r) {
    (*e)(r) = e6(rows[r]);
    for (size_t c = 0; c < joints.size(); ++c) (*A)(r, c) = jac(rows[r], arm.dofs[joints[c]]);
  }
}

double SolveInverseKinematics(const mjModel* m, mjData* d, const ArmIndex& arm, TaskSpace space,
                              const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                              Eigen::VectorXd* qpos, int max_iterations) {
  std::vector<int> rows = TaskRows(space);
  std::vector<int> joints(arm.n());
  for (int i = 0; i < arm.n(); ++i) joints[i] = i;
  PoseSample target;
  target.p = p;
  target.R = R;
  double error = 0;
  Eigen::VectorXd e;
  Eigen::MatrixXd A;
  for (int it = 0; it <= max_iterations; ++it) {
    // task error at the current guess; a minimum-norm Newton step on the arm joints
    TaskErrorAt(m, d, arm, rows, joints, target, *qpos, &e, &A);
    error = e.norm();
    if (error < 1e-13 || it == max_iterations) break;
    Eigen::VectorXd dq = A.completeOrthogonalDecomposition().solve(e);
    for (int i = 0; i < arm.n(); ++i) (*qpos)(arm.qpos[i]) += dq(i);
  }
  return error;
}

PathKinematics CheckPathKinematics(const mjModel* m, mjData* d, const ArmIndex& arm,
                                   TaskSpace space, const CartesianPath& path,
                                   const std::vector<bool>& locked, const Eigen::VectorXd& qpos0,
                                   double tolerance, int samples) {
  const std::vector<int> rows = TaskRows(space);
  std::vector<int> free;
  for (int i = 0; i < arm.n(); ++i) {
    if (!locked[i]) free.push_back(i);
  }
  Eigen::VectorXd qpos = qpos0;
  auto evaluate = [&](const PoseSample& target, Eigen::VectorXd* e, Eigen::MatrixXd* A) {
    TaskErrorAt(m, d, arm, rows, free, target, qpos, e, A);
  };
  auto sigma_min = [](const Eigen::MatrixXd& A) {
    if (A.cols() < A.rows()) return 0.0;
    return A.jacobiSvd().singularValues().minCoeff();
  };

  PathKinematics out;
  Eigen::VectorXd e;
  Eigen::MatrixXd A;
  evaluate(path.Evaluate(0), &e, &A);
  out.start_sigma = out.min_sigma = sigma_min(A);
  for (int k = 0; k <= samples; ++k) {
    ThrowIfStopped();  // a stop request ends the check (interrupt.h)
    const double t = path.duration() * k / samples;
    const PoseSample target = path.Evaluate(t);
    // Newton on the free joints from the previous instant's solution (at most 50 steps); e and
    // A end up describing the final qpos
    for (int it = 0;; ++it) {
      evaluate(target, &e, &A);
      if (e.norm() < 1e-10 || it == 50) break;
      Eigen::VectorXd dq = A.completeOrthogonalDecomposition().solve(e);
      if (!dq.allFinite()) break;
      for (size_t c = 0; c < free.size(); ++c) qpos(arm.qpos[free[c]]) += dq(c);
    }
    const double error = e.norm(), sigma = sigma_min(A);
    if (!(error <= out.max_error)) out.max_error = error;  // NaN counts as the worst
    if (!(error <= tolerance) && out.t_first_miss < 0) {
      out.t_first_miss = t;
      out.first_miss = error;
    }
    if (sigma < out.min_sigma) {
      out.min_sigma = sigma;
      out.t_min_sigma = t;
    }
  }
  return out;
}

}  // namespace basereact
