// Checks the eight arm models in models/ against the conventions the rest of the code relies
// on: names, joint layout, the paper's inertial parameters, the mount sensors, and that the
// models are contact-free, gravity-free and at rest when nothing drives them.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <optional>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "model/model.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

constexpr double kTol = 1e-12;
constexpr double kIxx = 0.001;  // Replaces the paper's Ixx = 0, which MuJoCo rejects.

struct LinkSpec {
  double length;
  double mass;
  double iyy;
  double izz;
};
constexpr LinkSpec kStandardLink{1.0, 1.0, 0.75, 0.75};
constexpr LinkSpec kHandLink{0.25, 2.0, 0.281, 0.281};

struct HingeSpec {
  std::string name;
  int link;  // 1-based: the hinge moves body "link<link>".
  std::array<double, 3> axis;
  double armature;
};

enum class Arm { kPlanar3, kPlanar4, kPlanar5, kSpatial7 };

struct ArmSpec {
  std::vector<LinkSpec> links;
  std::vector<HingeSpec> hinges;
  bool planar;
  std::array<double, 3> joint1;  // World position of joint 1 (and of the base) at qpos0.
};

constexpr std::array<double, 3> kX{1, 0, 0};
constexpr std::array<double, 3> kY{0, 1, 0};
constexpr std::array<double, 3> kZ{0, 0, 1};

ArmSpec SpecFor(Arm arm) {
  ArmSpec spec;
  if (arm == Arm::kSpatial7) {
    spec.links = {kStandardLink, kStandardLink, kHandLink};
    spec.hinges = {{"j1", 1, kZ, 0.0}, {"j2", 1, kY, 0.0}, {"j3", 1, kX, 0.01}, {"j4", 2, kY, 0.0},
                   {"j5", 3, kY, 0.0}, {"j6", 3, kZ, 0.0}, {"j7", 3, kX, 0.01}};
    spec.planar = false;
    spec.joint1 = {0, 0, 0};
    return spec;
  }
  const int standard_links = arm == Arm::kPlanar3 ? 3 : 4;
  spec.links.assign(standard_links, kStandardLink);
  if (arm == Arm::kPlanar5) spec.links.push_back(kHandLink);
  for (int i = 1; i <= static_cast<int>(spec.links.size()); ++i) {
    spec.hinges.push_back({"j" + std::to_string(i), i, kZ, 0.0});
  }
  spec.planar = true;
  spec.joint1 = {1, 1, 0};
  return spec;
}

struct ModelCase {
  const char* name;  // File stem under models/.
  Arm arm;
  bool floating;
};

constexpr ModelCase kPlanarCases[] = {
    {"planar3_mounted", Arm::kPlanar3, false}, {"planar3_floating", Arm::kPlanar3, true},
    {"planar4_mounted", Arm::kPlanar4, false}, {"planar4_floating", Arm::kPlanar4, true},
    {"planar5_mounted", Arm::kPlanar5, false}, {"planar5_floating", Arm::kPlanar5, true},
};
constexpr ModelCase kSpatialCases[] = {
    {"spatial7_mounted", Arm::kSpatial7, false},
    {"spatial7_floating", Arm::kSpatial7, true},
};

// Names the case in gtest's failure messages ("where GetParam() = planar3_mounted").
void PrintTo(const ModelCase& c, std::ostream* os) { *os << c.name; }

std::vector<ModelCase> AllCases() {
  std::vector<ModelCase> cases(std::begin(kPlanarCases), std::end(kPlanarCases));
  cases.insert(cases.end(), std::begin(kSpatialCases), std::end(kSpatialCases));
  return cases;
}

std::string CaseName(const ::testing::TestParamInfo<ModelCase>& info) { return info.param.name; }

std::string LinkName(int i) { return "link" + std::to_string(i); }

// Expects a[0..2] == b[0..2] to within kTol, naming `what` on failure.
void ExpectVec3(const mjtNum* a, const std::array<double, 3>& b, const std::string& what) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(a[k], b[k], kTol) << what << "[" << k << "]";
}

void ExpectIdentityQuat(const mjtNum* q, const std::string& what) {
  EXPECT_NEAR(q[0], 1.0, kTol) << what;
  for (int k = 1; k < 4; ++k) EXPECT_NEAR(q[k], 0.0, kTol) << what << "[" << k << "]";
}

class ModelTest : public MujocoTest, public ::testing::WithParamInterface<ModelCase> {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    spec_ = SpecFor(GetParam().arm);
    const auto path = SourcePath(std::string("models/") + GetParam().name + ".xml");
    ASSERT_NO_THROW(model_ = LoadModel(path)) << path;
    ASSERT_NE(model_, nullptr);
    data_ = MakeData(model_.get());
  }

  int Id(mjtObj type, const std::string& name) const {
    return mj_name2id(model_.get(), type, name.c_str());
  }
  int NumHinges() const { return static_cast<int>(spec_.hinges.size()); }
  int NumLinks() const { return static_cast<int>(spec_.links.size()); }
  bool Floating() const { return GetParam().floating; }

  // Sets a random joint state and random controls. In floating models the base gets a random
  // pose and velocity; in planar models everything (base included) stays in the xy plane.
  void RandomState(std::mt19937* rng) {
    mjModel* m = model_.get();
    mjData* d = data_.get();
    std::uniform_real_distribution<double> angle(-mjPI, mjPI);
    std::uniform_real_distribution<double> unit(-1.0, 1.0);
    mju_copy(d->qpos, m->qpos0, m->nq);
    mju_zero(d->qvel, m->nv);
    if (Floating()) {
      const int qadr = m->jnt_qposadr[0];
      const int vadr = m->jnt_dofadr[0];
      d->qpos[qadr + 0] += unit(*rng);
      d->qpos[qadr + 1] += unit(*rng);
      mjtNum axis[3] = {0, 0, 1};
      if (!spec_.planar) {
        axis[0] = unit(*rng);
        axis[1] = unit(*rng);
        d->qpos[qadr + 2] += unit(*rng);
        mju_normalize3(axis);
      }
      mju_axisAngle2Quat(d->qpos + qadr + 3, axis, angle(*rng));
      d->qvel[vadr + 0] = unit(*rng);
      d->qvel[vadr + 1] = unit(*rng);
      d->qvel[vadr + 5] = unit(*rng);
      if (!spec_.planar) {
        d->qvel[vadr + 2] = unit(*rng);
        d->qvel[vadr + 3] = unit(*rng);
        d->qvel[vadr + 4] = unit(*rng);
      }
    }
    for (const HingeSpec& hinge : spec_.hinges) {
      const int j = Id(mjOBJ_JOINT, hinge.name);
      if (j < 0) {
        ADD_FAILURE() << "no joint " << hinge.name;
        continue;
      }
      d->qpos[m->jnt_qposadr[j]] = angle(*rng);
      d->qvel[m->jnt_dofadr[j]] = 2.0 * unit(*rng);
    }
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = 5.0 * unit(*rng);
  }

  // Runs mj_forward on the current state and returns (sensordata, qacc).
  std::vector<double> ForwardReadings() {
    mj_forward(model_.get(), data_.get());
    std::vector<double> out(data_->sensordata, data_->sensordata + model_->nsensordata);
    out.insert(out.end(), data_->qacc, data_->qacc + model_->nv);
    return out;
  }

  // Mount force/torque readings and qacc for one random state, before and after multiplying
  // every link's Ixx by 10.
  void ReadingsForIxxChange(std::vector<double>* before, std::vector<double>* after) {
    std::mt19937 rng(20240613);
    RandomState(&rng);
    *before = ForwardReadings();
    for (int i = 1; i <= NumLinks(); ++i) {
      const int b = Id(mjOBJ_BODY, LinkName(i));
      ASSERT_GE(b, 0) << LinkName(i);
      model_->body_inertia[3 * b + 0] *= 10.0;
    }
    *after = ForwardReadings();
    ASSERT_EQ(before->size(), after->size());
  }

  ArmSpec spec_;
  ModelPtr model_;
  DataPtr data_;
};

class PlanarModelTest : public ModelTest {};
class SpatialModelTest : public ModelTest {};

TEST_P(ModelTest, LoadsGravityFreeRk4WithoutContacts) {
  const mjModel* m = model_.get();
  EXPECT_EQ(std::string(m->names), GetParam().name) << "model name";
  EXPECT_EQ(m->opt.timestep, 0.001);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(m->opt.gravity[k], 0.0) << "gravity[" << k << "]";
  ASSERT_GT(m->ngeom, 0);
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    EXPECT_EQ(m->geom_contype[g], 0) << "geom " << (name ? name : "?");
    EXPECT_EQ(m->geom_conaffinity[g], 0) << "geom " << (name ? name : "?");
  }
  EXPECT_EQ(m->npair, 0) << "explicit contact pairs bypass contype/conaffinity";
  std::mt19937 rng(7);
  RandomState(&rng);
  mj_forward(m, data_.get());
  EXPECT_EQ(data_->ncon, 0);
}

TEST_P(ModelTest, JointsAndMotorsMatchSpec) {
  const mjModel* m = model_.get();
  const int floating = Floating() ? 1 : 0;
  ASSERT_EQ(m->njnt, NumHinges() + floating);
  EXPECT_EQ(m->nq, NumHinges() + 7 * floating);
  EXPECT_EQ(m->nv, NumHinges() + 6 * floating);

  const int base = Id(mjOBJ_BODY, "base");
  ASSERT_EQ(base, 1) << "body 1 must be 'base'";
  EXPECT_EQ(m->body_parentid[base], 0);
  if (Floating()) {
    EXPECT_EQ(Id(mjOBJ_JOINT, "base_free"), 0);
    EXPECT_EQ(m->jnt_type[0], mjJNT_FREE);
    EXPECT_EQ(m->jnt_bodyid[0], base);
    EXPECT_EQ(m->body_jntnum[base], 1);
  } else {
    EXPECT_EQ(m->body_jntnum[base], 0);
    EXPECT_EQ(m->body_weldid[base], 0) << "mounted base must be welded to the world";
  }
  for (int j = floating; j < m->njnt; ++j) {
    EXPECT_NE(m->jnt_type[j], mjJNT_FREE) << "joint " << j;
  }

  ASSERT_EQ(m->nbody, 2 + NumLinks());
  for (int i = 1; i <= NumLinks(); ++i) {
    const int body = Id(mjOBJ_BODY, LinkName(i));
    ASSERT_EQ(body, base + i) << LinkName(i);
    EXPECT_EQ(m->body_parentid[body], body - 1) << LinkName(i);
  }

  for (int h = 0; h < NumHinges(); ++h) {
    const HingeSpec& hinge = spec_.hinges[h];
    const int j = h + floating;
    const char* name = mj_id2name(m, mjOBJ_JOINT, j);
    ASSERT_NE(name, nullptr) << "joint " << j;
    EXPECT_EQ(std::string(name), hinge.name) << "joint " << j;
    EXPECT_EQ(m->jnt_type[j], mjJNT_HINGE) << hinge.name;
    EXPECT_EQ(m->jnt_bodyid[j], Id(mjOBJ_BODY, LinkName(hinge.link))) << hinge.name;
    ExpectVec3(m->jnt_axis + 3 * j, hinge.axis, hinge.name + " axis");
    ExpectVec3(m->jnt_pos + 3 * j, {0, 0, 0}, hinge.name + " pos");
    EXPECT_EQ(m->jnt_limited[j], 0) << hinge.name;
    EXPECT_EQ(m->jnt_stiffness[j], 0.0) << hinge.name;
    EXPECT_EQ(m->dof_damping[m->jnt_dofadr[j]], 0.0) << hinge.name;
    EXPECT_EQ(m->dof_frictionloss[m->jnt_dofadr[j]], 0.0) << hinge.name;
    EXPECT_EQ(m->qpos0[m->jnt_qposadr[j]], 0.0) << hinge.name;
  }

  ASSERT_EQ(m->nu, NumHinges());
  for (int a = 0; a < m->nu; ++a) {
    const std::string motor = "m" + std::to_string(a + 1);
    const char* name = mj_id2name(m, mjOBJ_ACTUATOR, a);
    ASSERT_NE(name, nullptr) << "actuator " << a;
    EXPECT_EQ(std::string(name), motor);
    EXPECT_EQ(m->actuator_trntype[a], mjTRN_JOINT) << motor;
    EXPECT_EQ(m->actuator_trnid[2 * a], Id(mjOBJ_JOINT, spec_.hinges[a].name)) << motor;
    EXPECT_EQ(m->actuator_dyntype[a], mjDYN_NONE) << motor;
    EXPECT_EQ(m->actuator_gaintype[a], mjGAIN_FIXED) << motor;
    EXPECT_EQ(m->actuator_gainprm[mjNGAIN * a], 1.0) << motor;
    EXPECT_EQ(m->actuator_biastype[a], mjBIAS_NONE) << motor;
    EXPECT_EQ(m->actuator_gear[6 * a], 1.0) << motor;
    for (int k = 1; k < 6; ++k) EXPECT_EQ(m->actuator_gear[6 * a + k], 0.0) << motor;
    EXPECT_EQ(m->actuator_ctrllimited[a], 0) << motor;
    EXPECT_EQ(m->actuator_forcelimited[a], 0) << motor;
  }
}

TEST_P(ModelTest, InertialParametersMatchPaperTable) {
  const mjModel* m = model_.get();
  const int base = Id(mjOBJ_BODY, "base");
  ASSERT_GE(base, 0);
  ExpectVec3(m->body_pos + 3 * base, spec_.joint1, "base pos");
  ExpectIdentityQuat(m->body_quat + 4 * base, "base quat");
  ExpectVec3(m->body_ipos + 3 * base, {0, 0, 0}, "base ipos");
  ExpectIdentityQuat(m->body_iquat + 4 * base, "base iquat");
  if (Floating()) {
    EXPECT_EQ(m->body_mass[base], 100.0);
    ExpectVec3(m->body_inertia + 3 * base, {16.6667, 16.6667, 16.6667}, "base inertia");
  } else {
    EXPECT_EQ(m->body_mass[base], 0.0);
  }

  for (int i = 1; i <= NumLinks(); ++i) {
    const LinkSpec& link = spec_.links[i - 1];
    const std::string name = LinkName(i);
    const int b = Id(mjOBJ_BODY, name);
    ASSERT_GE(b, 0) << name;
    const double parent_length = i == 1 ? 0.0 : spec_.links[i - 2].length;
    ExpectVec3(m->body_pos + 3 * b, {parent_length, 0, 0}, name + " pos");
    ExpectIdentityQuat(m->body_quat + 4 * b, name + " quat");
    EXPECT_EQ(m->body_mass[b], link.mass) << name;
    ExpectVec3(m->body_ipos + 3 * b, {link.length / 2, 0, 0}, name + " ipos");
    ExpectVec3(m->body_inertia + 3 * b, {kIxx, link.iyy, link.izz}, name + " inertia");
    ExpectIdentityQuat(m->body_iquat + 4 * b, name + " iquat");
  }

  const int ee = Id(mjOBJ_SITE, "ee");
  ASSERT_GE(ee, 0);
  EXPECT_EQ(m->site_bodyid[ee], Id(mjOBJ_BODY, LinkName(NumLinks())));
  ExpectVec3(m->site_pos + 3 * ee, {spec_.links.back().length, 0, 0}, "ee pos");

  // With all joints at zero the arm is stretched along world +x from joint 1.
  mj_forward(m, data_.get());
  double reach = 0;
  for (const LinkSpec& link : spec_.links) reach += link.length;
  ExpectVec3(data_->site_xpos + 3 * ee, {spec_.joint1[0] + reach, spec_.joint1[1], spec_.joint1[2]},
             "ee world pos");
}

TEST_P(ModelTest, MountSensorsSitAtJointOne) {
  const mjModel* m = model_.get();
  const int mount = Id(mjOBJ_SITE, "mount");
  ASSERT_GE(mount, 0);
  EXPECT_EQ(m->site_bodyid[mount], Id(mjOBJ_BODY, Floating() ? "link1" : "base"));
  ExpectVec3(m->site_pos + 3 * mount, {0, 0, 0}, "mount pos");
  ExpectIdentityQuat(m->site_quat + 4 * mount, "mount quat");

  ASSERT_EQ(m->nsensor, 2);
  const int force = Id(mjOBJ_SENSOR, "mount_force");
  const int torque = Id(mjOBJ_SENSOR, "mount_torque");
  ASSERT_GE(force, 0);
  ASSERT_GE(torque, 0);
  EXPECT_EQ(m->sensor_type[force], mjSENS_FORCE);
  EXPECT_EQ(m->sensor_type[torque], mjSENS_TORQUE);
  for (int s : {force, torque}) {
    EXPECT_EQ(m->sensor_objtype[s], mjOBJ_SITE) << s;
    EXPECT_EQ(m->sensor_objid[s], mount) << s;
    EXPECT_EQ(m->sensor_dim[s], 3) << s;
  }

  mj_forward(m, data_.get());
  ExpectVec3(data_->site_xpos + 3 * mount, spec_.joint1, "mount world pos");
  const int j1 = Id(mjOBJ_JOINT, "j1");
  ASSERT_GE(j1, 0);
  ExpectVec3(data_->xanchor + 3 * j1, spec_.joint1, "j1 anchor");
}

TEST_P(ModelTest, ArmatureOnlyOnSpatialRollJoints) {
  const mjModel* m = model_.get();
  if (Floating()) {
    for (int k = 0; k < 6; ++k) EXPECT_EQ(m->dof_armature[m->jnt_dofadr[0] + k], 0.0);
  }
  for (const HingeSpec& hinge : spec_.hinges) {
    const int j = Id(mjOBJ_JOINT, hinge.name);
    ASSERT_GE(j, 0) << hinge.name;
    EXPECT_EQ(m->dof_armature[m->jnt_dofadr[j]], hinge.armature) << hinge.name;
  }
}

TEST_P(ModelTest, StaysAtRestWithZeroControl) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  for (int i = 0; i < m->nu; ++i) EXPECT_EQ(d->ctrl[i], 0.0);
  for (int step = 0; step < 100; ++step) mj_step(m, d);
  for (int i = 0; i < mjNWARNING; ++i) EXPECT_EQ(d->warning[i].number, 0) << "warning " << i;
  const std::optional<std::string> warnings = DescribeWarnings(d);
  EXPECT_FALSE(warnings.has_value()) << warnings.value_or("");
  for (int i = 0; i < m->nq; ++i) {
    ASSERT_TRUE(std::isfinite(d->qpos[i])) << "qpos " << i;
    EXPECT_NEAR(d->qpos[i], m->qpos0[i], kTol) << "qpos " << i;
  }
  for (int i = 0; i < m->nv; ++i) {
    ASSERT_TRUE(std::isfinite(d->qvel[i])) << "qvel " << i;
    EXPECT_NEAR(d->qvel[i], 0.0, kTol) << "qvel " << i;
  }
  for (int i = 0; i < m->nsensordata; ++i) EXPECT_NEAR(d->sensordata[i], 0.0, kTol);
}

// In the plane every link turns about z, a principal axis, so Ixx (the stand-in for the
// paper's zero) changes neither the accelerations nor the mount readings.
TEST_P(PlanarModelTest, MountReadingsIgnoreIxx) {
  std::vector<double> before, after;
  ReadingsForIxxChange(&before, &after);
  if (HasFatalFailure()) return;
  double size = 0;
  for (int i = 0; i < model_->nsensordata; ++i) size = std::max(size, std::abs(before[i]));
  EXPECT_GT(size, 1e-3) << "the random state must load the mount";
  for (size_t i = 0; i < before.size(); ++i) {
    EXPECT_NEAR(after[i], before[i], 1e-9)
        << (i < static_cast<size_t>(model_->nsensordata) ? "sensordata " : "qacc ")
        << (i < static_cast<size_t>(model_->nsensordata) ? i : i - model_->nsensordata);
  }
}

// Control for the test above: in the spatial arm Ixx matters, so the same comparison sees it.
TEST_P(SpatialModelTest, MountReadingsDependOnIxx) {
  std::vector<double> before, after;
  ReadingsForIxxChange(&before, &after);
  if (HasFatalFailure()) return;
  double change = 0;
  for (int i = 0; i < model_->nsensordata; ++i) {
    change = std::max(change, std::abs(after[i] - before[i]));
  }
  EXPECT_GT(change, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Models, ModelTest, ::testing::ValuesIn(AllCases()), CaseName);
INSTANTIATE_TEST_SUITE_P(Models, PlanarModelTest, ::testing::ValuesIn(kPlanarCases), CaseName);
INSTANTIATE_TEST_SUITE_P(Models, SpatialModelTest, ::testing::ValuesIn(kSpatialCases), CaseName);

}  // namespace
}  // namespace basereact
