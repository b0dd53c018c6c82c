/// \file
/// Rigid-body dynamics of an arm on its base, evaluated with MuJoCo on scratch mjData.
///
/// Notation: n arm joints, nv = n (mounted) or n + 6 (floating). M (nv x nv) is the joint-space
/// inertia including armature, c (nv) the bias (Coriolis and centrifugal; gravity is zero) minus
/// any passive joint forces (damping, springs; basereact's arms have none).
/// Floating base, no external force: the base rows of M qdd + c = [0; tau] give
///   qdd_b = G qdd_a + g,   G = -M_bb^-1 M_ba (6 x n),   g = -M_bb^-1 c_b (6).
#ifndef BASEREACT_CORE_DYNAMICS_H_
#define BASEREACT_CORE_DYNAMICS_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <vector>

#include "core/arm.h"

namespace basereact {

/// A dynamic-size row-major matrix (MuJoCo's dense layout).
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Position- and velocity-dependent quantities of the state in `d` (the caller set qpos, qvel):
/// kinematics, COM frames, COM velocities, M (with armature; not factorized), passive and bias
/// forces. Skips tendons, transmissions, collisions and constraints, which basereact's arms
/// do not have. Runs no control callback. with_inertia = false stops after the COM velocities
/// (no M, no bias): enough for Jacobians, the end-effector drift and the force recursion, which
/// is all a mounted arm's kinematic rollout needs.
void ComputePosVel(const mjModel* m, mjData* d, bool with_inertia = true);

/// Dense M (nv x nv) of the state in `d`; requires ComputePosVel.
RowMatrix DenseInertia(const mjModel* m, const mjData* d);

/// Base acceleration as an affine function of arm accelerations (empty, 0 x n, when mounted).
struct BaseCoupling {
  Eigen::MatrixXd G;  ///< 6 x n
  Eigen::VectorXd g;  ///< 6, rad/s^2 and m/s^2 in MuJoCo's free-joint coordinates
};
/// The coupling at the state in `d` (requires ComputePosVel with inertia): the free base's
/// acceleration qdd_b = G qdd_a + g that keeps the robot's momentum law (n = arm joints).
BaseCoupling ComputeBaseCoupling(const mjModel* m, const mjData* d, const ArmIndex& arm);

/// Generalized acceleration (nv) for arm accelerations qdd_a (n): the base part from `coupling`.
Eigen::VectorXd FullAcceleration(const mjModel* m, const ArmIndex& arm,
                                 const BaseCoupling& coupling, const Eigen::VectorXd& qdd_a);

/// Arm joint torques (n, N m) that produce qdd_a at the state in `d` (requires ComputePosVel):
/// tau = (M qdd + c - passive)_a with qdd = FullAcceleration(qdd_a).
Eigen::VectorXd ArmInverseDynamics(const mjModel* m, const mjData* d, const ArmIndex& arm,
                                   const Eigen::VectorXd& qdd_a);

/// Computed torque with some DOFs left free (a floating base, under the thrusts it gets):
/// given accelerations qdd_c on `commanded` DOFs and generalized forces f_f on the `free` DOFs,
/// the free rows of M qdd + c = f give qdd_f = M_ff^-1 (f_f - c_f - M_fc qdd_c), and the
/// commanded DOFs need tau_c = M_cc qdd_c + M_cf qdd_f + c_c (N m or N). Every DOF must be in one
/// of the two lists. Requires ComputePosVel. Returns tau_c (size of `commanded`).
Eigen::VectorXd InverseDynamicsWithFreeDofs(const mjModel* m, const mjData* d,
                                            const std::vector<int>& commanded,
                                            const Eigen::VectorXd& qdd_c,
                                            const std::vector<int>& free,
                                            const Eigen::VectorXd& f_f);

}  // namespace basereact

#endif  // BASEREACT_CORE_DYNAMICS_H_
