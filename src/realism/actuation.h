// The truth model's actuators for realism (realism/realism.h): what the hardware does to a command.
//
// In the truth model (built from the MJCF by XML editing, tinyxml2), per motor class — the arm's
// joints and a counter-arm's ([realism.arm_motor]), reaction wheels ([realism.wheel]), proof
// masses ([realism.proof_mass]):
//  - limit: forcerange (forcelimited) on the actuator: MuJoCo clips the force;
//  - time_constant_s: the <motor> becomes a <general dyntype="filter" dynprm="tau"> (MuJoCo's
//    first-order activation, integrated with the state: the force lags the command);
//  - friction, damping: the joint's frictionloss (Coulomb) and damping (viscous).
// Armature (the models' gear inertia) stays as written: MuJoCo adds it to the joint-space inertia
// only, so the mount sensors do not see the rotor's reaction torque (docs/realism.md).
// max_speed (a torque-speed envelope) acts on the command in the run loop (LimitBySpeed).
#ifndef BASEREACT_REALISM_ACTUATION_H_
#define BASEREACT_REALISM_ACTUATION_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "model/arm.h"
#include "model/model.h"
#include "realism/realism.h"

namespace basereact {

// Which [realism] motor class drives each actuator of an indexed model (nu entries, pointers
// into `r`; null: none, i.e. a thruster). The arm's motors (ArmIndex::actuators) are arm motors;
// an auxiliary joint's motor (ArmIndex::aux_actuators) is
//  - a proof mass's (&r.proof_mass) when the joint is a slide;
//  - a reaction wheel's (&r.wheel) when the joint is a hinge of a balanced rotor: the only joint
//    of a body that is a direct child of `base`, has no child bodies, and whose centre of mass
//    lies on the hinge's axis (within 1 um); the devices models' wheel_x/y/z (hinges rw_*);
//  - otherwise an arm motor (&r.arm_motor): a counter-arm's hinge (arm2_j*: its links have
//    children or an off-axis centre of mass).
std::vector<const MotorSettings*> MotorClasses(const mjModel* m, const ArmIndex& arm,
                                               const RealismSettings& r);

// The physics steps per control tick of a run of model m (index arm) at control tick `dt` (s):
// r.physics_substeps, or for 0 the fewest that make the physics step no longer than the shortest
// time constant of the motor classes m has (MotorClasses); 1 without one, and under continuous
// control.
int ResolvedPhysicsSubsteps(const mjModel* m, const ArmIndex& arm, const RealismSettings& r,
                            double dt);

// The truth model's MJCF: `mjcf` with the motor classes' limits, filters, friction and damping
// (`plain` and `arm` are that file compiled as written and its index). Per actuator whose class
// (MotorClasses) has a non-zero
//  - limit L: forcelimited="true" forcerange="-L L" (intersected with a forcerange the file
//    already has, when that is tighter);
//  - time_constant_s tau: dyntype="filter" dynprm="tau"; a <motor> becomes the <general> it
//    stands for (gaintype fixed, gainprm 1, biastype none written out, so no default class
//    changes it), every other attribute kept; a <general> keeps its gain and bias;
//  - friction f, damping c (joint transmissions): the actuator's <joint> in <worldbody> gets an
//    explicit frictionloss="f", damping="c", overriding its default class. The settings are the
//    truth: they replace the file's values (a zero setting leaves the file's value).
// Actuator elements are matched to `plain`'s actuators by document order (their names checked).
// MuJoCo 2.2.2 requires stateless actuators before stateful ones: when a filter would put a
// stateless actuator after a stateful one (the thrusters after the arm's motors, or the wheels
// when only the arm's motors have a time constant), the stateless ones move to before the first
// stateful one, each kind in file order. The truth model's actuator ids may thus differ from
// `plain`'s: index it by IndexArm (ArmIndex keeps every kind's own order), never by `plain`'s ids.
// The text compiles from a string (LoadModelFromString): <include file> elements are replaced by
// the included files' contents (relative to the MJCF's directory, as MuJoCo does), <compiler
// meshdir/texturedir/assetdir> are made absolute, and so is every file* attribute none of them
// applies to (a mesh's, height field's or skin's without a meshdir, a texture's without a
// texturedir, any other element's). Returns "" when no motor setting that edits the file
// (limit, time_constant_s, friction, damping) is non-zero for a motor of the model (the file as
// written is the truth). Throws InputError when the file does not read or does not match `plain`.
std::string TruthModelXml(const std::filesystem::path& mjcf, const mjModel* plain,
                          const ArmIndex& arm, const RealismSettings& r);
// The same over a model composed from `mjcf` (its MJCF `text`, e.g. station/station.h's), relative
// paths resolved against mjcf's directory; text = null reads the file.
std::string TruthModelXml(const std::filesystem::path& mjcf, const std::string* text,
                          const mjModel* plain, const ArmIndex& arm, const RealismSettings& r);

// The torque-speed envelope: each motor with max_speed > 0 and limit L (its ctrlrange bound on
// the command's side when limit = 0 and the actuator is ctrllimited; skipped when neither)
// delivers at most L max(0, 1 - |w| / max_speed) in the direction of its speed w (rad/s, m/s: the
// qvel of its joint's dof) and L against it. Clips ctrl (nu) of the truth model at the speeds in
// `d`; returns the first clipped actuator's name and why ("<name> at its speed limit" when the
// envelope clipped a command along the speed, "<name> at its torque limit" when a command beyond
// L was clipped to L), or "". `arm` is IndexArm(m).
std::string LimitBySpeed(const mjModel* m, const ArmIndex& arm, const RealismSettings& r,
                         const mjData* d, mjtNum* ctrl);
// The same with the motor classes given (MotorClasses(m, arm, r), computed once per run).
std::string LimitBySpeed(const mjModel* m, const std::vector<const MotorSettings*>& classes,
                         const mjData* d, mjtNum* ctrl);

// What the nominal model knows of one arm joint's motor: the truth's [realism.arm_motor] class
// as its data sheet gives it, the friction with a knowledge error.
struct NominalJoint {
  double friction = 0;         // Coulomb friction (N m)
  double damping = 0;          // viscous friction (N m s/rad)
  double time_constant_s = 0;  // the motor's lag from command to torque (s)
  double limit = 0;            // torque limit (N m); 0 = none
};

// The nominal arm joints (arm.n() entries, arm order) of a run: each joint's friction and damping
// are the arm motor class's (the joint's own frictionloss and damping in `m` where the class's is
// 0: the file's values are then the truth's), times max(0, 1 + friction_sigma z) with z ~ N(0, 1)
// drawn per joint and quantity from the run's seed (stream "knowledge/joint/<name>"); the lag and
// the limit are the class's as given (a data sheet's figures). All zero for ideal motors.
// \param[in] m    the nominal model (its dofs' frictionloss and damping, as the MJCF has them)
// \param[in] arm  its index
// \param[in] r    the run's realism settings
std::vector<NominalJoint> NominalArmJoints(const mjModel* m, const ArmIndex& arm,
                                           const RealismSettings& r);

}  // namespace basereact

#endif  // BASEREACT_REALISM_ACTUATION_H_
