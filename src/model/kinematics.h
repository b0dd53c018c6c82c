/// \file
/// End-effector kinematics and the task-space acceleration model.
///
/// 6-vectors are ordered [linear; angular] = [x y z rx ry rz], world frame. A task selects rows
/// of them (planar tasks: x, y and possibly rz).
#ifndef BASEREACT_MODEL_KINEMATICS_H_
#define BASEREACT_MODEL_KINEMATICS_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "model/arm.h"
#include "model/dynamics.h"
#include "model/trajectory.h"

namespace basereact {

/// A 6-vector, e.g. [linear; angular] (a twist, a wrench, a pose error).
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Which end-effector coordinates the path prescribes.
enum class TaskSpace {
  kPosition2d,  ///< x, y
  kPose2d,      ///< x, y, rz
  kPosition3d,  ///< x, y, z
  kPose3d,      ///< x, y, z, rx, ry, rz
};
/// The space named `name` ("position2d", "pose2d", "position3d", "pose3d"); empty otherwise.
/// \param[in] name  the space's name, as scenarios write it
/// \return the space, or std::nullopt for an unknown name
std::optional<TaskSpace> ParseTaskSpace(const std::string& name);
/// \param[in] space  the task space
/// \return the rows it prescribes, increasing (dim 2, 3 or 6)
std::vector<int> TaskRows(TaskSpace space);  ///< indices into [x y z rx ry rz]
/// Whether the space prescribes an orientation (pose2d, pose3d).
/// \param[in] space  the task space
/// \return true for kPose2d and kPose3d
bool HasOrientation(TaskSpace space);

/// End-effector (site `ee`) quantities at the state in `d`; requires ComputePosVel.
struct EndEffector {
  Eigen::Vector3d p;  ///< position (m)
  Eigen::Matrix3d R;  ///< orientation, world from site
  Vector6d vel;       ///< [v; w] (m/s, rad/s)
  Eigen::MatrixXd J;  ///< 6 x nv, [jacp; jacr]
  Vector6d drift;     ///< [a; alpha] at qacc = 0, i.e. Jdot qdot
};

/// Fills `ee`. Computing the drift writes qacc = 0 and runs mj_rnePostConstraint on `d`, which
/// must therefore be scratch data; with drift_forces = false only the body accelerations it
/// needs (BodyAccelerations: the same numbers, no forces).
/// \param[in] m  the model
/// \param[in,out] d  scratch data after ComputePosVel; its qacc is zeroed and its acceleration
///                   stage overwritten (with drift_forces = false: cacc of the bodies up to the
///                   site's, the rest of the stage left as it was)
/// \param[in] arm  the model's arm index (site arm.ee_site)
/// \param[out] ee  pose, velocity, Jacobian J (6 x model.nv) and drift, world frame
/// \param[in] drift_forces  leave the recursion's forces (cfrc_int, cfrc_ext) at qacc = 0 in `d`,
///                          for a reader of the drift's forces (ComputeReactionModel's
///                          after_drift)
void ComputeEndEffector(const mjModel* m, mjData* d, const ArmIndex& arm, EndEffector* ee,
                        bool drift_forces = true);

/// The body accelerations cacc (6 per body, [rot; lin], subtree-COM frame) that MuJoCo 2.2.2's
/// mj_rnePostConstraint computes at d's qacc, for bodies 0..last_body only, bit for bit (its
/// forward recursion with the same kernels in the same order), without its forces.
/// \param[in] m  the model
/// \param[in,out] d  data after the velocity stage (cdof, cdof_dot, qvel) with qacc set; cacc of
///                   bodies 0..last_body is written
/// \param[in] last_body  the last body to compute (bodies come after their parents)
void BodyAccelerations(const mjModel* m, mjData* d, int last_body);

/// End-effector position and orientation only (requires mj_kinematics or later on `d`).
/// \param[in] d  data after mj_kinematics
/// \param[in] arm  the model's arm index (site arm.ee_site)
/// \param[out] p  site `ee` position (m, world frame)
/// \param[out] R  its orientation (world from site)
void EndEffectorPose(const mjData* d, const ArmIndex& arm, Eigen::Vector3d* p, Eigen::Matrix3d* R);

/// Pose error e = [p_d - p; log(R_d R^T)] (world frame, m and rad).
/// \param[in] desired  the desired pose (desired.p, desired.R used)
/// \param[in] p  the end-effector position (m, world frame)
/// \param[in] R  its orientation (world from end-effector)
/// \return e (dim 6): position error (m) then rotation vector (rad), world frame
Vector6d PoseError(const PoseSample& desired, const Eigen::Vector3d& p, const Eigen::Matrix3d& R);

/// Task acceleration model on the task rows, the base eliminated through `coupling`:
///   xdd_task = A qdd_a + h,   A = S (J_a + J_b G)  (rows x n),   h = S (Jdot qdot + J_b g).
struct TaskModel {
  Eigen::MatrixXd A;  ///< rows x n (m/rad; rad/rad on orientation rows)
  Eigen::VectorXd h;  ///< rows (m/s^2; rad/s^2 on orientation rows)
};
/// The model on the task rows `rows` (TaskRows) at the end-effector state `ee`, the base
/// eliminated through `coupling` (empty when mounted).
/// \param[in] arm  the model's arm index (n = arm.n() joints)
/// \param[in] ee  the end-effector at the state (ComputeEndEffector)
/// \param[in] coupling  the base coupling at the state (ComputeBaseCoupling; empty when mounted)
/// \param[in] rows  the task rows, indices into [x y z rx ry rz] (TaskRows; dim rows)
/// \return A (rows x n) and h (dim rows), world frame
TaskModel ComputeTaskModel(const ArmIndex& arm, const EndEffector& ee, const BaseCoupling& coupling,
                           const std::vector<int>& rows);
/// The same into `out`, reusing its storage (the rollout's, tick by tick).
/// \param[in] arm  the model's arm index
/// \param[in] ee  the end-effector at the state
/// \param[in] coupling  the base coupling at the state (empty when mounted)
/// \param[in] rows  the task rows (TaskRows; dim rows)
/// \param[out] out  A (rows x n) and h (dim rows)
void ComputeTaskModel(const ArmIndex& arm, const EndEffector& ee, const BaseCoupling& coupling,
                      const std::vector<int>& rows, TaskModel* out);

}  // namespace basereact

namespace basereact {

/// Inverse kinematics on the task rows: Newton iterations q <- q + A^+ e on the arm joints (the
/// base, if floating, stays where qpos puts it) from the seed in `qpos`, minimum-norm steps, so
/// the solution stays near the seed. `d` is scratch. Returns the final task error norm.
/// \param[in] m  the model
/// \param[in,out] d  scratch data of `m` (its position stage is overwritten)
/// \param[in] arm  the model's arm index
/// \param[in] space  the task space (its rows are solved)
/// \param[in] p  target end-effector position (m, world frame)
/// \param[in] R  target orientation (world from end-effector; used on orientation rows)
/// \param[in,out] qpos  the seed, then the solution (dim model.nq; only the arm joints change)
/// \param[in] max_iterations  Newton iterations at most
/// \return the task error norm at the solution (m or rad)
double SolveInverseKinematics(const mjModel* m, mjData* d, const ArmIndex& arm, TaskSpace space,
                              const Eigen::Vector3d& p, const Eigen::Matrix3d& R,
                              Eigen::VectorXd* qpos, int max_iterations = 100);

/// The path's kinematic feasibility, checked before a run: at `samples` + 1 instants evenly over
/// the maneuver, inverse kinematics on the task rows with the free joints only (`locked` per arm
/// joint; Newton steps q <- q + A_f^+ e, each instant seeded by the previous solution, the first
/// by qpos; a floating base held where qpos puts it) and the smallest singular value of the task
/// matrix A_f (rows x free joints, m/rad or rad/rad) there. `d` is scratch.
struct PathKinematics {
  double start_sigma = 0;    ///< sigma_min of A_f at qpos itself
  double min_sigma = 0;      ///< smallest sigma_min along the path (at the IK solutions)
  double t_min_sigma = 0;    ///< where (s)
  double max_error = 0;      ///< largest IK residual (m or rad, task norm)
  double t_first_miss = -1;  ///< first instant whose residual exceeds `tolerance` (s), else -1
  double first_miss = 0;     ///< its residual
};
/// The check described at PathKinematics; `tolerance` in m or rad (task norm).
/// \param[in] m  the model
/// \param[in,out] d  scratch data of `m` (its position stage is overwritten)
/// \param[in] arm  the model's arm index
/// \param[in] space  the task space (its rows are solved)
/// \param[in] path  the end-effector path (world frame)
/// \param[in] locked  per arm joint, whether it is held (dim arm.n())
/// \param[in] qpos  the initial positions, the first seed (dim model.nq)
/// \param[in] tolerance  largest acceptable IK residual (m or rad, task norm)
/// \param[in] samples  number of intervals: samples + 1 instants from 0 to path.duration()
/// \return the check's findings (sigma_min in m/rad or rad/rad, times in s)
PathKinematics CheckPathKinematics(const mjModel* m, mjData* d, const ArmIndex& arm,
                                   TaskSpace space, const CartesianPath& path,
                                   const std::vector<bool>& locked, const Eigen::VectorXd& qpos,
                                   double tolerance, int samples = 100);

}  // namespace basereact

#endif  // BASEREACT_MODEL_KINEMATICS_H_
