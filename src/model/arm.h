/// \file
/// Where the parts of a basereact arm model live in mjModel: joints, DOFs, sites, sensors.
///
/// Model conventions (docs/models.md): bodies `base`, `link1`..;
/// hinge joints `j1`..`jN` in chain order; an optional free joint on `base` (floating base);
/// site `ee` at the tip, site `mount` at joint 1's origin carrying sensors `mount_force` and
/// `mount_torque`; one motor per hinge.
///
/// The arm is the `link1` subtree. Compensated models (models/*_devices, *_thrusters,
/// *_balancing; docs/models.md) add, on the base: auxiliary joints outside that
/// subtree (reaction wheels, proof masses, a counter-arm), each with a motor; site actuators on
/// the base (thrusters); sensors `arm_force`/`arm_torque` at site `arm_mount` on link1 (the arm's
/// own reaction, mounted bases); and a base IMU (floating bases: `base_linacc`, `base_angacc`,
/// `base_angvel` on site `base_com`), from which the net wrench on the base is measured.
#ifndef BASEREACT_MODEL_ARM_H_
#define BASEREACT_MODEL_ARM_H_

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace basereact {

/// The model's ids and addresses of the arm's parts (MuJoCo ids; -1 when absent).
struct ArmIndex {
  bool floating = false;  ///< base has a free joint
  int base_body = -1;     ///< body `base`
  int link1_body = -1;    ///< body `link1` (root of the moving arm)
  int free_qpos = -1;     ///< qpos address of the free joint (7 numbers), -1 when mounted
  int free_dof = -1;      ///< dof address of the free joint (6 numbers), -1 when mounted

  std::vector<int> joints;         ///< hinge/slide joint ids, model order
  std::vector<int> qpos;           ///< their qpos addresses
  std::vector<int> dofs;           ///< their dof addresses
  std::vector<int> actuators;      ///< actuator driving each joint (same order)
  std::vector<std::string> names;  ///< joint names

  int ee_site = -1;     ///< site `ee` (the end-effector)
  int mount_site = -1;  ///< site `mount` (joint 1's origin, on the base)
  int force_adr = -1;   ///< sensordata address of mount_force (3)
  int torque_adr = -1;  ///< sensordata address of mount_torque (3)

  /// compensated models only (empty / -1 otherwise)
  std::vector<int> aux_joints;         ///< auxiliary joint ids, model order
  std::vector<int> aux_qpos;           ///< their qpos addresses
  std::vector<int> aux_dofs;           ///< their dof addresses
  std::vector<int> aux_actuators;      ///< their motors
  std::vector<std::string> aux_names;  ///< their names
  std::vector<int> thrusters;          ///< site actuators on the base
  int arm_site = -1;                   ///< arm_mount on link1, at joint 1's origin (mounted)
  int arm_force_adr = -1;              ///< sensordata address of arm_force (3)
  int arm_torque_adr = -1;             ///< sensordata address of arm_torque (3)
  int imu_site = -1;                   ///< base_com (floating)
  int imu_linacc_adr = -1;             ///< sensordata address of base_linacc (3, m/s^2)
  int imu_angacc_adr = -1;             ///< sensordata address of base_angacc (3, rad/s^2)
  int imu_angvel_adr = -1;             ///< sensordata address of base_angvel (3, rad/s)

  /// station base (station/station.h): the joints of the structure the base hangs from (the free
  /// joint of body `station`, the spring joints of body `rack`), unactuated; empty otherwise
  std::vector<int> support_joints;  ///< their joint ids, model order
  std::vector<int> support_dofs;    ///< their dof addresses
  int station_body = -1;            ///< body `station`

  /// \return the number of arm joints n (joints.size())
  int n() const { return static_cast<int>(joints.size()); }  ///< number of arm joints
  /// \return true when the base hangs from a station (station_body >= 0)
  bool station() const { return station_body >= 0; }  ///< a station base
  /// \return the number of auxiliary joints n_aux (aux_joints.size())
  int n_aux() const { return static_cast<int>(aux_joints.size()); }  ///< auxiliary joints
  /// Whether the base carries devices, a counter-arm or thrusters.
  /// \return true when the model has auxiliary joints or thrusters
  bool compensated() const { return !aux_joints.empty() || !thrusters.empty(); }
};

/// Indexes `m` by the conventions above. Throws InputError naming what is missing.
/// A floating compensated model must have the base IMU (otherwise the net wrench on the base,
/// which devices and thrusters also act on, would not be measured).
/// \param[in] m  the model (a basereact arm model, docs/models.md)
/// \return its ids and addresses (MuJoCo ids, qpos/dof/sensordata addresses; -1 when absent)
ArmIndex IndexArm(const mjModel* m);

/// Whether `body` is `root` or below it (MuJoCo numbers a parent before its children).
/// \param[in] m  the model
/// \param[in] body  a body id (0 .. m->nbody - 1)
/// \param[in] root  the subtree's root body id
/// \return true when `body` is `root` or one of its descendants
bool InSubtree(const mjModel* m, int body, int root);

/// Mass (kg) on the base that is not the arm: devices, a counter-arm (0 for the arm models).
/// \param[in] m  the model
/// \param[in] arm  its index (IndexArm(m))
/// \return the summed mass (kg) of the bodies below `base` outside the `link1` subtree
double AddedMass(const mjModel* m, const ArmIndex& arm);

}  // namespace basereact

#endif  // BASEREACT_MODEL_ARM_H_
