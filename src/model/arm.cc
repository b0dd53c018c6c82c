#include "model/arm.h"

#include <Eigen/Core>
#include <string>

#include "model/model.h"
#include "sys/errors.h"

namespace basereact {
namespace {

int Require(const mjModel* m, mjtObj type, const char* name, const char* what) {
  int id = mj_name2id(m, type, name);
  if (id < 0) throw InputError(std::string("model has no ") + what + " named '" + name + "'");
  return id;
}

int SensorAddress(const mjModel* m, const char* name, mjtSensor type, int site) {
  int id = Require(m, mjOBJ_SENSOR, name, "sensor");
  if (m->sensor_type[id] != type || m->sensor_objid[id] != site) {
    throw InputError(std::string("sensor '") + name + "' must be of its kind on site '" +
                     mj_id2name(m, mjOBJ_SITE, site) + "'");
  }
  return m->sensor_adr[id];
}

// The motor driving joint j: a gear-1, fixed-gain, bias-free joint actuator; -1 if none.
int JointMotor(const mjModel* m, int j, const std::string& name) {
  int found = -1;
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == j) found = a;
  }
  if (found < 0) throw InputError("joint '" + name + "' has no actuator");
  int a = found;
  if (m->actuator_gear[6 * a] != 1 || m->actuator_gaintype[a] != mjGAIN_FIXED ||
      m->actuator_gainprm[mjNGAIN * a] != 1 || m->actuator_biastype[a] != mjBIAS_NONE) {
    throw InputError("actuator of joint '" + name + "' must be a motor with gear 1");
  }
  return a;
}

// The named bodies, sites and mount sensors every model has.
void IndexNamedObjects(const mjModel* m, ArmIndex* arm) {
  arm->base_body = Require(m, mjOBJ_BODY, "base", "body");
  arm->link1_body = Require(m, mjOBJ_BODY, "link1", "body");
  arm->ee_site = Require(m, mjOBJ_SITE, "ee", "site");
  arm->mount_site = Require(m, mjOBJ_SITE, "mount", "site");
  arm->force_adr = SensorAddress(m, "mount_force", mjSENS_FORCE, arm->mount_site);
  arm->torque_adr = SensorAddress(m, "mount_torque", mjSENS_TORQUE, arm->mount_site);
}

// Joints: one optional free joint on the base, the arm's hinges/slides (link1 subtree), and
// any auxiliary joints elsewhere on the base.
void IndexJoints(const mjModel* m, ArmIndex* arm) {
  for (int j = 0; j < m->njnt; ++j) {
    int type = m->jnt_type[j];
    std::string name = ObjectName(m, mjOBJ_JOINT, j);
    const int body = m->jnt_bodyid[j];
    if (body != arm->base_body && InSubtree(m, arm->base_body, body)) {
      // the structure the base hangs from (station base): unactuated support
      arm->support_joints.push_back(j);
      const int dofs = type == mjJNT_FREE ? 6 : type == mjJNT_BALL ? 3 : 1;
      for (int k = 0; k < dofs; ++k) arm->support_dofs.push_back(m->jnt_dofadr[j] + k);
      continue;
    }
    if (type == mjJNT_FREE) {
      if (m->jnt_bodyid[j] != arm->base_body || arm->floating) {
        throw InputError("only the body 'base' may have a free joint");
      }
      arm->floating = true;
      arm->free_qpos = m->jnt_qposadr[j];
      arm->free_dof = m->jnt_dofadr[j];
    } else if (type == mjJNT_HINGE || type == mjJNT_SLIDE) {
      if (!InSubtree(m, m->jnt_bodyid[j], arm->base_body)) {
        throw InputError("joint '" + name + "' is not on the robot (the 'base' subtree)");
      }
      bool on_arm = InSubtree(m, m->jnt_bodyid[j], arm->link1_body);
      (on_arm ? arm->joints : arm->aux_joints).push_back(j);
      (on_arm ? arm->qpos : arm->aux_qpos).push_back(m->jnt_qposadr[j]);
      (on_arm ? arm->dofs : arm->aux_dofs).push_back(m->jnt_dofadr[j]);
      (on_arm ? arm->names : arm->aux_names).push_back(name);
    } else {
      throw InputError("ball joints are not supported (use three hinges)");
    }
  }
  if (arm->joints.empty()) throw InputError("model has no hinge or slide joints on 'link1'");
  if (!arm->support_joints.empty()) arm->station_body = mj_name2id(m, mjOBJ_BODY, "station");
  if (!arm->support_joints.empty() && arm->station_body < 0) {
    throw InputError("joints above 'base' belong to the station base: its root body is 'station'");
  }
  if (m->nv != arm->n() + arm->n_aux() + (arm->floating ? 6 : 0) +
                   static_cast<int>(arm->support_dofs.size())) {
    throw InputError("unexpected number of DOFs");
  }
}

// Actuators: one motor per arm and auxiliary joint; site actuators on the base are thrusters.
void IndexActuators(const mjModel* m, ArmIndex* arm) {
  for (int i = 0; i < arm->n(); ++i) {
    arm->actuators.push_back(JointMotor(m, arm->joints[i], arm->names[i]));
  }
  for (int i = 0; i < arm->n_aux(); ++i) {
    arm->aux_actuators.push_back(JointMotor(m, arm->aux_joints[i], arm->aux_names[i]));
  }
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] == mjTRN_JOINT) continue;
    std::string name = ObjectName(m, mjOBJ_ACTUATOR, a);
    if (m->actuator_trntype[a] != mjTRN_SITE || m->actuator_trnid[2 * a + 1] >= 0 ||
        m->site_bodyid[m->actuator_trnid[2 * a]] != arm->base_body ||
        m->actuator_gaintype[a] != mjGAIN_FIXED || m->actuator_gainprm[mjNGAIN * a] != 1 ||
        m->actuator_biastype[a] != mjBIAS_NONE || m->actuator_dyntype[a] != mjDYN_NONE) {
      throw InputError("actuator '" + name +
                       "': only joint motors and thrusters (site "
                       "actuators on 'base', gain 1, no bias, no refsite) are supported");
    }
    arm->thrusters.push_back(a);
  }
}

// The arm's own reaction sensors (site `arm_mount` on link1, mounted compensated models).
void IndexArmMount(const mjModel* m, ArmIndex* arm) {
  arm->arm_site = mj_name2id(m, mjOBJ_SITE, "arm_mount");
  if (arm->arm_site < 0) return;
  if (m->site_bodyid[arm->arm_site] != arm->link1_body) {
    throw InputError("site 'arm_mount' must be on body 'link1'");
  }
  arm->arm_force_adr = SensorAddress(m, "arm_force", mjSENS_FORCE, arm->arm_site);
  arm->arm_torque_adr = SensorAddress(m, "arm_torque", mjSENS_TORQUE, arm->arm_site);
}

// The address of IMU sensor `name` of `type` on site `base_com` (`imu_site`).
int ImuSensorAddress(const mjModel* m, int imu_site, const char* name, mjtSensor type) {
  int id = Require(m, mjOBJ_SENSOR, name, "sensor");
  if (m->sensor_type[id] != type || m->sensor_objtype[id] != mjOBJ_SITE ||
      m->sensor_objid[id] != imu_site) {
    throw InputError(std::string("sensor '") + name + "' must be of its kind on site 'base_com'");
  }
  return m->sensor_adr[id];
}

// The base IMU (site `base_com` at the base's centre of mass, floating compensated models).
void IndexBaseImu(const mjModel* m, ArmIndex* arm) {
  arm->imu_site = mj_name2id(m, mjOBJ_SITE, "base_com");
  if (arm->imu_site >= 0) {
    const Eigen::Map<const Eigen::Vector3d> site_pos(m->site_pos + 3 * arm->imu_site);
    const Eigen::Map<const Eigen::Vector3d> base_com(m->body_ipos + 3 * arm->base_body);
    if (m->site_bodyid[arm->imu_site] != arm->base_body || (site_pos - base_com).norm() > 1e-9) {
      throw InputError("site 'base_com' must be on body 'base' at its centre of mass");
    }
    arm->imu_linacc_adr = ImuSensorAddress(m, arm->imu_site, "base_linacc", mjSENS_FRAMELINACC);
    arm->imu_angacc_adr = ImuSensorAddress(m, arm->imu_site, "base_angacc", mjSENS_FRAMEANGACC);
    arm->imu_angvel_adr = ImuSensorAddress(m, arm->imu_site, "base_angvel", mjSENS_FRAMEANGVEL);
  }
  if (arm->floating && arm->compensated() && arm->imu_site < 0) {
    throw InputError(
        "a floating base with devices, thrusters or a second arm needs the base IMU "
        "(site 'base_com', sensors base_linacc, base_angacc, base_angvel)");
  }
}

}  // namespace

bool InSubtree(const mjModel* m, int body, int root) {
  while (body > root) body = m->body_parentid[body];
  return body == root;
}

ArmIndex IndexArm(const mjModel* m) {
  ArmIndex arm;
  IndexNamedObjects(m, &arm);
  IndexJoints(m, &arm);
  IndexActuators(m, &arm);
  IndexArmMount(m, &arm);
  IndexBaseImu(m, &arm);
  return arm;
}

double AddedMass(const mjModel* m, const ArmIndex& arm) {
  double mass = 0;
  for (int b = arm.base_body + 1; b < m->nbody; ++b) {
    if (InSubtree(m, b, arm.base_body) && !InSubtree(m, b, arm.link1_body)) mass += m->body_mass[b];
  }
  return mass;
}

}  // namespace basereact
