// RegisterPlanner (planners/planners.h): a planner registered from outside the list is found by
// name, parsed from a scenario and run. Registration lasts for the process, so the tests that
// register run in a child (EXPECT_EXIT forks): the other suites iterate PlannerList.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "assembly/prepare_run.h"
#include "assembly/run_scenario.h"
#include "io/scenario.h"
#include "planners/planners.h"
#include "planners/pseudoinverse/pseudoinverse.h"
#include "sys/errors.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

std::atomic<int> plans{0};

// The built-in pseudoinverse law, counting its plans: proof that this class is what ran.
class CountingPlanner : public PseudoinversePlanner {
 public:
  explicit CountingPlanner(PseudoinverseSettings s) : PseudoinversePlanner(s) {}
  void Plan(const PlannerState& state, JointPlan* plan) override {
    ++plans;
    PseudoinversePlanner::Plan(state, plan);
  }
};

// In the child: registers `counting`, runs example1 with it; prints why on failure.
int RegisterAndRun() {
  RegisterPlanner(ArmPlannerEntry<CountingPlanner, PseudoinverseSettings>("counting", "test"));
  if (FindPlanner("counting").name != "counting") return 3;
  if (PlannerList().back().name != "counting") return 4;
  Scenario scenario =
      LoadScenario("example1", {"planner=counting", "planners.counting.null_damping=10"});
  fs::path out = fs::temp_directory_path() / ("registry_test_" + std::to_string(::getpid()));
  RunOutcome outcome = RunPrepared(PrepareRun(scenario).get(), out);
  fs::remove_all(out);
  if (!outcome.ok) {
    std::cerr << "run failed: " << outcome.reason << "\n";
    return 5;
  }
  if (plans == 0) return 6;
  std::cerr << "registered planner ran: " << plans << " plans\n";
  return 0;
}

TEST(PlannerRegistryTest, RegisteredPlannerIsFoundAndRuns) {
  EXPECT_EXIT(std::exit(RegisterAndRun()), ::testing::ExitedWithCode(0),
              "registered planner ran: [1-9][0-9]* plans");
}

TEST(PlannerRegistryTest, UnknownBeforeRegistration) {
  EXPECT_THROW(FindPlanner("counting"), InputError);
}

TEST(PlannerRegistryTest, RejectsKnownNamesAndIncompleteEntries) {
  EXPECT_THROW(RegisterPlanner(ArmPlannerEntry<CountingPlanner, PseudoinverseSettings>(
                   "pseudoinverse", "a second one")),
               InputError);
  PlannerEntry no_make = ArmPlannerEntry<CountingPlanner, PseudoinverseSettings>("x", "test");
  no_make.bind = nullptr;
  EXPECT_THROW(RegisterPlanner(no_make), InputError);
  PlannerEntry unnamed = ArmPlannerEntry<CountingPlanner, PseudoinverseSettings>("", "test");
  EXPECT_THROW(RegisterPlanner(unnamed), InputError);
}

// docs/own-planner.md quotes the example whole, and it stays "well under 100 lines".
TEST(OwnPlannerDocTest, QuotesTheWholeExample) {
  const std::string doc = ReadText(SourcePath("docs/own-planner.md"));
  for (const char* file :
       {"examples/my_planner/my_planner.cc", "examples/my_planner/CMakeLists.txt"}) {
    const std::string text = ReadText(SourcePath(file));
    ASSERT_FALSE(text.empty()) << file;
    EXPECT_NE(doc.find(text), std::string::npos) << "docs/own-planner.md does not quote " << file;
  }
  const std::string cc = ReadText(SourcePath("examples/my_planner/my_planner.cc"));
  EXPECT_LT(std::count(cc.begin(), cc.end(), '\n'), 90);
}

}  // namespace
}  // namespace basereact
