// Test fixture in the spirit of MuJoCo's test/fixture.h: any MuJoCo error or warning raised
// while a test runs is a test failure.
#ifndef BASEREACT_TESTS_FIXTURE_H_
#define BASEREACT_TESTS_FIXTURE_H_

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/joint_plan.h"
#include "core/model.h"
#include "core/planner.h"

namespace basereact {

class MujocoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    InstallMujocoHandlers();
    TakeMujocoWarningText();
  }
  void TearDown() override {
    if (auto text = TakeMujocoWarningText()) ADD_FAILURE() << "MuJoCo warning: " << *text;
  }
};

// The whole content of a file ("" when it cannot be read).
inline std::string ReadText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Path of a file shipped in the source tree (models/, scenarios/).
inline std::filesystem::path SourcePath(const std::string& relative) {
  return std::filesystem::path(BASEREACT_DATA_DIR) / relative;
}

// Resets `planner` with `setup` and plans once from the setup's initial state (qpos0, qvel0,
// t = 0): what a run's first planning call sees.
inline JointPlan PlanFromStart(Planner& planner, const PlannerSetup& setup) {
  planner.Reset(setup);
  PlannerState state;
  state.qpos = setup.qpos0;
  state.qvel = setup.qvel0;
  JointPlan plan;
  planner.Plan(state, &plan);
  return plan;
}

}  // namespace basereact

#endif  // BASEREACT_TESTS_FIXTURE_H_
