/// \file
/// The base reaction as an affine function of the arm accelerations at a given state.
///
/// At fixed (q, qd) the measured wrench (reaction.h convention: on the station or base, world
/// frame, moment about the mount point) is affine in the arm accelerations,
///   w = [F; M] = B qdd_a + w0,   B: 6 x n,   w0: 6,
/// because MuJoCo's force recursion is linear in qacc and, on a floating base, the base
/// acceleration is affine in qdd_a (dynamics.h). B is the (negated) base-arm coupling block of
/// the floating-base mass matrix; on a mounted base its null space is the reaction null space.
/// w0 comes from the same pipeline as the sensors (mj_sensorAcc on scratch data); B is the
/// acceleration part of -[dP/dt; dL_O/dt] of the arm (P, L_O its momentum about the mount point
/// O), B = -[sum m J_c; sum (c - O) x m J_c + I J_w] over the arm's bodies (J_c, J_w: 3 x nv,
/// base columns folded in through the coupling), computed one column per dof from the composite
/// inertia of the bodies the dof moves (ArmMomentumColumns). Tests check predictions against the
/// simulation to 1e-8, B against finite differences, and the columns against the sum of body COM
/// Jacobians to 1e-12.
#ifndef BASEREACT_MODEL_REACTION_MODEL_H_
#define BASEREACT_MODEL_REACTION_MODEL_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "model/arm.h"
#include "model/dynamics.h"
#include "model/reaction.h"

namespace basereact {

/// The base reaction as an affine function of the arm accelerations: w = B qdd_a + w0 (world
/// frame, moment about the mount point O).
struct ReactionModel {
  Eigen::Matrix<double, 6, Eigen::Dynamic> B;  ///< 6 x n, [N; N m] per rad/s^2
  Eigen::Matrix<double, 6, 1> w0;              ///< wrench at qdd_a = 0

  /// Predicted wrench for arm accelerations qdd_a (n).
  /// \param[in] qdd_a  arm joint accelerations (dim n, rad/s^2)
  /// \return B qdd_a + w0 (N, N m), world frame, moment about the mount point O
  Wrench Predict(const Eigen::VectorXd& qdd_a) const;
};

/// The columns of B's full form, -[p; L_O] of the arm's bodies (link1 subtree) per unit
/// acceleration of a dof (its velocity-independent part: p the linear momentum, L_O the angular
/// momentum about the mount point O), from the composite inertia of the arm bodies the dof moves
/// and its motion axis (MuJoCo's cinert and cdof): the sum over bodies of
/// -[m J_c; m (c - O) x J_c + I J_w] in one pass, without a Jacobian per body.
/// \param[in] m  the model
/// \param[in] d  data after mj_comPos (cinert, cdof, subtree_com, site_xpos)
/// \param[in] arm  the model's arm index (n = arm.n())
/// \param[out] arm_cols  the arm dofs' columns (6 x n), world frame, moment about O
/// \param[out] base_cols  when not null, the floating base's six dofs' columns (6 x 6)
void ArmMomentumColumns(const mjModel* m, const mjData* d, const ArmIndex& arm,
                        Eigen::Matrix<double, 6, Eigen::Dynamic>* arm_cols,
                        Eigen::Matrix<double, 6, 6>* base_cols);

/// The affine model at the state in `d` (scratch; requires ComputePosVel; qacc and the
/// acceleration-stage fields of `d` are overwritten). `coupling` from ComputeBaseCoupling.
/// \param[in] m  the model
/// \param[in,out] d  scratch data after ComputePosVel (qacc and the acceleration stage are
///                   overwritten)
/// \param[in] arm  the model's arm index (n = arm.n())
/// \param[in] coupling  the base coupling at the state (empty when mounted)
/// \param[in] after_drift  `d`'s acceleration stage is the drift's (ComputeEndEffector at this
///                        state with drift_forces, qacc = 0, nothing run on `d` since; a
///                        rollout's with set_drift_forces(true)): on a mounted base w0 is
///                        then read from it instead of rerunning mj_rnePostConstraint (the same
///                        numbers)
/// \param[in] linear_floating_w0  with after_drift on a floating base: w0 = w(qacc = 0), read
///                                from the drift's forces, + B_full,base g (w is linear in qacc;
///                                B_full,base: the base columns of B's full 6 x nv form), instead
///                                of a second force recursion at qacc = [g; 0]; equal to
///                                rounding, not bit for bit (tests/model/rollout_exact_test.cc)
/// \return B (6 x n) and w0 (dim 6), world frame, moment about O
ReactionModel ComputeReactionModel(const mjModel* m, mjData* d, const ArmIndex& arm,
                                   const BaseCoupling& coupling, bool after_drift = false,
                                   bool linear_floating_w0 = false);

/// The same into `out` (its storage reused: no allocation once sized, for a law called every
/// tick).
/// \param[in] m  the model
/// \param[in,out] d  as above
/// \param[in] arm  the model's arm index (n = arm.n())
/// \param[in] coupling  as above
/// \param[in] after_drift  as above
/// \param[in] linear_floating_w0  as above
/// \param[out] out  B (6 x n) and w0 (dim 6), world frame, moment about O
void ComputeReactionModel(const mjModel* m, mjData* d, const ArmIndex& arm,
                          const BaseCoupling& coupling, bool after_drift, bool linear_floating_w0,
                          ReactionModel* out);

/// The wrench the sensors would measure at the state in `d` with generalized accelerations qacc
/// (nv); requires ComputePosVel; overwrites qacc and the acceleration stage of `d`.
/// \param[in] m  the model
/// \param[in,out] d  scratch data after ComputePosVel (qacc and the acceleration stage are
///                   overwritten)
/// \param[in] arm  the model's arm index
/// \param[in] qacc  generalized accelerations (dim model.nv)
/// \return the mount sensors' reaction (N, N m), world frame, moment about O
Wrench ReactionAt(const mjModel* m, mjData* d, const ArmIndex& arm, const Eigen::VectorXd& qacc);

/// Compensated models (arm.h): the wrench that everything on the base (arm, devices, counter-arm,
/// thrusters) exerts on it when the base is held still (zero base acceleration, which is what a
/// compensator aims for), affine in the joint accelerations and the thrusts u:
///   w = B_arm qdd_arm + B_aux qdd_aux + T u + w0,   6 x n, 6 x n_aux, 6 x n_thrusters, 6,
/// world frame, moment about the mount point O. B_* are columns of -[sum m J_c; sum (c - O) x
/// m J_c + I J_w] over every body on the base; w0 comes from MuJoCo's force recursion at
/// qacc = 0 (the base's children's cfrc_int); column k of T is the wrench of thruster k per unit
/// ctrl. On a mounted base w is what the mount sensors measure.
struct BaseWrenchModel {
  Eigen::Matrix<double, 6, Eigen::Dynamic> B_arm;  ///< 6 x n ([N; N m] per rad/s^2)
  Eigen::Matrix<double, 6, Eigen::Dynamic> B_aux;  ///< 6 x n_aux (per rad/s^2 or m/s^2)
  Eigen::Matrix<double, 6, Eigen::Dynamic> T;      ///< 6 x n_thrusters (per unit ctrl)
  Eigen::Matrix<double, 6, 1> w0;                  ///< the wrench at zero accelerations, no thrust
};

/// The model at the state in `d` (scratch; requires ComputePosVel, with or without inertia;
/// overwrites qacc and the acceleration stage of `d`).
/// \param[in] m  the model (a compensated one, or any arm model)
/// \param[in,out] d  scratch data after ComputePosVel
/// \param[in] arm  the model's arm index
/// \return B_arm (6 x arm.n()), B_aux (6 x arm.n_aux()), T (6 x arm.thrusters.size()) and w0,
///         world frame, moment about O
BaseWrenchModel ComputeBaseWrenchModel(const mjModel* m, mjData* d, const ArmIndex& arm);

/// Force (N) and torque (N m) per unit ctrl of thruster `actuator` (a site actuator), world
/// frame, applied at its site: R gear[0:3] and R gear[3:6], R the site's orientation.
/// \param[in] m  the model
/// \param[in] d  data after mj_kinematics (the site's orientation)
/// \param[in] actuator  the actuator id of the thruster (a site actuator)
/// \param[out] force  force per unit ctrl (N), world frame
/// \param[out] torque  torque per unit ctrl (N m), world frame
void ThrusterUnitWrench(const mjModel* m, const mjData* d, int actuator, Eigen::Vector3d* force,
                        Eigen::Vector3d* torque);

}  // namespace basereact

#endif  // BASEREACT_MODEL_REACTION_MODEL_H_
