// Bring your own arm (`[robot]` in a scenario, docs/robot.md): any MJCF manipulator, or a URDF
// one (compiled by MuJoCo and saved as MJCF first: compose/urdf.h), composed, at the XML level
// (tinyxml2; MuJoCo 2.2.2 has no model-editing API), into a model with the project's conventions
// (model/arm.h), so everything downstream runs it unchanged:
//   - body `base` (the user's base body, renamed; moved to the worldbody if nested): welded
//     (mounted: its joints removed) or given a free joint `base_free` and the base inertia
//     (floating: a uniform cube centred at joint 1, as the shipped floating arms);
//   - the arm joints (default: every hinge and slide on the chain from base to tip, in model
//     order) renamed j1..jN, the body of j1 renamed `link1`; every other joint below the base
//     (gripper fingers, other branches) removed, i.e. locked at its reference angle;
//   - site `mount` at j1's origin (on `base` when mounted, on `link1` when floating, as the
//     shipped floating arms: a force sensor on a free-joint body reads ~0) with sensors
//     `mount_force`/`mount_torque`; site `ee` at the tip;
//   - a torque motor m<i> (gear 1, no limits) per arm joint; every actuator of the file removed
//     with what refers to it or to a removed joint (sensors, tendons, equalities) and the
//     keyframes (their qpos/ctrl no longer fit), each listed in ComposedRobot::removed;
//   - the arm joints' armature set when asked (else the file's);
//   - zero gravity, RK4, contacts disabled unless kept; includes inlined and mesh, texture,
//     hfield and skin paths made absolute, so the model runs from any directory.
#ifndef BASEREACT_COMPOSE_ROBOT_MODEL_H_
#define BASEREACT_COMPOSE_ROBOT_MODEL_H_

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace basereact {

// [robot] of a scenario.
struct RobotSpec {
  std::filesystem::path mjcf;  // the manipulator's MJCF (absolute or relative to the cwd), or
  std::filesystem::path urdf;  // its URDF (exactly one of the two given)
  std::map<std::string, std::filesystem::path> packages;  // URDF: package://NAME/ -> directory
  bool balance_inertia = false;                           // URDF: MuJoCo's balanceinertia
  std::vector<double> armature;  // kg m^2: empty (the file's), one for every arm joint, or N
  std::string base;              // body name
  std::string tip_site;          // a site, or
  std::string tip_body;          // a body plus tip_offset (m, in the body's frame)
  std::array<double, 3> tip_offset = {0, 0, 0};
  std::vector<std::string> joints;  // empty: the chain from base to tip
  std::string home;                 // keyframe name, or empty
  bool floating = false;            // free joint on the base (else welded)
  bool contacts = false;            // keep the file's contacts
  double base_mass = 100;           // kg (floating)
  std::array<double, 3> base_inertia = {16.6667, 16.6667, 16.6667};  // kg m^2 (floating)
};

// The composed model and what composing it did.
struct ComposedRobot {
  std::string xml;                   // the composed MJCF
  std::vector<std::string> joints;   // the file's names of j1..jN (dim N)
  std::vector<std::string> locked;   // the joints below the base removed (locked at 0)
  std::vector<std::string> removed;  // e.g. "actuator 'shoulder_pos'", "keyframe 'home'"
  std::vector<double> home_deg;      // the home keyframe's arm angles (deg, dim N); empty if none
};

// Composes the model (the layout above) from spec.mjcf or spec.urdf. Throws InputError with the
// reason when the file cannot be read or compiled by MuJoCo 2.2.2 (its message, and for an
// unknown attribute, element or keyword a hint that the file needs a newer MuJoCo), a URDF is
// bad (compose/urdf.h), a mesh or other asset file is missing (its path), a body, joint, site or
// keyframe does not exist, a joint is off the base-tip chain or is a ball or free joint, the
// armature does not have 1 or N values, or the project's names clash with the file's.
ComposedRobot ComposeRobotModel(const RobotSpec& spec);

// The devices of `base-actuators` for a composed arm, scaled from the shipped arms'
// (models/generate_variants.py, reference: planar3, arm mass 3 kg, reach 3 m) by the arm's mass
// M (kg, the link1 subtree) and reach L (m, the chain's length from joint 1 to the tip at qpos0):
// masses and forces x M / 3 kg, lengths x L / 3 m, inertias and torques x M L^2 / 27 kg m^2.
struct DeviceSizing {
  double arm_mass = 0, reach = 0;  // kg, m
  double wheel_mass = 0, wheel_spin_inertia = 0, wheel_transverse = 0, wheel_max_torque = 0;
  double pm_mass = 0, pm_inertia = 0, pm_stroke = 0, pm_max_force = 0;
  double offset = 0, depth = 0;           // devices' spacing and depth below joint 1 (m)
  double thrust_max = 0, couple_max = 0;  // N, N m
};
DeviceSizing SizeDevices(const std::string& composed_xml);

// The variant `variant` ("devices": three reaction wheels rw_x/y/z and three proof masses
// pm_x/y/z on the base; "thrusters": six site actuators thr_* at the base's centre of mass) of
// a composed model, with the sensors model/arm.h expects: arm_mount/arm_force/arm_torque on link1
// (mounted), the base IMU base_com/base_linacc/base_angacc/base_angvel (floating). Throws
// InputError for another variant (the counter-arm of balancing-arm is designed for the shipped
// arms' link geometry only).
std::string RobotVariantXml(const std::string& composed_xml, const std::string& variant,
                            bool floating);

// The shipped robots: the model families of models/ (e.g. "planar3", "spatial7"), sorted.
std::vector<std::string> ShippedRobots(const std::filesystem::path& models_dir);

}  // namespace basereact

#endif  // BASEREACT_COMPOSE_ROBOT_MODEL_H_
