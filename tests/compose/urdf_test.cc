// URDF arms ([robot] urdf, compose/urdf.h): a 4-joint spatial arm written as URDF (a fixed tool
// link as the tip, rpy frames, off-diagonal inertias, a mesh) composes to the same model as the
// same arm written as MJCF and runs every arm planner on both bases to the same numbers; package
// paths, limits, armature and balanceinertia; and bad input.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "assembly/prepare_run.h"
#include "compose/robot_model.h"
#include "compose/urdf.h"
#include "io/run_log.h"
#include "io/scenario.h"
#include "model/arm.h"
#include "planners/planners.h"
#include "sim/runner.h"
#include "tests/cli_util.h"
#include "tests/fixture.h"
#include "tests/momentum_check.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

// A yaw-pitch-pitch-roll arm on `base_link`, its tool link on a fixed joint (rpy on a joint's and
// an inertial's origin, off-diagonal inertia terms, a visual mesh, a collision box).
constexpr const char* kUrdf = R"(<?xml version="1.0"?>
<robot name="arm4">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.05"/><mass value="20"/>
      <inertia ixx="0.2" iyy="0.2" izz="0.2" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual><geometry><box size="0.3 0.3 0.1"/></geometry></visual>
  </link>
  <link name="turret">
    <inertial><origin xyz="0 0 0.05" rpy="0.1 0.2 0"/><mass value="2"/>
      <inertia ixx="0.012" iyy="0.01" izz="0.008" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="upper">
    <inertial><origin xyz="0.25 0 0"/><mass value="3"/>
      <inertia ixx="0.004" iyy="0.07" izz="0.07" ixy="0" ixz="0" iyz="0"/></inertial>
    <visual name="shell"><geometry><mesh filename="meshes/upper.stl"/></geometry></visual>
  </link>
  <link name="fore">
    <inertial><origin xyz="0.2 0 0"/><mass value="2"/>
      <inertia ixx="0.002" iyy="0.03" izz="0.03" ixy="0.0003" ixz="0.0005" iyz="0"/></inertial>
  </link>
  <link name="hand">
    <inertial><origin xyz="0.05 0 0"/><mass value="1"/>
      <inertia ixx="0.001" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial>
    <collision><geometry><box size="0.1 0.05 0.05"/></geometry></collision>
  </link>
  <link name="tool">
    <inertial><mass value="0.2"/>
      <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="yaw" type="revolute">
    <parent link="base_link"/><child link="turret"/><origin xyz="0 0 0.15"/><axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="50" velocity="2"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="turret"/><child link="upper"/><origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="fore"/><origin xyz="0.5 0 0" rpy="0.2 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="roll" type="continuous">
    <parent link="fore"/><child link="hand"/><origin xyz="0.4 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="hand"/><child link="tool"/><origin xyz="0.12 0 0" rpy="0.3 -0.2 0.5"/>
  </joint>
</robot>
)";

// The same arm as MJCF: URDF's rpy (fixed axes X, Y, Z) is eulerseq="XYZ"; its inertia's six
// terms are fullinertia's; no geoms (the URDF's carry no mass).
constexpr const char* kMjcf = R"(<mujoco model="arm4_mjcf">
  <compiler angle="radian" eulerseq="XYZ" autolimits="true"/>
  <worldbody>
    <body name="base_link">
      <inertial pos="0 0 0.05" mass="20" fullinertia="0.2 0.2 0.2 0 0 0"/>
      <body name="turret" pos="0 0 0.15">
        <joint name="yaw" axis="0 0 1" range="-3.1 3.1"/>
        <inertial pos="0 0 0.05" euler="0.1 0.2 0" mass="2" diaginertia="0.012 0.01 0.008"/>
        <body name="upper" pos="0 0 0.1">
          <joint name="shoulder" axis="0 1 0" range="-2 2"/>
          <inertial pos="0.25 0 0" mass="3" fullinertia="0.004 0.07 0.07 0 0 0"/>
          <body name="fore" pos="0.5 0 0" euler="0.2 0 0">
            <joint name="elbow" axis="0 1 0"/>
            <inertial pos="0.2 0 0" mass="2" fullinertia="0.002 0.03 0.03 0.0003 0.0005 0"/>
            <body name="hand" pos="0.4 0 0">
              <joint name="roll" axis="1 0 0"/>
              <inertial pos="0.05 0 0" mass="1" fullinertia="0.001 0.002 0.002 0 0 0"/>
              <body name="tool" pos="0.12 0 0" euler="0.3 -0.2 0.5">
                <inertial pos="0 0 0" mass="0.2" fullinertia="0.0001 0.0001 0.0001 0 0 0"/>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>
)";

std::string Edited(std::string text,
                   const std::vector<std::pair<std::string, std::string>>& edits) {
  for (const auto& [from, to] : edits) {
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text;
}

// DIR/arm4.urdf (its mesh in DIR/meshes), DIR/arm4.xml and a scenario for each, the same but the
// file (position3d from q = 10, 30, 60, 20 deg); returns DIR/arm4_urdf.toml (DIR/arm4_mjcf.toml
// the MJCF one).
fs::path ArmScenarios(const fs::path& dir, const std::string& urdf = kUrdf,
                      const std::string& robot_extra = "") {
  fs::create_directories(dir / "meshes");
  WriteText(dir / "meshes" / "upper.stl", TetrahedronStl(0.1f));
  WriteText(dir / "arm4.urdf", urdf);
  WriteText(dir / "arm4.xml", kMjcf);
  const std::string rest = "base = \"base_link\"\ntip_body = \"tool\"\n" + robot_extra + R"(
[initial]
q_deg = [10, 30, 60, 20]
[task]
space = "position3d"
displacement = [0.1, -0.1, 0.05]
linear_accel = 1.0
)";
  const std::string head = "base = \"mounted\"\nplanner = \"pseudoinverse\"\n[robot]\n";
  WriteText(dir / "arm4_mjcf.toml", head + "mjcf = \"arm4.xml\"\n" + rest);
  WriteText(dir / "arm4_urdf.toml", head + "urdf = \"arm4.urdf\"\n" + rest);
  return dir / "arm4_urdf.toml";
}

// Body b's inertia tensor in its own frame (kg m^2).
Eigen::Matrix3d InertiaTensor(const mjModel* m, int b) {
  double mat[9];
  mju_quat2Mat(mat, m->body_iquat + 4 * b);
  const Eigen::Matrix3d R = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  return R * Eigen::Vector3d(m->body_inertia + 3 * b).asDiagonal() * R.transpose();
}

// The two composed models: the same bodies, masses, inertias, frames and joints (1e-12).
void ExpectSameModel(const mjModel* a, const mjModel* b) {
  ASSERT_EQ(a->nbody, b->nbody);
  ASSERT_EQ(a->njnt, b->njnt);
  ASSERT_EQ(a->nu, b->nu);
  for (int i = 0; i < a->nbody; ++i) {
    const std::string name = ObjectName(a, mjOBJ_BODY, i);
    EXPECT_EQ(name, ObjectName(b, mjOBJ_BODY, i));
    EXPECT_NEAR(a->body_mass[i], b->body_mass[i], 1e-12) << name;
    EXPECT_LT(
        (Eigen::Vector3d(a->body_ipos + 3 * i) - Eigen::Vector3d(b->body_ipos + 3 * i)).norm(),
        1e-12)
        << name;
    EXPECT_LT((InertiaTensor(a, i) - InertiaTensor(b, i)).norm(), 1e-12) << name;
    EXPECT_LT((Eigen::Vector3d(a->body_pos + 3 * i) - Eigen::Vector3d(b->body_pos + 3 * i)).norm(),
              1e-12)
        << name;
    const Eigen::Vector4d qa(a->body_quat + 4 * i), qb(b->body_quat + 4 * i);
    EXPECT_LT(std::min((qa - qb).norm(), (qa + qb).norm()), 1e-12) << name;
  }
  for (int j = 0; j < a->njnt; ++j) {
    EXPECT_EQ(a->jnt_type[j], b->jnt_type[j]);
    EXPECT_LT((Eigen::Vector3d(a->jnt_axis + 3 * j) - Eigen::Vector3d(b->jnt_axis + 3 * j)).norm(),
              1e-12);
    EXPECT_EQ(a->jnt_limited[j], b->jnt_limited[j]);
    EXPECT_EQ(a->jnt_range[2 * j], b->jnt_range[2 * j]);
    EXPECT_EQ(a->jnt_range[2 * j + 1], b->jnt_range[2 * j + 1]);
    EXPECT_EQ(a->dof_armature[a->jnt_dofadr[j]], b->dof_armature[b->jnt_dofadr[j]]);
  }
}

class UrdfTest : public MujocoTest {};

// The URDF composes to the MJCF's model on both bases: the tool link kept as a body (fusestatic
// off), the links' names kept, the visual mesh found, the geoms massless, the limits of the
// revolute joints kept and the continuous ones unlimited, no armature.
TEST_F(UrdfTest, ComposesAsTheSameMjcf) {
  const fs::path dir = FreshDir("basereact_urdf_", "compose");
  const fs::path urdf = ArmScenarios(dir);
  for (const std::string base : {"mounted", "floating"}) {
    Scenario u = LoadScenario(urdf.string(), {"base=" + base});
    Scenario x = LoadScenario((dir / "arm4_mjcf.toml").string(), {"base=" + base});
    ModelPtr mu = LoadModel(u.model), mx = LoadModel(x.model);
    ExpectSameModel(mu.get(), mx.get());
    EXPECT_EQ(u.composed.joints, (std::vector<std::string>{"yaw", "shoulder", "elbow", "roll"}));
    EXPECT_GE(mj_name2id(mu.get(), mjOBJ_BODY, "tool"), 0);
    EXPECT_EQ(mu->nmesh, 1);
    const ArmIndex arm = IndexArm(mu.get());
    EXPECT_EQ(arm.n(), 4);
    EXPECT_EQ(arm.floating, base == "floating");
    const std::vector<int> limited = {1, 1, 0, 0};
    for (int i = 0; i < 4; ++i) {
      EXPECT_EQ(mu->jnt_limited[arm.joints[i]], limited[i]) << i;
      EXPECT_EQ(mu->dof_armature[mu->jnt_dofadr[arm.joints[i]]], 0) << i;
    }
    EXPECT_EQ(mu->jnt_range[2 * arm.joints[1] + 1], 2.0);
  }
}

// What UrdfToMjcf returns is MJCF with the exact values: its masses are the URDF's (and none
// from the collision box), its frames not rounded to mj_saveLastXML's six digits.
TEST_F(UrdfTest, MjcfKeepsTheExactValues) {
  const fs::path dir = FreshDir("basereact_urdf_", "exact");
  ArmScenarios(dir);
  const std::string xml = UrdfToMjcf(dir / "arm4.urdf", {}, false);
  ModelPtr m = LoadModelFromString(xml);
  const int hand = mj_name2id(m.get(), mjOBJ_BODY, "hand");
  const int tool = mj_name2id(m.get(), mjOBJ_BODY, "tool");
  ASSERT_GE(hand, 0);
  ASSERT_GE(tool, 0);
  EXPECT_EQ(m->body_mass[hand], 1.0);
  const double half[3] = {0.15, -0.1, 0.25};  // rpy / 2: q = qz qy qx
  double qx[4] = {std::cos(half[0]), std::sin(half[0]), 0, 0},
         qy[4] = {std::cos(half[1]), 0, std::sin(half[1]), 0},
         qz[4] = {std::cos(half[2]), 0, 0, std::sin(half[2])}, qzy[4], q[4];
  mju_mulQuat(qzy, qz, qy);
  mju_mulQuat(q, qzy, qx);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(m->body_quat[4 * tool + k], q[k], 1e-15) << k;
  EXPECT_EQ(xml.find("fusestatic"), std::string::npos);  // MJCF, not the patched URDF
}

using Case = std::tuple<std::string, std::string>;  // planner, base

class UrdfRunTest : public MujocoTest, public ::testing::WithParamInterface<Case> {};

// Every arm planner on both bases: the URDF arm's run is the MJCF arm's (the summary's integral
// and peaks to 1e-9 relative), the measured reaction equals momentum balance and the path is held
// (but for `local`'s paper-faithful defaults, as tests/compose/robot_model_test.cc).
TEST_P(UrdfRunTest, RunsAsTheSameMjcf) {
  auto [planner, base] = GetParam();
  const fs::path dir = FreshDir("basereact_urdf_", planner + "_" + base);
  const fs::path urdf = ArmScenarios(dir);
  const std::vector<std::string> overrides = {"planner=" + planner, "base=" + base};
  auto ru = PrepareRun(LoadScenario(urdf.string(), overrides));
  SummaryStats su, sx;
  ReactionCheck check(ru.get());
  const RunResult a = basereact::Run(ru->setup, *ru->planner, {&su, &check});
  ASSERT_TRUE(a.ok) << a.reason;
  EXPECT_GT(check.peak, 0.1);
  EXPECT_LT(check.mismatch, 1e-6 * check.peak);
  auto rx = PrepareRun(LoadScenario((dir / "arm4_mjcf.toml").string(), overrides));
  const RunResult b = basereact::Run(rx->setup, *rx->planner, {&sx});
  ASSERT_TRUE(b.ok) << b.reason;
  for (auto [name, u, x] : {std::tuple{"cost_integral", su.cost_integral(), sx.cost_integral()},
                            {"peak_force", su.peak_force(), sx.peak_force()},
                            {"peak_moment", su.peak_moment(), sx.peak_moment()}}) {
    EXPECT_NEAR(u, x, 1e-9 * std::abs(x)) << name;
    EXPECT_GT(x, 0) << name;
  }
  RecordProperty("max_path_err", std::to_string(su.max_path_err()));
  if (planner != "local") {
    EXPECT_LT(su.max_path_err(), 1e-3);
  }
  EXPECT_EQ(ru->model->nu, 4);  // the torque motors, added to a URDF without actuators
}

std::vector<Case> UrdfCases() {
  std::vector<Case> cases;
  for (const PlannerEntry& planner : PlannerList()) {
    if (planner.compensated()) continue;  // variants: composed too (BaseActuatorsRun), not here
    for (const char* base : {"mounted", "floating"}) cases.emplace_back(planner.name, base);
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Arm4, UrdfRunTest, ::testing::ValuesIn(UrdfCases()), [](const auto& info) {
  return std::get<0>(info.param) + "_" + std::get<1>(info.param);
});

// base-actuators composes its devices on the URDF arm as on any composed arm: cancelled.
TEST_F(UrdfTest, BaseActuatorsRun) {
  const fs::path dir = FreshDir("basereact_urdf_", "base_actuators");
  const fs::path urdf = ArmScenarios(dir);
  auto run = PrepareRun(LoadScenario(urdf.string(), {"planner=base-actuators"}));
  EXPECT_TRUE(run->arm.compensated());
  SummaryStats stats;
  RunResult result = basereact::Run(run->setup, *run->planner, {&stats});
  ASSERT_TRUE(result.ok) << result.reason;
  EXPECT_LT(stats.peak_force(), 1e-9);
}

// package:// through [robot] packages (relative to the scenario), file://, a <mujoco><compiler
// meshdir> of the file's own; the run directory's model and scenario run from anywhere.
TEST_F(UrdfTest, PackagesAndMeshPathsResolve) {
  const fs::path dir = FreshDir("basereact_urdf_", "packages");
  fs::create_directories(dir / "ros" / "arm4_description" / "meshes");
  WriteText(dir / "ros" / "arm4_description" / "meshes" / "hand.stl", TetrahedronStl(0.05f));
  fs::create_directories(dir / "cad");
  WriteText(dir / "cad" / "tool.stl", TetrahedronStl(0.02f));
  const std::string urdf = Edited(
      kUrdf, {{"<collision>",
               "<visual><geometry><mesh filename=\"package://arm4_description/meshes/hand.stl\" "
               "scale=\"2 2 2\"/></geometry></visual><collision>"},
              {"<link name=\"tool\">",
               "<link name=\"tool\"><visual><geometry><mesh filename=\"file://" +
                   (dir / "cad" / "tool.stl").string() + "\"/></geometry></visual>"}});
  const fs::path scenario =
      ArmScenarios(dir, urdf, "packages = { arm4_description = \"ros/arm4_description\" }\n");
  const fs::path out = dir / "run";
  const CliResult cli = RunCli("run " + scenario.string() + " --out " + out.string() + " --quiet");
  ASSERT_EQ(cli.status, 0) << cli.output;
  EXPECT_EQ(LoadModel(out / "model.xml")->nmesh, 3);
  const std::string toml = ReadText(out / "scenario.toml");
  EXPECT_NE(toml.find((dir / "ros" / "arm4_description").string()), std::string::npos) << toml;
  const CliResult again = RunCli("run " + (out / "scenario.toml").string() + " --out " +
                                 (dir / "again").string() + " --quiet");
  EXPECT_EQ(again.status, 0) << again.output;
  // the file's own meshdir
  const std::string meshdir =
      Edited(kUrdf, {{"<robot name=\"arm4\">",
                      "<robot name=\"arm4\"><mujoco><compiler meshdir=\"meshes\"/></mujoco>"},
                     {"meshes/upper.stl", "upper.stl"}});
  Scenario s = LoadScenario(ArmScenarios(FreshDir("basereact_urdf_", "meshdir"), meshdir).string());
  EXPECT_EQ(LoadModel(s.model)->nmesh, 1);
}

// [robot] armature sets the arm joints' (one value, or one per joint; MJCF too); balanceinertia
// lets MuJoCo fix an inertia that breaks the triangle inequality, which it refuses otherwise.
TEST_F(UrdfTest, ArmatureAndBalanceInertia) {
  const fs::path dir = FreshDir("basereact_urdf_", "armature");
  const fs::path urdf = ArmScenarios(dir);
  for (const fs::path& file : {urdf, dir / "arm4_mjcf.toml"}) {
    Scenario one = LoadScenario(file.string(), {"robot.armature=0.01"});
    ModelPtr m = LoadModel(one.model);
    const ArmIndex arm = IndexArm(m.get());
    for (int i = 0; i < 4; ++i) EXPECT_EQ(m->dof_armature[arm.dofs[i]], 0.01) << i;
    Scenario each = LoadScenario(file.string(), {"robot.armature=[0, 0, 0, 0.02]"});
    m = LoadModel(each.model);
    EXPECT_EQ(m->dof_armature[IndexArm(m.get()).dofs[3]], 0.02);
    EXPECT_EQ(m->dof_armature[IndexArm(m.get()).dofs[0]], 0);
  }
  const std::string unbalanced = Edited(kUrdf, {{"ixx=\"0.001\" iyy=\"0.002\" izz=\"0.002\"",
                                                 "ixx=\"0.001\" iyy=\"0.002\" izz=\"0.004\""}});
  const fs::path bad = ArmScenarios(FreshDir("basereact_urdf_", "balance"), unbalanced);
  try {
    LoadScenario(bad.string());
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("A + B >= C"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("balanceinertia = true"), std::string::npos) << e.what();
  }
  Scenario balanced = LoadScenario(bad.string(), {"robot.balanceinertia=true"});
  EXPECT_EQ(IndexArm(LoadModel(balanced.model).get()).n(), 4);
}

// `run --robot FILE.urdf` swaps the scenario's MJCF for the URDF (and back); the summary says
// which file ran.
TEST_F(UrdfTest, RunRobotOptionTakesAUrdf) {
  const fs::path dir = FreshDir("basereact_urdf_", "option");
  ArmScenarios(dir);
  CliResult cli =
      RunCli("run " + (dir / "arm4_mjcf.toml").string() + " --robot " +
             (dir / "arm4.urdf").string() + " --out " + (dir / "u").string() + " --quiet");
  ASSERT_EQ(cli.status, 0) << cli.output;
  nlohmann::json summary = nlohmann::json::parse(ReadText(dir / "u" / "summary.json"));
  EXPECT_EQ(summary["robot"]["urdf"], (dir / "arm4.urdf").string());
  cli = RunCli("run " + (dir / "arm4_urdf.toml").string() + " --robot " +
               (dir / "arm4.xml").string() + " --out " + (dir / "x").string() + " --quiet");
  ASSERT_EQ(cli.status, 0) << cli.output;
  summary = nlohmann::json::parse(ReadText(dir / "x" / "summary.json"));
  EXPECT_EQ(summary["robot"]["mjcf"], (dir / "arm4.xml").string());
}

// The shipped example (examples/acme_r4.toml, models/thirdparty/acme_r4.urdf: a `world` link, a
// tool0 link, a <transmission> and a <gazebo> element) runs on the three bases.
TEST_F(UrdfTest, ExampleRunsOnTheThreeBases) {
  const fs::path dir = FreshDir("basereact_urdf_", "example");
  for (const std::string base : {"mounted", "floating", "station"}) {
    const CliResult cli =
        RunCli("run " + SourcePath("examples/acme_r4.toml").string() + " --base " + base +
               " --out " + (dir / base).string() + " --quiet");
    ASSERT_EQ(cli.status, 0) << base << ": " << cli.output;
    const nlohmann::json summary = nlohmann::json::parse(ReadText(dir / base / "summary.json"));
    EXPECT_EQ(summary["status"], "ok") << base;
    EXPECT_LT(summary["max_path_err"].get<double>(), 1e-3) << base;
    EXPECT_EQ(summary["robot"]["joints"],
              (std::vector<std::string>{"r4_waist", "r4_shoulder", "r4_elbow", "r4_wrist_roll"}));
  }
  ModelPtr m = LoadModel(dir / "mounted" / "model.xml");
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_BODY, "tool0"), 0);
  EXPECT_EQ(m->dof_armature[IndexArm(m.get()).dofs[3]], 0.01);
}

// Bad input: LoadScenario's message, and the CLI exits 2 with it, nothing run.
struct BadCase {
  std::string name;
  std::vector<std::pair<std::string, std::string>> edits;  // URDF text: from, to
  std::string robot_extra;                                 // [robot] keys
  std::vector<std::string> messages;                       // each in the message
};

TEST_F(UrdfTest, BadInputSaysWhy) {
  const std::vector<BadCase> cases = {
      {"package",
       {{"meshes/upper.stl", "package://arm4_description/meshes/upper.stl"}},
       "",
       {"arm4.urdf: line 15: link 'upper' <visual name=\"shell\">", "package 'arm4_description'",
        "[robot] packages = { arm4_description = "}},
      {"package_dir",
       {{"meshes/upper.stl", "package://arm4_description/meshes/upper.stl"}},
       "packages = { arm4_description = \"nowhere\" }\n",
       {"file not found: ", "nowhere/meshes/upper.stl"}},
      {"mesh", {{"meshes/upper.stl", "meshes/gone.stl"}}, "", {"line 15", "meshes/gone.stl"}},
      {"collada", {{"meshes/upper.stl", "meshes/upper.dae"}}, "", {"STL, OBJ and MSH meshes only"}},
      {"malformed", {{"</robot>", "</robots>"}}, "", {"arm4.urdf: malformed XML", "robot"}},
      {"not_urdf",
       {{"<robot name=\"arm4\">", "<mujoco>"}, {"</robot>", "</mujoco>"}},
       "",
       {"not a URDF: no <robot> element (the root is <mujoco>)", "[robot] mjcf"}},
      {"no_link",
       {{"<child link=\"fore\"/>", "<child link=\"forearm\"/>"}},
       "",
       {"line 39", "joint 'elbow': its child link 'forearm' does not exist"}},
      {"joint_type", {{"type=\"continuous\"", "type=\"hinge\""}}, "", {"type 'hinge'"}},
      {"loop",
       {{"<parent link=\"turret\"/>", "<parent link=\"tool\"/>"}},
       "",
       {"closes a loop of joints", "a URDF is a tree"}},
      {"massless",
       {{"<inertial><origin xyz=\"0.2 0 0\"/><mass value=\"2\"/>\n      <inertia ixx=\"0.002\" "
         "iyy=\"0.03\" izz=\"0.03\" ixy=\"0.0003\" ixz=\"0.0005\" iyz=\"0\"/></inertial>",
         ""}},
       "",
       {"link 'fore' (moved by continuous joint 'elbow') has no <inertial>"}},
      {"mujoco_line",
       {{"<inertia ixx=\"0.012\"", "<inertia"}},
       "",
       {"required attribute missing: 'ixx'", "line 10"}},
      {"both", {}, "mjcf = \"arm4.xml\"\n", {"exactly one of mjcf", "and urdf"}},
      {"tip_site", {}, "tip = \"flange\"\n", {"a URDF has no sites"}},
      {"home", {}, "home = \"home\"\n", {"a URDF has no keyframes"}},
      {"armature", {}, "armature = [0.01, 0.01]\n", {"one per arm joint), not 2"}},
      {"no_base", {}, "", {}},  // filled below: base names a missing link
  };
  for (BadCase c : cases) {
    const fs::path dir = FreshDir("basereact_urdf_bad_", c.name);
    fs::path scenario = ArmScenarios(dir, Edited(kUrdf, c.edits), c.robot_extra);
    if (c.name == "no_base") {
      WriteText(scenario, Edited(ReadText(scenario), {{"\"base_link\"", "\"base\""}}));
      c.messages = {"[robot] base: the URDF has no link named 'base'"};
    }
    if (c.name == "collada") WriteText(dir / "meshes" / "upper.dae", "<COLLADA/>");
    if (c.name == "tip_site") {
      WriteText(scenario, Edited(ReadText(scenario), {{"tip_body = \"tool\"\n", ""}}));
    }
    try {
      LoadScenario(scenario.string());
      ADD_FAILURE() << c.name << ": no error";
    } catch (const InputError& e) {
      RecordProperty(c.name, e.what());
      for (const std::string& message : c.messages) {
        EXPECT_NE(std::string(e.what()).find(message), std::string::npos)
            << c.name << ": " << e.what();
      }
    }
    const CliResult cli = RunCli("run " + scenario.string() + " --out " + (dir / "run").string());
    EXPECT_EQ(cli.status, 2) << c.name << ": " << cli.output;
    EXPECT_FALSE(fs::exists(dir / "run" / "log.csv")) << c.name;
  }
  // neither mjcf nor urdf
  const fs::path dir = FreshDir("basereact_urdf_bad_", "neither");
  const fs::path scenario = ArmScenarios(dir);
  WriteText(scenario, Edited(ReadText(scenario), {{"urdf = \"arm4.urdf\"\n", ""}}));
  const CliResult cli = RunCli("run " + scenario.string() + " --out " + (dir / "run").string());
  EXPECT_EQ(cli.status, 2) << cli.output;
  EXPECT_NE(cli.output.find("give exactly one of mjcf"), std::string::npos) << cli.output;
}

}  // namespace
}  // namespace basereact
