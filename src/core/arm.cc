#include "core/arm.h"

#include <string>

#include "core/errors.h"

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
    throw InputError(std::string("sensor '") + name + "' must be of its kind on site 'mount'");
  }
  return m->sensor_adr[id];
}

}  // namespace

ArmIndex IndexArm(const mjModel* m) {
  ArmIndex arm;
  arm.base_body = Require(m, mjOBJ_BODY, "base", "body");
  arm.link1_body = Require(m, mjOBJ_BODY, "link1", "body");
  arm.ee_site = Require(m, mjOBJ_SITE, "ee", "site");
  arm.mount_site = Require(m, mjOBJ_SITE, "mount", "site");
  arm.force_adr = SensorAddress(m, "mount_force", mjSENS_FORCE, arm.mount_site);
  arm.torque_adr = SensorAddress(m, "mount_torque", mjSENS_TORQUE, arm.mount_site);

  // joints: one optional free joint on the base, then the arm's hinges/slides
  for (int j = 0; j < m->njnt; ++j) {
    int type = m->jnt_type[j];
    if (type == mjJNT_FREE) {
      if (m->jnt_bodyid[j] != arm.base_body || arm.floating) {
        throw InputError("only the body 'base' may have a free joint");
      }
      arm.floating = true;
      arm.free_qpos = m->jnt_qposadr[j];
      arm.free_dof = m->jnt_dofadr[j];
    } else if (type == mjJNT_HINGE || type == mjJNT_SLIDE) {
      arm.joints.push_back(j);
      arm.qpos.push_back(m->jnt_qposadr[j]);
      arm.dofs.push_back(m->jnt_dofadr[j]);
      const char* name = mj_id2name(m, mjOBJ_JOINT, j);
      arm.names.push_back(name ? name : "joint" + std::to_string(j));
    } else {
      throw InputError("ball joints are not supported (use three hinges)");
    }
  }
  if (arm.joints.empty()) throw InputError("model has no hinge or slide joints");
  if (m->nv != arm.n() + (arm.floating ? 6 : 0)) throw InputError("unexpected number of DOFs");

  // actuators: exactly one joint actuator per arm joint
  arm.actuators.assign(arm.joints.size(), -1);
  for (int a = 0; a < m->nu; ++a) {
    if (m->actuator_trntype[a] != mjTRN_JOINT) continue;
    for (int i = 0; i < arm.n(); ++i) {
      if (m->actuator_trnid[2 * a] == arm.joints[i]) arm.actuators[i] = a;
    }
  }
  for (int i = 0; i < arm.n(); ++i) {
    if (arm.actuators[i] < 0) throw InputError("joint '" + arm.names[i] + "' has no actuator");
    int a = arm.actuators[i];
    if (m->actuator_gear[6 * a] != 1 || m->actuator_gaintype[a] != mjGAIN_FIXED ||
        m->actuator_gainprm[mjNGAIN * a] != 1 || m->actuator_biastype[a] != mjBIAS_NONE) {
      throw InputError("actuator of joint '" + arm.names[i] + "' must be a motor with gear 1");
    }
  }
  return arm;
}

}  // namespace basereact
