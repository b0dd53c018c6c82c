// Bring your own arm ([robot], compose/robot_model.h): a third-party-style MJCF composed and run by
// every arm planner on both bases, a shipped arm composed from a bare MJCF, and bad input.
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

#include "assembly/prepare_run.h"
#include "assembly/run_scenario.h"
#include "compose/robot_model.h"
#include "io/run_log.h"
#include "io/scenario.h"
#include "model/reaction.h"
#include "planners/planners.h"
#include "sim/runner.h"
#include "tests/cli_util.h"
#include "tests/fixture.h"
#include "tests/momentum_check.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

// A 7-DOF arm in a manufacturer's style: own names, classes, position servos with an affine bias
// (one as <position>), collision geoms, gravity, Euler, a gripper branch driven through a tendon
// and an equality, sensors on the servos and the fingers, a home keyframe.
constexpr const char* kThirdParty = R"(<mujoco model="tp7">
  <compiler angle="degree"/>
  <option timestep="0.004" integrator="Euler"/>
  <default>
    <default class="arm">
      <joint damping="1" armature="0.02"/>
      <general gaintype="fixed" biastype="affine" gainprm="300" biasprm="0 -300 -30"/>
      <geom type="capsule" size="0.04" mass="0"/>
      <default class="fingers"><joint type="slide" limited="true" range="0 0.04"/></default>
    </default>
  </default>
  <worldbody>
    <body name="pedestal" pos="0.1 0 0" childclass="arm">
      <body name="plinth" euler="0 0 30">
        <inertial pos="0 0 0.05" mass="5" diaginertia="0.03 0.03 0.03"/>
        <geom name="plinth_collision" type="cylinder" size="0.08 0.05" pos="0 0 0.05"/>
        <body name="turret" pos="0 0 0.1">
          <joint name="turn" axis="0 0 1"/>
          <inertial pos="0 0 0.1" mass="3" diaginertia="0.02 0.02 0.01"/>
          <geom fromto="0 0 0 0 0 0.2"/>
          <body name="upper" pos="0 0 0.2">
            <joint name="lift" axis="0 1 0"/>
            <joint name="twist" axis="0 0 1"/>
            <inertial pos="0 0 0.2" mass="3" diaginertia="0.045 0.045 0.005"/>
            <geom fromto="0 0 0 0 0 0.4"/>
            <body name="fore" pos="0 0 0.4">
              <joint name="bend" axis="0 1 0"/>
              <inertial pos="0 0 0.15" mass="2" diaginertia="0.016 0.016 0.002"/>
              <geom fromto="0 0 0 0 0 0.3"/>
              <body name="wrist" pos="0 0 0.3">
                <joint name="w1" axis="0 0 1"/>
                <joint name="w2" axis="0 1 0"/>
                <joint name="w3" axis="0 0 1"/>
                <inertial pos="0 0 0.05" mass="1" diaginertia="0.003 0.003 0.002"/>
                <site name="flange" pos="0 0 0.1"/>
                <body name="finger_a" pos="0 0.02 0.12">
                  <joint name="fa" class="fingers" axis="0 1 0"/>
                  <inertial pos="0 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                </body>
                <body name="finger_b" pos="0 -0.02 0.12">
                  <joint name="fb" class="fingers" axis="0 -1 0"/>
                  <inertial pos="0 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="grip"><joint joint="fa" coef="0.5"/><joint joint="fb" coef="0.5"/></fixed>
  </tendon>
  <equality><joint name="mirror" joint1="fa" joint2="fb"/></equality>
  <actuator>
    <general class="arm" name="turn_servo" joint="turn"/>
    <general class="arm" name="lift_servo" joint="lift"/>
    <general class="arm" name="twist_servo" joint="twist"/>
    <position name="bend_servo" joint="bend" kp="300"/>
    <general class="arm" name="w1_servo" joint="w1"/>
    <general class="arm" name="w2_servo" joint="w2"/>
    <general class="arm" name="w3_servo" joint="w3"/>
    <position name="gripper" tendon="grip" kp="100"/>
  </actuator>
  <sensor>
    <jointpos name="bend_angle" joint="bend"/>
    <actuatorfrc name="bend_torque" actuator="bend_servo"/>
    <jointpos name="finger_a_pos" joint="fa"/>
  </sensor>
  <keyframe>
    <key name="home" qpos="0.3 0.6 0.2 1.4 -0.3 0.9 0.1 0.02 0.02"/>
  </keyframe>
</mujoco>
)";

// The third-party model and a scenario running it (pose3d, from the home keyframe).
fs::path ThirdPartyScenario(const fs::path& dir, const std::string& robot_extra = "") {
  WriteText(dir / "tp7.xml", kThirdParty);
  WriteText(dir / "tp7.toml", R"(base = "mounted"
planner = "pseudoinverse"
[robot]
mjcf = "tp7.xml"
base = "pedestal"
tip = "flange"
home = "home"
)" + robot_extra + R"(
[task]
space = "pose3d"
displacement = [0.1, -0.1, 0.05]
linear_accel = 1.0
)");
  return dir / "tp7.toml";
}

class RobotModelTest : public MujocoTest {};

// The composed model follows the project's conventions; the user's actuators, what refers to
// them or to the gripper's joints and the keyframe are gone, each listed; the gripper is locked.
TEST_F(RobotModelTest, ComposesTheProjectsNames) {
  const fs::path dir = FreshDir("basereact_robot_", "compose");
  Scenario s = LoadScenario(ThirdPartyScenario(dir).string());
  ModelPtr m = LoadModel(s.model);
  ArmIndex arm = IndexArm(m.get());
  EXPECT_EQ(arm.n(), 7);
  EXPECT_FALSE(arm.floating);
  EXPECT_EQ(m->nu, 7);  // the seven motors alone
  for (int a = 0; a < m->nu; ++a)
    EXPECT_EQ(ObjectName(m.get(), mjOBJ_ACTUATOR, a), "m" + std::to_string(a + 1));
  EXPECT_EQ(mj_name2id(m.get(), mjOBJ_JOINT, "fa"), -1);  // the gripper: locked
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_BODY, "finger_a"), 0);
  EXPECT_EQ(m->ntendon, 0);
  EXPECT_EQ(m->neq, 0);
  EXPECT_EQ(m->nkey, 0);
  EXPECT_EQ(m->opt.gravity[2], 0);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  EXPECT_TRUE(m->opt.disableflags & mjDSBL_CONTACT);
  // the servo's angle sensor follows its joint, renamed j4
  const int bend = mj_name2id(m.get(), mjOBJ_SENSOR, "bend_angle");
  ASSERT_GE(bend, 0);
  EXPECT_EQ(m->sensor_objid[bend], mj_name2id(m.get(), mjOBJ_JOINT, "j4"));
  EXPECT_EQ(s.composed.joints,
            (std::vector<std::string>{"turn", "lift", "twist", "bend", "w1", "w2", "w3"}));
  EXPECT_EQ(s.composed.locked, (std::vector<std::string>{"fa", "fb"}));
  const auto& removed = s.composed.removed;
  for (const char* gone : {"turn_servo", "bend_servo", "gripper", "home", "grip", "mirror",
                           "bend_torque", "finger_a_pos"}) {
    EXPECT_TRUE(std::any_of(removed.begin(), removed.end(), [&](const std::string& r) {
      return r.find(std::string("'") + gone + "'") != std::string::npos;
    })) << gone;
  }
  // the home keyframe's angles (deg) are the initial configuration
  ASSERT_EQ(s.q_deg.size(), 7u);
  EXPECT_NEAR(s.q_deg[3], 1.4 * 180 / M_PI, 1e-9);
}

// The mount is at joint 1's origin: on the welded base (mounted), on link1 (floating).
TEST_F(RobotModelTest, MountSiteAtJointOne) {
  const fs::path dir = FreshDir("basereact_robot_", "mount");
  for (const char* base : {"mounted", "floating"}) {
    Scenario s = LoadScenario(ThirdPartyScenario(dir).string(), {std::string("base=") + base});
    ModelPtr m = LoadModel(s.model);
    ArmIndex arm = IndexArm(m.get());
    DataPtr d = MakeData(m.get());
    mj_kinematics(m.get(), d.get());
    const int site = arm.mount_site;
    EXPECT_EQ(m->site_bodyid[site],
              std::string(base) == "mounted" ? arm.base_body : arm.link1_body);
    const Eigen::Vector3d anchor(d->xanchor + 3 * arm.joints[0]);
    EXPECT_LT((anchor - Eigen::Vector3d(d->site_xpos + 3 * site)).norm(), 1e-12) << base;
    EXPECT_EQ(arm.floating, std::string(base) == "floating");
  }
}

// Meshes under <compiler meshdir> declared in an included file: the composed model, written
// elsewhere, finds them (paths made absolute, the include inlined) and so does DIR/model.xml.
TEST_F(RobotModelTest, MeshesAndIncludesResolve) {
  const fs::path dir = FreshDir("basereact_robot_", "meshes");
  fs::create_directories(dir / "assets");
  WriteText(dir / "assets" / "cap.stl", TetrahedronStl(0.05f));
  WriteText(dir / "tp7_assets.xml",
            "<mujoco><asset><mesh name=\"cap\" file=\"cap.stl\"/></asset></mujoco>");
  const fs::path scenario = ThirdPartyScenario(dir);
  std::string xml = kThirdParty;
  xml.replace(xml.find("<default>"), 9,
              "<compiler meshdir=\"assets\"/><include file=\"tp7_assets.xml\"/><default>");
  xml.replace(xml.find("<site name=\"flange\""), 5,
              "<geom type=\"mesh\" mesh=\"cap\" contype=\"0\" conaffinity=\"0\"/><site");
  WriteText(dir / "tp7.xml", xml);
  Scenario s = LoadScenario(scenario.string());
  EXPECT_NE(s.model.parent_path(), dir);
  ModelPtr m = LoadModel(s.model);
  EXPECT_EQ(m->nmesh, 1);
  RunOutcome run = RunScenario(s, dir / "run");
  ASSERT_TRUE(run.ok) << run.reason;
  EXPECT_EQ(LoadModel(dir / "run" / "model.xml")->nmesh, 1);
}

// The tip as a body and an offset, a subset of the chain's joints, a nested base, the station
// base: each composes where the file puts it (the tip's world position at the home angles as in
// the file as written, 1e-12 m: the same kinematics through re-expressed frames).
TEST_F(RobotModelTest, TableOptionsKeepTheKinematics) {
  const fs::path dir = FreshDir("basereact_robot_", "options");
  const std::string file = ThirdPartyScenario(dir).string();
  ModelPtr original = LoadModel(dir / "tp7.xml");
  DataPtr od = MakeData(original.get());
  mju_copy(od->qpos, original->key_qpos, original->nq);
  mj_kinematics(original.get(), od.get());
  const Eigen::Vector3d flange(od->site_xpos +
                               3 * mj_name2id(original.get(), mjOBJ_SITE, "flange"));
  auto tip = [&](const Scenario& s) {
    ModelPtr m = LoadModel(s.model);
    ArmIndex arm = IndexArm(m.get());
    DataPtr d = MakeData(m.get());
    for (int i = 0; i < arm.n(); ++i) d->qpos[arm.qpos[i]] = s.q_deg[i] * M_PI / 180;
    mj_kinematics(m.get(), d.get());
    return Eigen::Vector3d(d->site_xpos + 3 * arm.ee_site);
  };
  Scenario by_body = LoadScenario(
      file, {"robot.tip=\"\"", "robot.tip_body=\"wrist\"", "robot.tip_offset=[0, 0, 0.1]"});
  EXPECT_LT((tip(by_body) - flange).norm(), 1e-12);
  Scenario nested = LoadScenario(file, {"robot.base=\"plinth\""});
  EXPECT_LT((tip(nested) - flange).norm(), 1e-12);
  Scenario six =
      LoadScenario(file, {"robot.joints=[\"turn\", \"lift\", \"bend\", \"w1\", \"w2\", \"w3\"]",
                          "robot.home=\"\"", "initial.q_deg=[0, 30, 60, 0, 30, 0]"});
  EXPECT_EQ(IndexArm(LoadModel(six.model).get()).n(), 6);
  EXPECT_EQ(six.composed.locked, (std::vector<std::string>{"twist", "fa", "fb"}));
  auto station = PrepareRun(LoadScenario(file, {"base=station"}));
  EXPECT_TRUE(station->arm.station());
  EXPECT_EQ(station->arm.n(), 7);
}

using Case = std::tuple<std::string, std::string, std::string>;  // planner, base, space

class RobotRunTest : public MujocoTest, public ::testing::WithParamInterface<Case> {};

// Every arm planner on both bases and both spatial task spaces: the run succeeds, the measured
// reaction equals momentum balance (relative 1e-6, as tests/sim/runner_test.cc: RK4's and the
// finite sensor arithmetic's error is ~1e-9 of the peak) and the path is held (< 1 mm), but for
// the paper-faithful `local` defaults (sim/runner_test.cc: reported, not asserted).
TEST_P(RobotRunTest, TracksPathAndMeasuresReaction) {
  auto [planner, base, space] = GetParam();
  const fs::path dir = FreshDir("basereact_robot_", planner + "_" + base + "_" + space);
  Scenario s = LoadScenario(ThirdPartyScenario(dir).string(),
                            {"planner=" + planner, "base=" + base, "task.space=" + space});
  auto run = PrepareRun(s);
  SummaryStats stats;
  ReactionCheck check(run.get());
  RunResult result = basereact::Run(run->setup, *run->planner, {&stats, &check});
  ASSERT_TRUE(result.ok) << result.reason;
  EXPECT_GT(check.peak, 0.1);
  EXPECT_LT(check.mismatch, 1e-6 * check.peak);
  RecordProperty("max_path_err", std::to_string(stats.max_path_err()));
  if (planner != "local") {
    EXPECT_LT(stats.max_path_err(), 1e-3);
  }
  // the gripper is passive: no actuator but the seven motors, no finger joint
  EXPECT_EQ(run->model->nu, 7);
  EXPECT_EQ(mj_name2id(run->model.get(), mjOBJ_JOINT, "fb"), -1);
}

std::vector<Case> RobotCases() {
  std::vector<Case> cases;
  for (const PlannerEntry& planner : PlannerList()) {
    if (planner.compensated()) continue;
    for (const char* base : {"mounted", "floating"}) {
      for (const char* space : {"position3d", "pose3d"})
        cases.emplace_back(planner.name, base, space);
    }
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(ThirdParty, RobotRunTest, ::testing::ValuesIn(RobotCases()),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::get<1>(info.param) + "_" +
                                  std::get<2>(info.param);
                         });

// base-actuators on the composed arm, its devices made at run time and sized from the arm: the
// base reaction is cancelled (the measured peak under 1e-6 of the arm planner's: the shipped
// arms cancel to ~1e-14 N, the floor being the compensator's linear solve) and the path held.
TEST_F(RobotModelTest, BaseActuatorsCancelOnAnyArm) {
  const fs::path dir = FreshDir("basereact_robot_", "base_actuators");
  const std::string file = ThirdPartyScenario(dir).string();
  for (const auto& [base, devices] : std::vector<std::pair<std::string, std::string>>{
           {"mounted", "momentum"}, {"floating", "momentum"}, {"floating", "thrusters"}}) {
    auto arm_only = PrepareRun(LoadScenario(file, {"base=" + base}));
    SummaryStats plain;
    ASSERT_TRUE(basereact::Run(arm_only->setup, *arm_only->planner, {&plain}).ok);
    Scenario s = LoadScenario(file, {"base=" + base, "planner=base-actuators",
                                     "planners.base-actuators.devices=\"" + devices + "\""});
    auto run = PrepareRun(s);
    EXPECT_EQ(run->arm.n(), 7);
    EXPECT_TRUE(run->arm.compensated());
    SummaryStats stats;
    RunResult result = basereact::Run(run->setup, *run->planner, {&stats});
    ASSERT_TRUE(result.ok) << base << " " << devices << ": " << result.reason;
    EXPECT_GT(plain.peak_force(), 1.0);
    EXPECT_LT(stats.peak_force(), 1e-6 * plain.peak_force()) << base << " " << devices;
    EXPECT_LT(stats.max_path_err(), 1e-3) << base << " " << devices;
  }
}

// planar3_mounted.xml stripped to a bare arm (no mount site, sensors or motors) with its own
// names: composed through [robot], example1 logs the same as with the shipped model, mounted and
// floating.
TEST_F(RobotModelTest, BareShippedArmLogsAsTheShippedModel) {
  const fs::path dir = FreshDir("basereact_robot_", "bare");
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(SourcePath("models/planar3_mounted.xml").c_str()), tinyxml2::XML_SUCCESS);
  tinyxml2::XMLElement* root = doc.RootElement();
  root->DeleteChild(root->FirstChildElement("actuator"));
  root->DeleteChild(root->FirstChildElement("sensor"));
  std::vector<tinyxml2::XMLElement*> elements = {root};
  for (size_t i = 0; i < elements.size(); ++i) {
    for (auto* c = elements[i]->FirstChildElement(); c; c = c->NextSiblingElement())
      elements.push_back(c);
  }
  for (tinyxml2::XMLElement* e : elements) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    const std::string n = name;
    if (n == "mount")
      e->Parent()->DeleteChild(e);
    else if (n == "base")
      e->SetAttribute("name", "pedestal");
    else if (n == "link1")
      e->SetAttribute("name", "upper");
    else if (n == "ee")
      e->SetAttribute("name", "tool");
    else if (n[0] == 'j' && n.size() == 2)
      e->SetAttribute("name", ("joint_" + n).c_str());
  }
  ASSERT_EQ(doc.SaveFile((dir / "bare.xml").c_str()), tinyxml2::XML_SUCCESS);
  std::string toml = ReadText(SourcePath("scenarios/example1.toml"));
  toml.replace(toml.find("arm = \"planar3\""), 15, "");
  toml += "\n[robot]\nmjcf = \"bare.xml\"\nbase = \"pedestal\"\ntip = \"tool\"\n";
  WriteText(dir / "bare.toml", toml);
  // floating: the composed base is the shipped floating arms' (100 kg cube centred at joint 1)
  for (const std::string base : {"mounted", "floating"}) {
    RunOutcome shipped = RunScenario(LoadScenario("example1", {"base=" + base}), dir / base);
    RunOutcome composed = RunScenario(LoadScenario((dir / "bare.toml").string(), {"base=" + base}),
                                      dir / ("composed_" + base));
    ASSERT_TRUE(shipped.ok) << shipped.reason;
    ASSERT_TRUE(composed.ok) << composed.reason;
    const std::string a = ReadText(dir / base / "log.csv");
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, ReadText(dir / ("composed_" + base) / "log.csv")) << base;  // byte-identical
  }
}

// Bad input: LoadScenario's message, and the CLI exits 2 with it, nothing run.
struct BadCase {
  std::string name, robot_extra;
  std::vector<std::pair<std::string, std::string>> edits;  // model text: from, to
  std::string message;
};

TEST_F(RobotModelTest, BadInputSaysWhy) {
  const std::vector<BadCase> cases = {
      {"no_body", "", {{"name=\"pedestal\"", "name=\"stand\""}}, "no body named 'pedestal'"},
      {"no_site", "", {{"name=\"flange\"", "name=\"flange2\""}}, "no site named 'flange'"},
      {"no_joint", "joints = [\"turn\", \"nope\"]\n", {}, "no joint named 'nope'"},
      {"off_chain", "joints = [\"turn\", \"fa\"]\n", {}, "'fa' is not on the chain"},
      // a ball changes the qpos size: the keyframe goes too (else MuJoCo refuses it first)
      {"ball",
       "",
       {{"name=\"twist\" axis=\"0 0 1\"", "name=\"twist\" type=\"ball\""},
        {"<key name=\"home\" qpos=\"0.3 0.6 0.2 1.4 -0.3 0.9 0.1 0.02 0.02\"/>", ""}},
       "'twist' is a ball joint"},
      {"mesh",
       "",
       {{"<worldbody>",
         "<asset><mesh name=\"shell\" file=\"meshes/shell.stl\"/></asset><worldbody>"}},
       "meshes/shell.stl"},
      {"integrator",
       "",
       {{"integrator=\"Euler\"", "integrator=\"implicitfast\""}},
       "MuJoCo >= 2.3"},
      {"attribute",
       "",
       {{"damping=\"1\"", "damping=\"1\" actuatorgravcomp=\"true\""}},
       "MuJoCo >= 2.3"},
      {"no_key", "", {{"name=\"home\"", "name=\"rest\""}}, "no keyframe named 'home'"},
  };
  for (const BadCase& c : cases) {
    const fs::path dir = FreshDir("basereact_robot_bad_", c.name);
    const fs::path scenario = ThirdPartyScenario(dir, c.robot_extra);
    std::string xml = kThirdParty;
    for (const auto& [from, to] : c.edits) {
      const size_t at = xml.find(from);
      ASSERT_NE(at, std::string::npos) << c.name;
      xml.replace(at, from.size(), to);
    }
    WriteText(dir / "tp7.xml", xml);
    try {
      LoadScenario(scenario.string());
      ADD_FAILURE() << c.name << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos)
          << c.name << ": " << e.what();
    }
    const CliResult cli = RunCli("run " + scenario.string() + " --out " + (dir / "run").string());
    EXPECT_EQ(cli.status, 2) << c.name << ": " << cli.output;
    EXPECT_NE(cli.output.find(c.message), std::string::npos) << c.name << ": " << cli.output;
    EXPECT_FALSE(fs::exists(dir / "run" / "log.csv")) << c.name;
  }
}

// `run --robot FILE.xml` swaps the scenario's MJCF (here a copy of the docs' arm elsewhere).
TEST_F(RobotModelTest, RunRobotOption) {
  const fs::path dir = FreshDir("basereact_robot_", "option");
  fs::copy_file(SourcePath("models/thirdparty/acme_a7.xml"), dir / "my_arm.xml");
  const CliResult cli =
      RunCli("run " + SourcePath("examples/acme_a7.toml").string() + " --robot " +
             (dir / "my_arm.xml").string() + " --out " + (dir / "run").string() + " --quiet");
  ASSERT_EQ(cli.status, 0) << cli.output;
  const std::string summary = ReadText(dir / "run" / "summary.json");
  EXPECT_NE(summary.find((dir / "my_arm.xml").string()), std::string::npos);
}

// Exactly one of arm, model and [robot]; exactly one of home, q_deg and ik_seed_deg;
// balancing-arm is refused with the reason.
TEST_F(RobotModelTest, ExactlyOneSource) {
  const fs::path dir = FreshDir("basereact_robot_", "one");
  const std::string file = ThirdPartyScenario(dir).string();
  for (const auto& [override_, message] : std::vector<std::pair<std::string, std::string>>{
           {"arm=planar3", "exactly one of arm, model and [robot]"},
           {"model=x.xml", "exactly one of arm, model and [robot]"},
           {"initial.q_deg=[0,0,0,0,0,0,0]", "exactly one of [robot] home"},
           {"planner=balancing-arm", "balancing-arm is not available for a composed arm"}}) {
    try {
      LoadScenario(file, {override_});
      ADD_FAILURE() << override_ << ": no error";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace basereact
