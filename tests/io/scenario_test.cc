// Scenario files: the paper's examples as decided in docs/scenarios.md, strict keys, overrides.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "model/rotation.h"
#include "sys/errors.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

std::string Message(const std::string& scenario, const std::vector<std::string>& overrides) {
  try {
    auto run = PrepareRun(LoadScenario(scenario, overrides));
    run->planner->Reset(run->setup.planner);  // planners check their settings against the model
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioTest, BuiltinsAreTheSixExamples) {
  std::vector<std::string> names = BuiltinScenarios();
  ASSERT_EQ(names.size(), 6u);
  for (int k = 1; k <= 6; ++k) {
    EXPECT_EQ(names[k - 1], "example" + std::to_string(k));
    Scenario s = LoadScenario(names[k - 1]);
    EXPECT_EQ(s.plan_steps, 20);
    EXPECT_EQ(s.base, "mounted");
    EXPECT_NO_THROW(PrepareRun(s));
  }
}

// Example 1: joint 1 at (1, 1); the paper's angles put the tip 1.3 mm from (2.5, 2.5); the path
// is the paper's displacement (+0.5, +0.5) m from there, minimum time for 7 m/s^2.
TEST(ScenarioTest, Example1Geometry) {
  auto run = PrepareRun(LoadScenario("example1"));
  const CartesianPath& path = *run->path;
  EXPECT_NEAR(path.p0().x(), 2.5, 1e-3);
  EXPECT_NEAR(path.p0().y(), 2.5, 1.5e-3);
  EXPECT_GT(std::abs(path.p0().y() - 2.5), 1e-3);  // the documented 1.3 mm
  EXPECT_NEAR((path.p1() - path.p0() - Eigen::Vector3d(0.5, 0.5, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR(path.PeakLinearAccel(), 7.0, 1e-9);
  EXPECT_NEAR(path.profile().c(), kMinTimeCycloidC, 1e-12);
  EXPECT_NEAR(run->q0(2) * 180 / M_PI, -82.7, 1e-12);
}

// Examples 4-5 keep the tip orientation (horizontal, -0.02 deg) while translating.
TEST(ScenarioTest, Example4KeepsOrientation) {
  auto run = PrepareRun(LoadScenario("example4"));
  EXPECT_EQ(run->path->angle(), 0.0);
  double tip_angle = std::atan2(run->path->R0()(1, 0), run->path->R0()(0, 0)) * 180 / M_PI;
  EXPECT_NEAR(tip_angle, 85.1 - 24.2 - 82.1 - 5.73 + 26.91, 1e-9);
  EXPECT_EQ(run->setup.planner.locked, std::vector<bool>({true, false, false, false, false}));
}

// Example 6: IK puts the tip exactly on the start pose; roll-pitch-yaw orientations give a
// 1.824 rad rotation whose peak acceleration (2.96 rad/s^2) stays under the paper's 3.351, so
// the 2 m/s^2 linear limit binds in the given 2 s.
TEST(ScenarioTest, Example6InverseKinematicsAndLimits) {
  auto run = PrepareRun(LoadScenario("example6"));
  EXPECT_LT(run->ik_error, 1e-10);
  const double documented[7] = {56.14, -118.65, 5.76,  122.99,
                                26.30, -15.52,  -14.89};  // docs/scenarios.md
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(run->q0(i) * 180 / M_PI, documented[i], 0.01) << i;
  const mjModel* m = run->model.get();
  DataPtr d = MakeData(m);
  mju_copy(d->qpos, run->setup.planner.qpos0.data(), m->nq);
  mj_kinematics(m, d.get());
  Eigen::Vector3d p;
  Eigen::Matrix3d R;
  EndEffectorPose(d.get(), run->arm, &p, &R);
  EXPECT_LT((p - Eigen::Vector3d(0.38, 0.62, 0.68)).norm(), 1e-10);
  EXPECT_LT((R - RpyToMatrix({-0.47, 0.50, 0.73})).norm(), 1e-10);
  EXPECT_NEAR(run->path->duration(), 2.0, 1e-12);
  EXPECT_NEAR(run->path->PeakLinearAccel(), 2.0, 1e-9);
  EXPECT_NEAR(run->path->angle(), 1.8239, 1e-4);
  EXPECT_NEAR(run->path->PeakAngularAccel(), 2.9615, 1e-3);
  EXPECT_LT(run->path->PeakAngularAccel(), 3.351);
}

TEST(ScenarioTest, OverridesApply) {
  Scenario s = LoadScenario("example2", {"plan.steps=40", "base=floating", "sim.dt=0.0005",
                                         "floating.base_mass=250", "planner=unoptimized"});
  EXPECT_EQ(s.plan_steps, 40);
  EXPECT_EQ(s.base, "floating");
  EXPECT_EQ(s.dt, 0.0005);
  auto run = PrepareRun(s);
  EXPECT_EQ(run->model->opt.timestep, 0.0005);
  EXPECT_EQ(run->model->body_mass[run->arm.base_body], 250);
  EXPECT_TRUE(run->arm.floating);
}

TEST(ScenarioTest, StrictKeys) {
  EXPECT_NE(Message("example1", {"plan.stepz=3"}).find("unknown key 'stepz'"), std::string::npos);
  EXPECT_NE(Message("example1", {"colour=red"}).find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(Message("example1", {"plan.steps=many"}).find("expected an integer"),
            std::string::npos);
  EXPECT_NE(Message("example1", {"planners.pseudoinverse.gain=1"}).find("unknown key 'gain'"),
            std::string::npos);
  EXPECT_NE(Message("example1", {"planners.magic.x=1"}).find("unknown planner 'magic'"),
            std::string::npos);
  EXPECT_NE(Message("example1", {"planner=magic"}).find("unknown planner 'magic'"),
            std::string::npos);
  EXPECT_NE(Message("example1", {"base=orbit"}).find("mounted, floating or station"),
            std::string::npos);
  EXPECT_NE(Message("example1", {"initial.q_deg=[1, 2]"}).find("needs 3 joint angles"),
            std::string::npos);
  EXPECT_NE(Message("example1", {"task.linear_accel=0"}).find("[task]"), std::string::npos);
  EXPECT_NE(Message("example1", {"planners.unoptimized.held=[1, 2]", "planner=unoptimized"})
                .find("hold 1 joint(s)"),
            std::string::npos);
  EXPECT_NE(Message("example7", {}).find("unknown scenario 'example7'"), std::string::npos);
  // every message names the file
  EXPECT_NE(Message("example1", {"plan.stepz=3"}).find("example1.toml"), std::string::npos);
}

TEST(ScenarioTest, MalformedFilesNameTheFile) {
  fs::path dir = fs::temp_directory_path() / "basereact_scenario_test";
  fs::create_directories(dir);
  std::ofstream(dir / "broken.toml") << "arm = \"planar3\"\n[task\n";
  std::string msg = Message((dir / "broken.toml").string(), {});
  EXPECT_NE(msg.find("broken.toml:2"), std::string::npos) << msg;

  std::ofstream(dir / "bad_model.xml") << "<mujoco><worldbody><body><joint type='hinge'/></body>";
  std::ifstream in(SourcePath("scenarios/example1.toml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir / "uses_bad_model.toml") << "model = \"bad_model.xml\"\n" << text;
  msg = Message((dir / "uses_bad_model.toml").string(), {});
  EXPECT_NE(msg.find("bad_model.xml"), std::string::npos) << msg;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace basereact
