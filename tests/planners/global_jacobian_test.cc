// Planner `global`'s residual Jacobian with the prefix reuse (each perturbed rollout continues
// from the base point's rollout at the first knot its B-spline coefficient reaches) against the
// plain forward-difference Jacobian (every perturbed rollout from t = 0): the same arithmetic on
// the same inputs, so the two must be equal element for element (tolerance zero), on example 1
// (3 DOF) and 6 (7 DOF), both bases, both path modes and both continuities.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <tuple>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "planners/global/global.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

// example, base, extra setting ("" for none)
using JacobianCase = std::tuple<std::string, std::string, std::string>;

class GlobalJacobianTest : public MujocoTest, public ::testing::WithParamInterface<JacobianCase> {};

TEST_P(GlobalJacobianTest, PrefixReuseIsBitIdentical) {
  const auto& [example, base, extra] = GetParam();
  // one rollout of search budget: the problem is built and the start evaluated, no more needed
  std::vector<std::string> overrides = {"planner=global", "base=" + base,
                                        "planners.global.max_evals=1"};
  if (!extra.empty()) overrides.push_back(extra);
  auto run = PrepareRun(LoadScenario(example, overrides));
  auto* global = dynamic_cast<GlobalPlanner*>(run->planner.get());
  ASSERT_NE(global, nullptr);
  PlanFromStart(*global, run->setup.planner);
  const int n = global->result().variables;
  ASSERT_GT(n, 2);
  // rest, and a motion away from it (small enough to stay on the path: 0.02 rad/s, mm)
  Eigen::VectorXd moved(n);
  for (int i = 0; i < n; ++i) moved(i) = 0.02 * std::sin(1.0 + i);
  for (const Eigen::VectorXd& x : {Eigen::VectorXd(Eigen::VectorXd::Zero(n)), moved}) {
    Eigen::MatrixXd plain = global->ResidualJacobian(x, /*reuse=*/false);
    Eigen::MatrixXd reused = global->ResidualJacobian(x, /*reuse=*/true);
    ASSERT_EQ(plain.cols(), n);
    ASSERT_EQ(reused.rows(), plain.rows());
    ASSERT_EQ(reused.cols(), plain.cols());
    EXPECT_GT(plain.cwiseAbs().maxCoeff(), 0);  // a Jacobian with content
    int differing = 0;
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < plain.rows(); ++i) differing += reused(i, j) != plain(i, j);
    }
    EXPECT_EQ(differing, 0) << "of " << plain.size() << " entries; max difference "
                            << (reused - plain).cwiseAbs().maxCoeff();
    // the reuse applies: the last coefficient's basis function starts late (past the first
    // half of the maneuver), so its column is zero at knot 0's wrench rows in both
    EXPECT_EQ(plain.col(n - 1).head(6).cwiseAbs().maxCoeff(), 0);
    EXPECT_GT(plain.col(n - 1).cwiseAbs().maxCoeff(), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    GlobalJacobian, GlobalJacobianTest,
    ::testing::Values(
        JacobianCase{"example1", "mounted", ""}, JacobianCase{"example1", "floating", ""},
        JacobianCase{"example1", "mounted", "planners.global.mode=\"free_path\""},
        JacobianCase{"example1", "floating", "planners.global.continuity=\"acceleration\""},
        JacobianCase{"example6", "mounted", ""}, JacobianCase{"example6", "floating", ""}),
    [](const ::testing::TestParamInfo<JacobianCase>& info) {
      std::string name = std::get<0>(info.param) + "_" + std::get<1>(info.param);
      const std::string& extra = std::get<2>(info.param);
      if (extra.find("free_path") != std::string::npos) name += "_free_path";
      if (extra.find("acceleration") != std::string::npos) name += "_acceleration";
      return name;
    });

}  // namespace
}  // namespace basereact
