/// \file
/// Base reactions: what the arm does to what it is mounted on.
///
/// Convention (docs/concepts.md, "Conventions"): the wrench the robot exerts ON the station
/// (mounted base) or the arm exerts ON the base body (floating base), in the world frame, moment
/// about the mount point: joint 1's origin, site `mount`. N and N m.
#ifndef BASEREACT_MODEL_REACTION_H_
#define BASEREACT_MODEL_REACTION_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "model/arm.h"

namespace basereact {

/// A wrench: the base reaction, world frame, moment about the mount point O.
struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< force (N)
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  ///< moment (N m)
};

/// Measured reaction from the mount sensors after mj_forward (or mj_step) on `d`. The sensors read
/// the force and torque that the mount's parent exerts on the site's body subtree, in the site
/// frame; the reaction is its negative rotated to the world frame.
/// \param[in] d  data after mj_forward or mj_step (sensordata, site_xmat)
/// \param[in] arm  the model's arm index (site `mount`, sensors mount_force, mount_torque)
/// \return the reaction (N, N m), world frame, moment about the mount point O
Wrench MeasuredReaction(const mjData* d, const ArmIndex& arm);

/// The measured base reaction of any model (the run loop's measurement): the mount sensors, or on
/// a floating base with an IMU (compensated models) the net wrench that everything attached to
/// the base (arms, devices, thrusters) exerts on it, from the base's measured motion:
///   F = m a_c,   M_O = I_w alpha + w x I_w w + (c - O) x F,
/// with a_c, alpha, w the IMU readings at the base COM c (world frame), I_w the base's inertia
/// in the world frame, O the mount point. Without devices both give the same wrench.
/// \param[in] m  the model (the base's mass and inertia)
/// \param[in] d  data after mj_forward or mj_step (sensordata, body and site poses)
/// \param[in] arm  the model's arm index
/// \return the reaction (N, N m), world frame, moment about the mount point O
Wrench MeasuredBaseReaction(const mjModel* m, const mjData* d, const ArmIndex& arm);

/// The arm's own measured reaction: sensors arm_force/arm_torque when the model has them
/// (mounted compensated models), the mount sensors otherwise.
/// \param[in] d  data after mj_forward or mj_step (sensordata, site_xmat)
/// \param[in] arm  the model's arm index
/// \return the reaction (N, N m), world frame, moment about joint 1's origin
Wrench MeasuredArmReaction(const mjData* d, const ArmIndex& arm);

/// Eq. 4 with scalar weights: G = w_force |F|^2 + w_moment |M|^2.
/// \param[in] w  the wrench (N, N m)
/// \param[in] w_force  W_F, the weight of |F|^2 (eq. 4)
/// \param[in] w_moment  W_M, the weight of |M|^2 (eq. 4)
/// \return G (N^2 for unit weights)
double ReactionCost(const Wrench& w, double w_force, double w_moment);

/// The same reaction computed independently, from the momentum of the moving arm (the `link1`
/// subtree) and its rate of change, without MuJoCo's force recursion:
///   F = -dP/dt,   M = -(dL_O/dt + v_O x P),
/// with P the arm's linear momentum, L_O its angular momentum about the mount point O moving
/// with velocity v_O. P and L_O are linear in qvel, so d/dt = (d/dq) qvel + (.)(qvel -> qacc);
/// the q-derivative is a central difference of step `eps` along qvel. Uses `scratch` freely.
/// \param[in] m  the model
/// \param[in,out] scratch  scratch data of `m` (qpos and its position stage are overwritten)
/// \param[in] qpos  positions (dim model.nq)
/// \param[in] qvel  velocities (dim model.nv)
/// \param[in] qacc  accelerations (dim model.nv)
/// \param[in] arm  the model's arm index (the `link1` subtree, site `mount`)
/// \param[in] eps  the central difference's step along qvel (s)
/// \return the reaction (N, N m), world frame, moment about the mount point O
Wrench ReactionFromMomentum(const mjModel* m, mjData* scratch, const ArmIndex& arm,
                            const double* qpos, const double* qvel, const double* qacc,
                            double eps = 1e-6);

/// Floating base motion relative to its start pose (p0, R0), world frame.
struct BaseMotion {
  Eigen::Vector3d displacement = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d rotation = Eigen::Vector3d::Zero();      ///< rotation vector log(R R0^T), rad
  Eigen::Vector3d lin_acc = Eigen::Vector3d::Zero();       ///< m/s^2 of the base origin
  Eigen::Vector3d ang_acc = Eigen::Vector3d::Zero();       ///< rad/s^2
};
/// Requires mj_forward on `d` (qacc); arm.floating.
/// \param[in] d  data after mj_forward (body `base` pose, qacc)
/// \param[in] arm  the model's arm index (arm.floating)
/// \param[in] p0  the base's start position (m, world frame)
/// \param[in] R0  its start orientation (world from base)
/// \return displacement, rotation vector and accelerations of the base origin, world frame
BaseMotion MeasureBaseMotion(const mjData* d, const ArmIndex& arm, const Eigen::Vector3d& p0,
                             const Eigen::Matrix3d& R0);

}  // namespace basereact

#endif  // BASEREACT_MODEL_REACTION_H_
