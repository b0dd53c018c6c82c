// KinematicRollout's path-sample cache (src/model/rollout.h, PathSample): a rollout that has
// evaluated thousands of times (so that the cache's slots collide and are overwritten) returns,
// at every time, bit for bit the point of a fresh rollout that evaluates the path directly. The
// first, forward pass evaluates the path directly too (the cache is made when a rollout goes
// back: the reverse pass), so the comparison covers both.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/scenario.h"
#include "model/rollout.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

class PathCacheTest : public MujocoTest {};

TEST_F(PathCacheTest, CachedSamplesEqualFreshEvaluations) {
  for (const std::string base : {"mounted", "floating"}) {
    auto run = PrepareRun(LoadScenario("example6", {"planner=rns", "base=" + base}));
    const PlannerSetup& setup = run->setup.planner;
    const double T = setup.path->duration(), dt = T / 1500;  // 1500 knots: 3x the 512 slots
    std::vector<double> times;
    for (int k = 0; k <= 1500; ++k) times.push_back(k * dt);
    // the same times again in another order and with another tick (other t + dt), then the
    // first order: hits, misses and overwritten slots
    KinematicRollout cached(setup);
    for (double t : times) cached.Evaluate(t, setup.qpos0, setup.qvel0, dt);
    for (auto it = times.rbegin(); it != times.rend(); ++it)
      cached.Evaluate(*it, setup.qpos0, setup.qvel0, 2 * dt);
    int compared = 0;
    for (size_t k = 0; k < times.size(); k += 7) {
      const RolloutPoint p = cached.Evaluate(times[k], setup.qpos0, setup.qvel0, dt);
      KinematicRollout fresh(setup);  // an empty cache: the path evaluated directly
      const RolloutPoint& q = fresh.Evaluate(times[k], setup.qpos0, setup.qvel0, dt);
      // tolerance zero: a hit must return the very numbers of a new evaluation
      for (int i = 0; i < 6; ++i) ASSERT_EQ(p.error(i), q.error(i)) << base << " t " << times[k];
      ASSERT_EQ(p.xdd_cmd.size(), q.xdd_cmd.size());
      for (int i = 0; i < p.xdd_cmd.size(); ++i)
        ASSERT_EQ(p.xdd_cmd(i), q.xdd_cmd(i)) << base << " t " << times[k];
      ++compared;
    }
    EXPECT_EQ(compared, 215);
  }
}

}  // namespace
}  // namespace basereact
