// Long maneuvers plan in their own time (model/planner.h TimeScale, docs/ssrms.md "Scaling to
// minutes"): a maneuver s times longer than the planners' settings are tuned for divides the
// rollouts' feedback bandwidth by s, and local's accelerations by s^2, so that the planning
// problem per coarse rollout tick is the tuned one's. A time-scaled path (task.profile =
// "time-scaled") at T and at k T is the same path, uniformly slower: its reaction F ~ 1/T^2, so
// integral G ~ 1/T^3 when the plans are the same in the maneuver's time.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "assembly/run_scenario.h"
#include "io/scenario.h"
#include "model/planner.h"
#include "sys/errors.h"
#include "tests/cli_util.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

TEST(TimeScale, GainsAsGivenUpToTheTunedDurationScaledBeyond) {
  EXPECT_EQ(TimeScale(0.76, kTunedDurationS), 1);
  EXPECT_EQ(TimeScale(kTunedDurationS, kTunedDurationS), 1);
  EXPECT_DOUBLE_EQ(TimeScale(200, kTunedDurationS), 100);

  const PathGains tuned;  // 900 1/s^2, 60 1/s
  const PathGains same = ScaledPathGains(tuned, 1);
  EXPECT_EQ(same.kp, tuned.kp);
  EXPECT_EQ(same.kd, tuned.kd);
  // 100 times longer: bandwidth sqrt(kp) and kd / 100 times, the damping ratio kept
  const PathGains slow = ScaledPathGains(tuned, 100);
  EXPECT_DOUBLE_EQ(std::sqrt(slow.kp) * 100, std::sqrt(tuned.kp));
  EXPECT_DOUBLE_EQ(slow.kd * 100, tuned.kd);
  EXPECT_DOUBLE_EQ(slow.kd / std::sqrt(slow.kp), tuned.kd / std::sqrt(tuned.kp));
}

TEST(TimeScale, TunedDurationMustBePositive) {
  EXPECT_THROW(LoadScenario("example1", {"plan.tuned_duration=0"}), InputError);
}

class TimeScaleRunTest : public MujocoTest {
 protected:
  // integral G dt of example 1's path, time-scaled to `duration` s, times duration^3
  double ScaledCost(const std::string& planner, double duration) {
    const fs::path out = FreshDir("basereact_time_scale_",
                                  planner + "_" + std::to_string(static_cast<int>(duration)));
    RunOutcome o =
        RunScenario(LoadScenario("example1", {"planner=" + planner, "task.profile=\"time-scaled\"",
                                              "task.duration=" + std::to_string(duration),
                                              "sim.log_every=100"}),
                    out);
    EXPECT_TRUE(o.ok) << planner << " at " << duration << " s: " << o.reason;
    const double s = TimeScale(duration, kTunedDurationS);
    EXPECT_DOUBLE_EQ(o.summary["time_scale"].get<double>(), s);
    EXPECT_DOUBLE_EQ(o.summary["path_gains"]["kd"].get<double>(), PathGains().kd / s);
    return o.summary["cost_integral"].get<double>() * std::pow(duration, 3);
  }
};

// The same planning problem in the maneuver's time: integral G T^3 at 10 times the tuned
// duration equals the tuned duration's. Tolerance 1 %: what does not scale is the 1-ms
// simulation tick (a tenth as fine, relative to the maneuver, at the tuned duration) and the
// tracking controller's absolute gains; measured at 40 s: 0.02 % (unoptimized), 0.07 %
// (horizon), 0.06 % (global), 0.23 % (local). Unscaled, global and local failed on this
// 20-s maneuver (their coarse rollouts diverged: "no motion along the path could be
// evaluated"; a NaN control).
TEST_F(TimeScaleRunTest, PlansScaleWithTheManeuver) {
  for (const std::string planner : {"unoptimized", "local", "horizon", "global"}) {
    const double tuned = ScaledCost(planner, kTunedDurationS);
    const double slow = ScaledCost(planner, 10 * kTunedDurationS);
    EXPECT_NEAR(slow / tuned, 1, 0.01) << planner << ": " << tuned << " vs " << slow;
  }
}

}  // namespace
}  // namespace basereact
