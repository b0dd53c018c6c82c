// The truth model's actuators (realism/actuation.h): motor classes, the MJCF edits (torque limits,
// first-order filters, joint friction and damping, file references) and the torque-speed
// envelope.
#include "realism/actuation.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "model/arm.h"
#include "model/model.h"
#include "realism/realism.h"
#include "render/image.h"
#include "sys/errors.h"
#include "tests/cli_util.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

const char* const kArms[] = {"planar3", "planar4", "planar5", "spatial7"};

// Replaces the one occurrence of `from` in `text` by `to`.
void ReplaceOnce(std::string* text, const std::string& from, const std::string& to) {
  const size_t at = text->find(from);
  ASSERT_NE(at, std::string::npos) << from;
  ASSERT_EQ(text->find(from, at + 1), std::string::npos) << from;
  text->replace(at, from.size(), to);
}

// Every motor setting that edits the MJCF non-zero, in every class.
RealismSettings AllMotorSettings() {
  RealismSettings r;
  for (MotorSettings* c : {&r.arm_motor, &r.wheel, &r.proof_mass}) {
    c->limit = 7;
    c->time_constant_s = 0.01;
    c->friction = 0.3;
    c->damping = 0.1;
  }
  return r;
}

class ActuationTest : public MujocoTest {
 protected:
  // Loads models/<name>.xml and indexes it.
  void Load(const std::string& name) {
    path_ = SourcePath("models/" + name + ".xml");
    plain_ = LoadModel(path_);
    arm_ = IndexArm(plain_.get());
  }
  // The truth model of the loaded file under `r` (its text must not be empty).
  ModelPtr Truth(const RealismSettings& r) {
    const std::string xml = TruthModelXml(path_, plain_.get(), arm_, r);
    EXPECT_FALSE(xml.empty());
    return LoadModelFromString(xml);
  }
  // The class of the actuator named `name` of the loaded model under `r`.
  const MotorSettings* ClassOf(const std::string& name, const RealismSettings& r) {
    const int a = mj_name2id(plain_.get(), mjOBJ_ACTUATOR, name.c_str());
    EXPECT_GE(a, 0) << name;
    return a < 0 ? nullptr : MotorClasses(plain_.get(), arm_, r)[a];
  }

  fs::path path_;
  ModelPtr plain_;
  ArmIndex arm_;
};

// ---- motor classes ----------------------------------------------------------------------

TEST_F(ActuationTest, ClassesOfTheArmModelsAreAllArmMotors) {
  RealismSettings r;
  for (const char* arm : kArms) {
    for (const char* base : {"mounted", "floating"}) {
      Load(std::string(arm) + "_" + base);
      const std::vector<const MotorSettings*> classes = MotorClasses(plain_.get(), arm_, r);
      ASSERT_EQ(static_cast<int>(classes.size()), plain_->nu);
      for (const MotorSettings* c : classes) EXPECT_EQ(c, &r.arm_motor) << arm << " " << base;
    }
  }
}

TEST_F(ActuationTest, ClassesOfTheDevicesModelsAreWheelsAndProofMasses) {
  RealismSettings r;
  for (const char* arm : kArms) {
    for (const char* base : {"mounted", "floating"}) {
      Load(std::string(arm) + "_" + base + "_devices");
      ASSERT_EQ(arm_.n_aux(), 6);
      for (int a : arm_.actuators) EXPECT_EQ(MotorClasses(plain_.get(), arm_, r)[a], &r.arm_motor);
      for (const char* axis : {"x", "y", "z"}) {
        EXPECT_EQ(ClassOf(std::string("rw_") + axis + "_motor", r), &r.wheel) << arm << base;
        EXPECT_EQ(ClassOf(std::string("pm_") + axis + "_motor", r), &r.proof_mass) << arm << base;
      }
    }
  }
}

TEST_F(ActuationTest, ClassesOfTheBalancingModelsAreArmMotors) {
  RealismSettings r;
  for (const char* arm : kArms) {
    for (const char* base : {"mounted", "floating"}) {
      Load(std::string(arm) + "_" + base + "_balancing");
      ASSERT_GE(arm_.n_aux(), 3);
      const std::vector<const MotorSettings*> classes = MotorClasses(plain_.get(), arm_, r);
      for (int a = 0; a < plain_->nu; ++a) {
        EXPECT_EQ(classes[a], &r.arm_motor) << ObjectName(plain_.get(), mjOBJ_ACTUATOR, a);
      }
    }
  }
}

TEST_F(ActuationTest, ThrustersHaveNoMotorClass) {
  RealismSettings r;
  for (const char* arm : kArms) {
    Load(std::string(arm) + "_floating_thrusters");
    ASSERT_EQ(arm_.thrusters.size(), 6u);
    const std::vector<const MotorSettings*> classes = MotorClasses(plain_.get(), arm_, r);
    for (int a : arm_.thrusters) EXPECT_EQ(classes[a], nullptr) << arm;
    for (int a : arm_.actuators) EXPECT_EQ(classes[a], &r.arm_motor) << arm;
  }
}

// ---- the truth model's MJCF -------------------------------------------------------------

TEST_F(ActuationTest, IdealSettingsLeaveTheFileAsWritten) {
  RealismSettings ideal;
  RealismSettings speed_only;  // max_speed acts in the run loop, not in the file
  speed_only.arm_motor.max_speed = speed_only.wheel.max_speed = 10;
  RealismSettings no_such_motor;  // wheels and proof masses, on a model without them
  no_such_motor.wheel.limit = no_such_motor.proof_mass.friction = 1;
  Load("planar3_mounted");
  EXPECT_EQ(TruthModelXml(path_, plain_.get(), arm_, ideal), "");
  EXPECT_EQ(TruthModelXml(path_, plain_.get(), arm_, speed_only), "");
  EXPECT_EQ(TruthModelXml(path_, plain_.get(), arm_, no_such_motor), "");
  Load("spatial7_floating_devices");
  EXPECT_EQ(TruthModelXml(path_, plain_.get(), arm_, ideal), "");
  EXPECT_NE(TruthModelXml(path_, plain_.get(), arm_, no_such_motor), "");
}

TEST_F(ActuationTest, TorqueLimitClipsTheForce) {
  Load("planar3_mounted");
  RealismSettings r;
  r.arm_motor.limit = 2;
  ModelPtr truth = Truth(r);
  DataPtr d = MakeData(truth.get());
  const int m1 = mj_name2id(truth.get(), mjOBJ_ACTUATOR, "m1");
  ASSERT_GE(m1, 0);
  d->ctrl[m1] = 10;
  mj_forward(truth.get(), d.get());
  EXPECT_EQ(d->actuator_force[m1], 2);
  d->ctrl[m1] = -10;
  mj_forward(truth.get(), d.get());
  EXPECT_EQ(d->actuator_force[m1], -2);

  DataPtr plain_data = MakeData(plain_.get());
  plain_data->ctrl[m1] = 10;
  mj_forward(plain_.get(), plain_data.get());
  EXPECT_EQ(plain_data->actuator_force[m1], 10);
}

TEST_F(ActuationTest, FilterStepResponseHasTheTimeConstant) {
  Load("planar3_mounted");
  RealismSettings r;
  r.arm_motor.time_constant_s = 0.02;
  ModelPtr truth = Truth(r);
  ASSERT_EQ(truth->na, truth->nu);
  truth->opt.integrator = mjINT_RK4;
  truth->opt.timestep = 1e-3;
  DataPtr d = MakeData(truth.get());
  const int m2 = mj_name2id(truth.get(), mjOBJ_ACTUATOR, "m2");
  ASSERT_GE(m2, 0);
  EXPECT_EQ(truth->actuator_dyntype[m2], mjDYN_FILTER);
  d->ctrl[m2] = 1;  // a unit step at t = 0
  for (int i = 0; i < 20; ++i) mj_step(truth.get(), d.get());
  mj_forward(truth.get(), d.get());
  EXPECT_NEAR(d->time, 0.02, 1e-12);
  // one time constant: 1 - 1/e; RK4's error on this linear ODE at h = tau / 20 is ~1e-9
  EXPECT_NEAR(d->actuator_force[m2], 1 - std::exp(-1.0), 1e-3);
  EXPECT_NEAR(d->actuator_force[m2], 1 - std::exp(-1.0), 1e-6);  // tighter: RK4 integrates act
}

// Kinetic energy 0.5 qvel' M qvel (J) at d's state.
double KineticEnergy(const mjModel* m, mjData* d) {
  mj_forward(m, d);
  std::vector<mjtNum> Mv(m->nv);
  mj_mulM(m, d, Mv.data(), d->qvel);
  return 0.5 * mju_dot(d->qvel, Mv.data(), m->nv);
}

// The kinetic energy every 10 ms over 0.5 s from qvel = 1 rad/s on every joint, no command.
std::vector<double> CoastingEnergy(const mjModel* m) {
  DataPtr d = MakeData(m);
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = 1;
  std::vector<double> energy = {KineticEnergy(m, d.get())};
  const int steps = static_cast<int>(std::lround(0.5 / m->opt.timestep));
  for (int i = 1; i <= steps; ++i) {
    mj_step(m, d.get());
    if (i % 10 == 0) energy.push_back(KineticEnergy(m, d.get()));
  }
  return energy;
}

TEST_F(ActuationTest, FrictionAndDampingDissipateEnergy) {
  Load("planar3_mounted");
  const std::vector<double> free = CoastingEnergy(plain_.get());
  ASSERT_GT(free.front(), 0);
  // RK4 at 1 ms on this smooth, undamped system keeps the energy far better than 1e-6
  EXPECT_NEAR(free.back(), free.front(), 1e-6 * free.front());
  for (int which = 0; which < 2; ++which) {
    RealismSettings r;
    (which == 0 ? r.arm_motor.friction : r.arm_motor.damping) = which == 0 ? 0.5 : 0.2;
    ModelPtr truth = Truth(r);
    const std::vector<double> energy = CoastingEnergy(truth.get());
    ASSERT_EQ(energy.size(), free.size());
    EXPECT_EQ(energy.front(), free.front());
    for (size_t i = 1; i < energy.size(); ++i) {
      EXPECT_LT(energy[i], energy[i - 1]) << (which == 0 ? "friction" : "damping") << " at " << i;
    }
    EXPECT_LT(energy.back(), 0.99 * free.back()) << (which == 0 ? "friction" : "damping");
  }
}

TEST_F(ActuationTest, EveryModelCompilesWithEverySetting) {
  const RealismSettings r = AllMotorSettings();
  int models = 0;
  for (const auto& entry : fs::directory_iterator(SourcePath("models"))) {
    if (entry.path().extension() != ".xml") continue;
    ++models;
    SCOPED_TRACE(entry.path().filename().string());
    path_ = entry.path();
    plain_ = LoadModel(path_);
    arm_ = IndexArm(plain_.get());
    ModelPtr truth = Truth(r);
    ASSERT_EQ(truth->nu, plain_->nu);
    EXPECT_EQ(truth->njnt, plain_->njnt);
    EXPECT_EQ(truth->nbody, plain_->nbody);
    const std::vector<const MotorSettings*> classes = MotorClasses(plain_.get(), arm_, r);
    int motors = 0;
    for (int a = 0; a < plain_->nu; ++a) {  // by name: stateless actuators (thrusters) move first
      const std::string name = ObjectName(plain_.get(), mjOBJ_ACTUATOR, a);
      const int t = mj_name2id(truth.get(), mjOBJ_ACTUATOR, name.c_str());
      ASSERT_GE(t, 0) << name;
      if (!classes[a]) {
        EXPECT_EQ(truth->actuator_dyntype[t], mjDYN_NONE) << name;
        EXPECT_LT(t, plain_->nu - arm_.n() - arm_.n_aux()) << name;
        continue;
      }
      ++motors;
      EXPECT_EQ(truth->actuator_dyntype[t], mjDYN_FILTER) << name;
      EXPECT_EQ(truth->actuator_dynprm[mjNDYN * t], 0.01) << name;
      EXPECT_EQ(truth->actuator_gaintype[t], mjGAIN_FIXED) << name;
      EXPECT_EQ(truth->actuator_gainprm[mjNGAIN * t], 1) << name;
      EXPECT_EQ(truth->actuator_biastype[t], mjBIAS_NONE) << name;
      EXPECT_TRUE(truth->actuator_forcelimited[t]) << name;
      EXPECT_EQ(truth->actuator_forcerange[2 * t], -7) << name;
      EXPECT_EQ(truth->actuator_forcerange[2 * t + 1], 7) << name;
      const int j = truth->actuator_trnid[2 * t];
      EXPECT_EQ(ObjectName(truth.get(), mjOBJ_JOINT, j),
                ObjectName(plain_.get(), mjOBJ_JOINT, plain_->actuator_trnid[2 * a]));
      EXPECT_EQ(truth->dof_frictionloss[truth->jnt_dofadr[j]], 0.3) << name;
      EXPECT_EQ(truth->dof_damping[truth->jnt_dofadr[j]], 0.1) << name;
      EXPECT_EQ(truth->actuator_ctrlrange[2 * t], plain_->actuator_ctrlrange[2 * a]) << name;
      EXPECT_EQ(truth->actuator_ctrlrange[2 * t + 1], plain_->actuator_ctrlrange[2 * a + 1]);
    }
    EXPECT_EQ(motors, arm_.n() + arm_.n_aux());
    EXPECT_EQ(truth->na, motors);
    EXPECT_NO_THROW(IndexArm(truth.get()));  // still a basereact model
  }
  EXPECT_EQ(models, 28);  // the 4 arms x 2 bases, devices, balancing; 4 thrusters
}

// The names of actuators `ids` of `m`.
std::vector<std::string> ActuatorNames(const mjModel* m, const std::vector<int>& ids) {
  std::vector<std::string> names;
  for (int a : ids) names.push_back(ObjectName(m, mjOBJ_ACTUATOR, a));
  return names;
}

TEST_F(ActuationTest, StatelessActuatorsMoveBeforeFilteredOnes) {
  RealismSettings r;
  r.arm_motor.time_constant_s = 0.05;  // the wheels and proof masses stay stateless
  for (const char* name : {"planar3_floating_thrusters", "planar3_mounted_devices"}) {
    SCOPED_TRACE(name);
    Load(name);
    ModelPtr truth = Truth(r);
    const ArmIndex truth_arm = IndexArm(truth.get());
    const int stateless = plain_->nu - arm_.n();
    for (int a = 0; a < truth->nu; ++a) {
      EXPECT_EQ(truth->actuator_dyntype[a] != mjDYN_NONE, a >= stateless) << a;
    }
    // every kind in the file's order
    EXPECT_EQ(ActuatorNames(truth.get(), truth_arm.actuators),
              ActuatorNames(plain_.get(), arm_.actuators));
    EXPECT_EQ(ActuatorNames(truth.get(), truth_arm.aux_actuators),
              ActuatorNames(plain_.get(), arm_.aux_actuators));
    EXPECT_EQ(ActuatorNames(truth.get(), truth_arm.thrusters),
              ActuatorNames(plain_.get(), arm_.thrusters));
  }
  Load("planar3_mounted_devices");  // every motor filtered: the file's order
  r.wheel.time_constant_s = r.proof_mass.time_constant_s = 0.05;
  ModelPtr truth = Truth(r);
  for (int a = 0; a < truth->nu; ++a) {
    EXPECT_EQ(ObjectName(truth.get(), mjOBJ_ACTUATOR, a),
              ObjectName(plain_.get(), mjOBJ_ACTUATOR, a));
  }
}

TEST_F(ActuationTest, ExplicitSettingsOverrideDefaultClasses) {
  // planar3_mounted with its default joint damped and rough, written to a temp dir
  std::string xml = ReadText(SourcePath("models/planar3_mounted.xml"));
  ReplaceOnce(&xml, "limited=\"false\" damping=\"0\"",
              "limited=\"false\" damping=\"5\" frictionloss=\"3\"");
  const fs::path dir = FreshDir("basereact_actuation_test_", "defaults");
  path_ = dir / "model.xml";
  WriteText(path_, xml);
  plain_ = LoadModel(path_);
  arm_ = IndexArm(plain_.get());
  ASSERT_EQ(plain_->dof_damping[0], 5);
  RealismSettings r;
  r.arm_motor.damping = 0.2;  // friction 0: the file's value stays
  ModelPtr truth = Truth(r);
  for (int j : arm_.joints) {
    EXPECT_EQ(truth->dof_damping[truth->jnt_dofadr[j]], 0.2);
    EXPECT_EQ(truth->dof_frictionloss[truth->jnt_dofadr[j]], 3);
  }
}

TEST_F(ActuationTest, IncludesAndFilesResolveFromTheModelsDirectory) {
  // planar3_mounted split in two files, with a mesh in a meshdir and a texture file without a
  // texturedir; the truth text compiles from a string, away from that directory
  std::string xml = ReadText(SourcePath("models/planar3_mounted.xml"));
  const size_t begin = xml.find("<actuator>"), end = xml.find("</actuator>");
  ASSERT_NE(begin, std::string::npos);
  ASSERT_NE(end, std::string::npos);
  const std::string actuators = xml.substr(begin, end + 11 - begin);
  xml.replace(begin, end + 11 - begin, "<include file=\"parts/actuators.xml\"/>");
  ReplaceOnce(&xml, "<compiler ", "<compiler meshdir=\"meshes\" ");
  ReplaceOnce(&xml, "<asset>",
              "<asset>\n    <mesh name=\"tet\" file=\"tet.stl\"/>\n"
              "    <texture name=\"pic\" type=\"2d\" file=\"textures/pic.png\"/>");
  ReplaceOnce(&xml, "<site name=\"mount\"",
              "<geom name=\"tet\" type=\"mesh\" mesh=\"tet\"/>\n      <site name=\"mount\"");
  const fs::path dir = FreshDir("basereact_actuation_test_", "files");
  fs::create_directories(dir / "parts");
  fs::create_directories(dir / "meshes");
  // a nested include: relative to the main file's directory too (MuJoCo 2.2.2)
  WriteText(dir / "parts" / "actuators.xml",
            "<mujoco>\n  " + actuators + "\n  <include file=\"parts/empty.xml\"/>\n</mujoco>\n");
  WriteText(dir / "parts" / "empty.xml", "<mujoco>\n  <size njmax=\"100\"/>\n</mujoco>\n");
  WriteText(dir / "meshes" / "tet.stl", TetrahedronStl(0.1f));
  fs::create_directories(dir / "textures");
  Image pic;
  pic.width = pic.height = 4;
  pic.rgb.assign(3 * 4 * 4, 200);
  WritePng(dir / "textures" / "pic.png", pic);
  path_ = dir / "model.xml";
  WriteText(path_, xml);
  plain_ = LoadModel(path_);
  arm_ = IndexArm(plain_.get());
  ASSERT_EQ(plain_->nmesh, 1);
  ASSERT_EQ(plain_->ntex, 2);  // the grid and the picture

  RealismSettings r;
  r.arm_motor.limit = 3;
  const std::string truth_xml = TruthModelXml(path_, plain_.get(), arm_, r);
  EXPECT_EQ(truth_xml.find("<include"), std::string::npos);
  EXPECT_NE(truth_xml.find("meshdir=\"" + (dir / "meshes").string() + "/\""), std::string::npos)
      << truth_xml;
  ModelPtr truth = LoadModelFromString(truth_xml);
  EXPECT_EQ(truth->nmesh, 1);
  EXPECT_EQ(truth->nmeshvert, plain_->nmeshvert);
  EXPECT_EQ(truth->ntexdata, plain_->ntexdata);
  EXPECT_EQ(truth->njmax, 100);  // the nested include's
  ASSERT_EQ(truth->nu, 3);
  EXPECT_EQ(truth->actuator_forcerange[1], 3);

  // without the meshdir, the mesh's file itself is made absolute; with a texturedir, the
  // texture's file is relative to it
  std::string flat = xml;
  ReplaceOnce(&flat, "<compiler meshdir=\"meshes\" ", "<compiler texturedir=\"textures\" ");
  ReplaceOnce(&flat, "file=\"tet.stl\"", "file=\"meshes/tet.stl\"");
  ReplaceOnce(&flat, "file=\"textures/pic.png\"", "file=\"pic.png\"");
  WriteText(path_, flat);
  plain_ = LoadModel(path_);
  truth = LoadModelFromString(TruthModelXml(path_, plain_.get(), arm_, r));
  EXPECT_EQ(truth->nmeshvert, plain_->nmeshvert);
  EXPECT_EQ(truth->ntexdata, plain_->ntexdata);
}

TEST_F(ActuationTest, MismatchedModelIsBadInput) {
  Load("planar3_mounted");
  ModelPtr devices = LoadModel(SourcePath("models/planar3_mounted_devices.xml"));
  const ArmIndex devices_arm = IndexArm(devices.get());
  RealismSettings r;
  r.arm_motor.limit = 1;
  EXPECT_THROW(TruthModelXml(path_, devices.get(), devices_arm, r), InputError);
  EXPECT_THROW(TruthModelXml(SourcePath("models/no_such_model.xml"), plain_.get(), arm_, r),
               InputError);
}

// ---- the torque-speed envelope ----------------------------------------------------------

TEST_F(ActuationTest, SpeedLimitClipsAlongTheSpeedOnly) {
  Load("planar3_mounted");
  RealismSettings r;
  r.arm_motor.limit = 4;
  r.arm_motor.max_speed = 10;
  DataPtr d = MakeData(plain_.get());
  const int m1 = arm_.actuators[0], m2 = arm_.actuators[1];
  d->qvel[arm_.dofs[0]] = 5;   // half the no-load speed: L / 2 = 2 along it
  d->qvel[arm_.dofs[1]] = -5;  // m2 pushes against it below
  std::vector<mjtNum> ctrl = {3, 3.5, 0};
  EXPECT_EQ(LimitBySpeed(plain_.get(), arm_, r, d.get(), ctrl.data()), "m1 at its speed limit");
  EXPECT_EQ(ctrl[m1], 2);
  EXPECT_EQ(ctrl[m2], 3.5);  // against the speed: up to L
  ctrl = {-3, 0, 0};         // against the speed
  EXPECT_EQ(LimitBySpeed(plain_.get(), arm_, r, d.get(), ctrl.data()), "");
  EXPECT_EQ(ctrl[m1], -3);
  ctrl = {-5, 0, 0};  // against the speed, beyond L
  EXPECT_EQ(LimitBySpeed(plain_.get(), arm_, r, d.get(), ctrl.data()), "m1 at its torque limit");
  EXPECT_EQ(ctrl[m1], -4);
  d->qvel[arm_.dofs[0]] = 12;  // beyond the no-load speed: nothing along it
  ctrl = {1, 0, 0};
  EXPECT_EQ(LimitBySpeed(plain_.get(), arm_, r, d.get(), ctrl.data()), "m1 at its speed limit");
  EXPECT_EQ(ctrl[m1], 0);

  r.arm_motor.limit = 0;  // neither a limit nor a ctrlrange: skipped
  ctrl = {100, 0, 0};
  EXPECT_EQ(LimitBySpeed(plain_.get(), arm_, r, d.get(), ctrl.data()), "");
  EXPECT_EQ(ctrl[m1], 100);
}

TEST_F(ActuationTest, SpeedLimitUsesTheCtrlRangeWithoutALimit) {
  Load("planar3_mounted_devices");
  RealismSettings r;
  r.wheel.max_speed = 300;
  DataPtr d = MakeData(plain_.get());
  const int wheel = mj_name2id(plain_.get(), mjOBJ_ACTUATOR, "rw_z_motor");
  const int joint = mj_name2id(plain_.get(), mjOBJ_JOINT, "rw_z");
  ASSERT_GE(wheel, 0);
  ASSERT_GE(joint, 0);
  d->qvel[plain_->jnt_dofadr[joint]] = -150;
  std::vector<mjtNum> ctrl(plain_->nu, 0);
  ctrl[wheel] = -40;  // the ctrlrange bound, along the speed: 20 N m available
  EXPECT_EQ(LimitBySpeed(plain_.get(), arm_, r, d.get(), ctrl.data()),
            "rw_z_motor at its speed limit");
  EXPECT_EQ(ctrl[wheel], -20);
  for (int a = 0; a < plain_->nu; ++a) {
    if (a != wheel) {
      EXPECT_EQ(ctrl[a], 0);
    }
  }
  ctrl[wheel] = 40;  // against the speed: all of it
  EXPECT_EQ(LimitBySpeed(plain_.get(), arm_, r, d.get(), ctrl.data()), "");
  EXPECT_EQ(ctrl[wheel], 40);
}

}  // namespace
}  // namespace basereact
