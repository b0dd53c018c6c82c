// Where the parts of a basereact arm model live in mjModel: joints, DOFs, sites, sensors.
//
// Model conventions (models/README section of the top-level README): bodies `base`, `link1`..;
// hinge joints `j1`..`jN` in chain order; an optional free joint on `base` (floating base);
// site `ee` at the tip, site `mount` at joint 1's origin carrying sensors `mount_force` and
// `mount_torque`; one motor per hinge.
#ifndef BASEREACT_CORE_ARM_H_
#define BASEREACT_CORE_ARM_H_

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace basereact {

struct ArmIndex {
  bool floating = false;  // base has a free joint
  int base_body = -1;     // body `base`
  int link1_body = -1;    // body `link1` (root of the moving arm)
  int free_qpos = -1;     // qpos address of the free joint (7 numbers), -1 when mounted
  int free_dof = -1;      // dof address of the free joint (6 numbers), -1 when mounted

  std::vector<int> joints;         // hinge/slide joint ids, model order
  std::vector<int> qpos;           // their qpos addresses
  std::vector<int> dofs;           // their dof addresses
  std::vector<int> actuators;      // actuator driving each joint (same order)
  std::vector<std::string> names;  // joint names

  int ee_site = -1;
  int mount_site = -1;
  int force_adr = -1;   // sensordata address of mount_force (3)
  int torque_adr = -1;  // sensordata address of mount_torque (3)

  int n() const { return static_cast<int>(joints.size()); }
};

// Indexes `m` by the conventions above. Throws InputError naming what is missing.
ArmIndex IndexArm(const mjModel* m);

}  // namespace basereact

#endif  // BASEREACT_CORE_ARM_H_
