// Planner `rns`: its QR path (the default) against the JacobiSVD path it replaced
// (set_exact_svd), in whole runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "assembly/prepare_run.h"
#include "io/run_log.h"
#include "io/scenario.h"
#include "planners/rns/rns.h"
#include "sim/runner.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

struct Outcome {
  double cost_integral, final_joint_speed, max_path_err;
};

Outcome RunRns(const std::string& example, const std::string& base, bool exact_svd) {
  auto run = PrepareRun(LoadScenario(example, {"planner=rns", "base=" + base}));
  auto* rns = dynamic_cast<RnsPlanner*>(run->planner.get());
  EXPECT_NE(rns, nullptr);
  if (rns) rns->set_exact_svd(exact_svd);
  SummaryStats stats;
  RunResult r = basereact::Run(run->setup, *run->planner, {&stats});
  EXPECT_TRUE(r.ok) << r.reason;
  return {stats.cost_integral(), stats.final_joint_speed(), stats.max_path_err()};
}

// The two give the same law to rounding (the null-space basis differs, the law does not depend on
// it), and the closed loop keeps rounding from growing: measured on the default bench, every
// physical log column within 3.7e-12 of its scale. Asserted: 1e-9 relative on the integral of
// G and the final joint speed; the path error (~1e-6, itself rounding-sized in part) within
// 1e-12 absolute (measured ~1e-15).
TEST(RnsQrTest, SameRunsAsTheSvdToRounding) {
  for (const std::string example : {"example3", "example6"}) {
    for (const std::string base : {"mounted", "floating"}) {
      const Outcome svd = RunRns(example, base, true), qr = RunRns(example, base, false);
      EXPECT_NEAR(qr.cost_integral, svd.cost_integral, 1e-9 * std::abs(svd.cost_integral))
          << example << " " << base;
      EXPECT_NEAR(qr.final_joint_speed, svd.final_joint_speed,
                  1e-9 * std::max(1e-6, std::abs(svd.final_joint_speed)))
          << example << " " << base;
      EXPECT_NEAR(qr.max_path_err, svd.max_path_err, 1e-12) << example << " " << base;
      EXPECT_GT(svd.cost_integral, 0) << example << " " << base;
    }
  }
}

}  // namespace
}  // namespace basereact
