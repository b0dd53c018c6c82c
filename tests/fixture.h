// Test fixture in the spirit of MuJoCo's test/fixture.h: any MuJoCo error or warning raised
// while a test runs is a test failure.
#ifndef BASEREACT_TESTS_FIXTURE_H_
#define BASEREACT_TESTS_FIXTURE_H_

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "model/joint_plan.h"
#include "model/model.h"
#include "model/planner.h"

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

// Writes `text` to `path` (binary: the bytes as given); fails the test when it cannot.
inline void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  ASSERT_TRUE(out.good()) << path;
  ASSERT_TRUE(std::filesystem::is_regular_file(path)) << path;
}

// A binary STL tetrahedron with edges of `edge` m along the axes from the origin, faces outward:
// an 80-byte header, 4 triangles of normal + 3 vertices (float32) and a 2-byte attribute each.
inline std::string TetrahedronStl(float edge) {
  const float v[4][3] = {{0, 0, 0}, {edge, 0, 0}, {0, edge, 0}, {0, 0, edge}};
  const int faces[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  std::string stl(80, ' ');
  const uint32_t count = 4;
  stl.append(reinterpret_cast<const char*>(&count), 4);
  for (const auto& f : faces) {
    const float normal[3] = {0, 0, 0};
    stl.append(reinterpret_cast<const char*>(normal), 12);
    for (int k : f) stl.append(reinterpret_cast<const char*>(v[k]), 12);
    stl.append(2, '\0');
  }
  return stl;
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
