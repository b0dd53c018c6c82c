// Planner `local`, the paper's local redundancy optimization (Sec. IV.B): whole runs on the
// paper's examples, its settings, the NLopt algorithms, joint limits and its log columns.
// The numbers printed here (cost_integral and cost_step_sum against both baselines) are the
// ones reported for the planner.
#include <gtest/gtest.h>
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "assembly/prepare_run.h"
#include "io/run_log.h"
#include "io/scenario.h"
#include "model/joint_plan.h"
#include "model/planner.h"
#include "optim/nlopt_solver.h"
#include "sim/runner.h"
#include "sys/errors.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

// rest_weight (N^2 s^2 / rad^2) measured to bring every example, on both bases, to rest at the
// end of the maneuver (final joint speed <= 1.4e-3 rad/s; 30 leaves example 1 floating at
// 0.049 rad/s, 10 leaves it at 0.54 rad/s).
constexpr double kRestWeight = 100;

// Records the planner's diagnostics and the planned and measured joint angles.
class Recorder : public RunObserver {
 public:
  void OnStart(const RunInfo& info) override { names = info.diagnostic_names; }
  void OnSample(const Sample& s) override {
    for (size_t c = 0; c < names.size() && c < s.diagnostics.size(); ++c) {
      columns[names[c]].push_back(s.diagnostics[c]);
    }
    q.push_back(s.q);
    q_ref.push_back(s.q_ref);
  }
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> columns;
  std::vector<Eigen::VectorXd> q, q_ref;
};

struct Outcome {
  RunResult result;
  SummaryStats stats;
  Recorder recorder;
};

std::vector<std::string> Overrides(const std::string& planner, const std::string& base,
                                   const std::vector<std::string>& settings) {
  std::vector<std::string> out = {"planner=" + planner, "base=" + base};
  for (const std::string& s : settings) out.push_back("planners." + planner + "." + s);
  return out;
}

// Runs `planner` on example k with its settings ("key=value" under [planners.<planner>]).
std::unique_ptr<Outcome> RunExample(int k, const std::string& planner, const std::string& base,
                                    const std::vector<std::string>& settings = {}) {
  auto run =
      PrepareRun(LoadScenario("example" + std::to_string(k), Overrides(planner, base, settings)));
  auto out = std::make_unique<Outcome>();
  out->result = basereact::Run(run->setup, *run->planner, {&out->stats, &out->recorder});
  return out;
}

std::string Line(const std::string& label, const Outcome& o) {
  char buffer[256];
  std::snprintf(
      buffer, sizeof(buffer),
      "%-22s %-6s int G %10.4g | step-sum G %10.4g | max path err %8.2e | final speed %8.3g",
      label.c_str(), o.result.ok ? "ok" : "FAILED", o.stats.cost_integral(),
      o.stats.cost_step_sum(), o.stats.max_path_err(), o.stats.final_joint_speed());
  return buffer;
}

using Case = std::tuple<int, std::string>;  // example, base

std::string CaseName(const ::testing::TestParamInfo<Case>& info) {
  return "example" + std::to_string(std::get<0>(info.param)) + "_" + std::get<1>(info.param);
}

std::vector<Case> AllCases() {
  std::vector<Case> cases;
  for (int k = 1; k <= 6; ++k) {
    for (const char* base : {"mounted", "floating"}) cases.emplace_back(k, base);
  }
  return cases;
}

// Examples 3 and 5 leave two redundant DOF; 1, 2, 4 and 6 one.
bool TwoRedundantDof(int example) { return example == 3 || example == 5; }

// The paper's method as is (defaults), against both baselines. With one redundant DOF it follows
// the path (< 1 mm) but ends the maneuver with the arm still moving (eq. 21 does not ask the
// self-motion to stop; asserted for the improved settings below). With two redundant DOF the
// self-motion runs away (10-30 rad/s, int G 10^2-10^4 x the baselines'): whether MuJoCo then
// gives up is chaotic (it does with xtol_rel 1e-3 or 16 substeps on example 3 mounted), so
// those runs are reported, not asserted.
class LocalDefaultTest : public MujocoTest, public ::testing::WithParamInterface<Case> {};

TEST_P(LocalDefaultTest, RunsAndIsComparedWithBaselines) {
  auto [example, base] = GetParam();
  auto local = RunExample(example, "local", base);
  if (TwoRedundantDof(example)) TakeMujocoWarningText();  // reported below, not asserted
  auto unoptimized = RunExample(example, "unoptimized", base);
  auto pseudoinverse = RunExample(example, "pseudoinverse", base);
  std::cout << "example" << example << " " << base << "\n"
            << "  " << Line("local (defaults)", *local) << "\n"
            << "  " << Line("unoptimized", *unoptimized) << "\n"
            << "  " << Line("pseudoinverse", *pseudoinverse) << "\n";
  RecordProperty("local_cost_integral", std::to_string(local->stats.cost_integral()));
  RecordProperty("local_cost_step_sum", std::to_string(local->stats.cost_step_sum()));
  RecordProperty("unoptimized_cost_integral", std::to_string(unoptimized->stats.cost_integral()));
  RecordProperty("pseudoinverse_cost_integral",
                 std::to_string(pseudoinverse->stats.cost_integral()));
  ASSERT_TRUE(unoptimized->result.ok && pseudoinverse->result.ok);
  if (!TwoRedundantDof(example)) {
    ASSERT_TRUE(local->result.ok) << local->result.reason;
    EXPECT_LT(local->stats.max_path_err(), 1e-3);
    EXPECT_LT(local->stats.max_ori_err(), 1e-3);
    // one optimization per plan, with evaluations and a valid NLopt code
    const auto& evals = local->recorder.columns["evals"];
    const auto& status = local->recorder.columns["nlopt_status"];
    ASSERT_FALSE(evals.empty());
    EXPECT_GE(*std::min_element(evals.begin(), evals.end()), 1);
    EXPECT_GE(*std::min_element(status.begin(), status.end()), NLOPT_FORCED_STOP);
    EXPECT_LE(*std::max_element(status.begin(), status.end()), NLOPT_MAXTIME_REACHED);
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, LocalDefaultTest, ::testing::ValuesIn(AllCases()), CaseName);

// The improvement (rest_weight) brings every example on both bases to rest on the path.
class LocalRestTest : public MujocoTest, public ::testing::WithParamInterface<Case> {};

TEST_P(LocalRestTest, FollowsPathAndEndsAtRest) {
  auto [example, base] = GetParam();
  auto local = RunExample(example, "local", base, {"rest_weight=" + std::to_string(kRestWeight)});
  std::cout << "example" << example << " " << base << "  " << Line("local rest_weight=100", *local)
            << "\n";
  RecordProperty("cost_integral", std::to_string(local->stats.cost_integral()));
  RecordProperty("cost_step_sum", std::to_string(local->stats.cost_step_sum()));
  ASSERT_TRUE(local->result.ok) << local->result.reason;
  EXPECT_LT(local->stats.max_path_err(), 1e-3);
  EXPECT_LT(local->stats.max_ori_err(), 1e-3);
  EXPECT_LT(local->stats.final_joint_speed(), 0.05);
}

INSTANTIATE_TEST_SUITE_P(Examples, LocalRestTest, ::testing::ValuesIn(AllCases()), CaseName);

// The paper's claim on example 3 (Sec. V.A.1): the optimized step-end reactions are far below
// those of the non-optimal comparison. The defaults run away (reported); with rest_weight the
// claim holds by more than an order of magnitude.
TEST_F(MujocoTest, LocalExample3StepSumBelowUnoptimized) {
  auto unoptimized = RunExample(3, "unoptimized", "mounted");
  auto faithful = RunExample(3, "local", "mounted");
  TakeMujocoWarningText();  // the defaults' run away is reported, not asserted
  auto improved = RunExample(3, "local", "mounted", {"rest_weight=" + std::to_string(kRestWeight)});
  std::cout << "example3 mounted, cost_step_sum: unoptimized " << unoptimized->stats.cost_step_sum()
            << ", local (defaults) " << faithful->stats.cost_step_sum() << " ("
            << (faithful->result.ok ? "ok" : faithful->result.reason) << "), local rest_weight=100 "
            << improved->stats.cost_step_sum() << "\n";
  ASSERT_TRUE(unoptimized->result.ok && improved->result.ok);
  EXPECT_LT(improved->stats.cost_step_sum(), 0.1 * unoptimized->stats.cost_step_sum());
}

// Every algorithm, the integral cost, 2-4 shape functions, acceleration continuity and the
// planned first column (also with acceleration continuity) run example 1 on the path.
TEST_F(MujocoTest, LocalVariantsRunExample1) {
  const std::vector<std::vector<std::string>> variants = {
      {"algorithm=\"LD_LBFGS\""},   {"algorithm=\"LD_SLSQP\""},
      {"algorithm=\"LN_BOBYQA\""},  {"algorithm=\"LN_NEWUOA_BOUND\""},
      {"algorithm=\"LM\""},         {"cost=\"integral\""},
      {"shape_functions=2"},        {"shape_functions=3"},
      {"shape_functions=4"},        {"continuity=\"acceleration\""},
      {"first_column=\"planned\""}, {"first_column=\"planned\"", "continuity=\"acceleration\""},
  };
  for (const auto& v : variants) {
    std::string label = v[0];
    for (size_t i = 1; i < v.size(); ++i) label += " " + v[i];
    SCOPED_TRACE(label);
    auto local = RunExample(1, "local", "mounted", v);
    std::cout << "example1 mounted  " << Line("local " + label, *local) << "\n";
    ASSERT_TRUE(local->result.ok) << local->result.reason;
    EXPECT_LT(local->stats.max_path_err(), 1e-3);
    const auto& evals = local->recorder.columns["evals"];
    ASSERT_FALSE(evals.empty());
    EXPECT_GE(*std::max_element(evals.begin(), evals.end()), 2);
  }
}

// Levenberg-Marquardt minimizes the sum of squares of Cost's residuals: at the first planning
// step (the same measured state, the arm at rest, and the same warm start for both) it reaches
// at least the J that L-BFGS reaches, for every form of the cost. A residual vector whose squares
// did not sum to J (a weight left out) would leave LM at another point, its J higher.
TEST_F(MujocoTest, LocalLevenbergMarquardtMinimizesTheSameCost) {
  const std::vector<std::vector<std::string>> variants = {
      {},
      {"cost=\"integral\""},
      {"rest_weight=" + std::to_string(kRestWeight)},
      {"cost=\"integral\"", "rest_weight=" + std::to_string(kRestWeight)},
  };
  for (const auto& v : variants) {
    std::vector<std::string> lm = v;
    lm.push_back("algorithm=\"LM\"");
    auto a = RunExample(1, "local", "mounted", v);
    auto b = RunExample(1, "local", "mounted", lm);
    ASSERT_TRUE(a->result.ok && b->result.ok) << b->result.reason;
    const double j_lbfgs = a->recorder.columns["opt_cost"].at(0);
    const double j_lm = b->recorder.columns["opt_cost"].at(0);
    // measured: LM lower by 2.2e-3 relative with the defaults (L-BFGS stops early there), equal
    // to 2e-6 otherwise; the assertion allows LM 1e-4 above
    EXPECT_LE(j_lm, j_lbfgs * (1 + 1e-4)) << (v.empty() ? "defaults" : v[0]);
    std::cout << "first step J: L-BFGS " << j_lbfgs << " (" << a->recorder.columns["evals"].at(0)
              << " evals), LM " << j_lm << " (" << b->recorder.columns["evals"].at(0) << ")\n";
  }
}

// An exhausted evaluation budget is a diagnostic (NLOPT_MAXEVAL_REACHED = 5), not a failure.
TEST_F(MujocoTest, LocalEvaluationBudgetIsADiagnostic) {
  auto local = RunExample(1, "local", "mounted",
                          {"max_evals=2", "rest_weight=" + std::to_string(kRestWeight)});
  ASSERT_TRUE(local->result.ok) << local->result.reason;
  const auto& status = local->recorder.columns["nlopt_status"];
  EXPECT_GT(std::count(status.begin(), status.end(), 5.0), 0);
  const auto& evals = local->recorder.columns["evals"];
  EXPECT_LT(*std::max_element(evals.begin(), evals.end()), 20);  // defaults: ~50 per step
  EXPECT_LT(local->stats.max_path_err(), 1e-3);
}

// The automatic partition of example 1 makes joint 2 redundant; `redundant` pins another.
TEST_F(MujocoTest, LocalPinnedRedundantJointIsUsed) {
  auto automatic = RunExample(1, "local", "mounted");
  auto pinned = RunExample(1, "local", "mounted", {"redundant=[1]"});
  ASSERT_TRUE(automatic->result.ok && pinned->result.ok) << pinned->result.reason;
  const auto& a = automatic->recorder.columns["redundant_joint"];
  const auto& p = pinned->recorder.columns["redundant_joint"];
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(p.empty());
  EXPECT_EQ(std::count(a.begin(), a.end(), 2.0), static_cast<long>(a.size()));
  EXPECT_EQ(std::count(p.begin(), p.end(), 1.0), static_cast<long>(p.size()));
  EXPECT_LT(pinned->stats.max_path_err(), 1e-3);
}

std::string InputErrorMessage(int example, const std::vector<std::string>& settings) {
  try {
    auto run = PrepareRun(
        LoadScenario("example" + std::to_string(example), Overrides("local", "mounted", settings)));
    run->planner->Reset(run->setup.planner);  // settings that depend on the model
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LocalSettingsTest, BadSettingsAreInputErrors) {
  EXPECT_NE(InputErrorMessage(1, {"no_such_key=1"}).find("no_such_key"), std::string::npos);
  std::string algorithm = InputErrorMessage(1, {"algorithm=\"LD_NEWTON\""});
  EXPECT_NE(algorithm.find("LD_NEWTON"), std::string::npos);
  EXPECT_NE(algorithm.find(optim::NloptAlgorithmList()), std::string::npos);  // the one table
  EXPECT_NE(InputErrorMessage(1, {"shape_functions=1"}).find("shape_functions"), std::string::npos);
  EXPECT_NE(
      InputErrorMessage(1, {"shape_functions=2", "continuity=\"acceleration\""}).find("continuity"),
      std::string::npos);
  EXPECT_NE(InputErrorMessage(1, {"cost=\"peak\""}).find("cost"), std::string::npos);
  EXPECT_NE(InputErrorMessage(1, {"eval_substeps=0"}).find("eval_substeps"), std::string::npos);
  // redundancy 1 on example 1, 2 on example 3; example 2 locks joint 1
  EXPECT_NE(InputErrorMessage(1, {"redundant=[1, 2]"}).find("redundant"), std::string::npos);
  EXPECT_NE(InputErrorMessage(3, {"redundant=[2]"}).find("redundant"), std::string::npos);
  EXPECT_NE(InputErrorMessage(2, {"redundant=[1]"}).find("not a free joint"), std::string::npos);
  EXPECT_NE(InputErrorMessage(1, {"redundant=[4]"}).find("not a free joint"), std::string::npos);
  // and good ones pass
  EXPECT_EQ(InputErrorMessage(1, {"redundant=[2]"}), "");
  EXPECT_EQ(InputErrorMessage(3, {"redundant=[2, 4]", "cost=\"integral\""}), "");
}

// first_column: two plans of example 3 (redundant joints 1 and 2 pinned), the second from the
// first plan's end state with the redundant joints' measured velocity off by kKick (as a
// tracking error would be). Returned: the redundant velocities (rad/s) at the first plan's end,
// as measured for the second, and the second plan's R f(0) (its first column): from knot 1 on
// the plan's qd_r is R f(tau), quadratic in tau (m = 3), so knots 1-3 give R f(0) = 3 qd_1 -
// 3 qd_2 + qd_3 (knot 0 is the measured state, the tick after it takes any velocity step).
constexpr double kKick = 0.5;  // rad/s

struct SecondPlan {
  Eigen::Vector2d first_end, measured, start;
};

SecondPlan PlanTwice(const std::string& first_column) {
  auto run = PrepareRun(LoadScenario(
      "example3", Overrides("local", "mounted",
                            {"redundant=[1, 2]", "first_column=\"" + first_column + "\""})));
  const PlannerSetup& setup = run->setup.planner;
  const ArmIndex& arm = *setup.arm;
  run->planner->Reset(setup);
  PlannerState state{0.0, setup.qpos0, setup.qvel0};
  JointPlan first, second;
  run->planner->Plan(state, &first);
  // the first plan's end state (Evaluate extrapolates its last knot's tick to the end)
  const double dt = setup.sim_dt, t1 = first.end_time();
  Eigen::VectorXd q, qd, qdd;
  first.Evaluate(t1, &q, &qd, &qdd);
  SecondPlan out;
  state.time = t1;
  for (int i = 0; i < arm.n(); ++i) {
    state.qpos(arm.qpos[i]) = q(i);
    state.qvel(arm.dofs[i]) = qd(i);
  }
  for (int j = 0; j < 2; ++j) {
    out.first_end(j) = state.qvel(arm.dofs[j]);
    state.qvel(arm.dofs[j]) += kKick;
    out.measured(j) = state.qvel(arm.dofs[j]);
  }
  run->planner->Plan(state, &second);
  out.start.setZero();
  const double weights[] = {3, -3, 1};
  for (int k = 1; k <= 3; ++k) {
    second.Evaluate(t1 + k * dt, &q, &qd, &qdd);  // knot k
    out.start += weights[k - 1] * qd.head(2);
  }
  return out;
}

// measured: the plan starts from the measured velocity (today's behaviour); planned: from the
// previous plan's end velocity, the kick taken back in the first tick.
TEST(LocalSettingsTest, FirstColumnMeasuredAndPlanned) {
  SecondPlan measured = PlanTwice("measured"), planned = PlanTwice("planned");
  std::cout << "R f(0): measured " << measured.start.transpose() << " (measured qd_r "
            << measured.measured.transpose() << "), planned " << planned.start.transpose()
            << " (previous end " << planned.first_end.transpose() << ")\n";
  EXPECT_LT((measured.start - measured.measured).norm(), 1e-6);
  EXPECT_LT((planned.start - planned.first_end).norm(), 1e-6);
  EXPECT_GT((planned.start - planned.measured).norm(), 0.9 * kKick);
}

// free: the first column is a variable (two more on example 3), and the optimum leaves the
// measured velocity: a velocity step at t_i. With acceleration continuity it is rejected.
TEST(LocalSettingsTest, FirstColumnFreeAllowsAVelocityStep) {
  SecondPlan free = PlanTwice("free");
  std::cout << "R f(0): free " << free.start.transpose() << " (measured qd_r "
            << free.measured.transpose() << ")\n";
  EXPECT_GT((free.start - free.measured).norm(), 1e-3);
  EXPECT_NE(InputErrorMessage(3, {"first_column=\"free\"", "continuity=\"acceleration\""})
                .find("first_column"),
            std::string::npos);
  EXPECT_EQ(InputErrorMessage(3, {"first_column=\"planned\"", "continuity=\"acceleration\""}), "");
  EXPECT_NE(InputErrorMessage(3, {"first_column=\"jump\""}).find("first_column"),
            std::string::npos);
}

// Joint limits: on example 1 (at rest_weight, so the run is repeatable) the redundant joint 2
// swings one way; a range that cuts that swing in half is respected by the plan and the arm,
// the simulator's own limit constraint disabled so that only the planner enforces it.
TEST_F(MujocoTest, LocalRespectsJointLimits) {
  const std::vector<std::string> settings = {"rest_weight=" + std::to_string(kRestWeight)};
  auto free_run = RunExample(1, "local", "mounted", settings);
  ASSERT_TRUE(free_run->result.ok);
  const int j = 1;  // joint 2
  double q0 = free_run->recorder.q_ref.front()(j), lo = q0, hi = q0;
  for (const Eigen::VectorXd& q : free_run->recorder.q_ref) {
    lo = std::min(lo, q(j));
    hi = std::max(hi, q(j));
  }
  const bool up = hi - q0 > q0 - lo;
  const double swing = up ? hi - q0 : q0 - lo;
  ASSERT_GT(swing, 0.1) << "the unconstrained optimum should move joint 2";
  const double limit_lo = up ? lo - 1 : q0 - 0.5 * swing;
  const double limit_hi = up ? q0 + 0.5 * swing : hi + 1;

  // the same run on a model that limits joint 2 (simulator's limit constraint off): with the
  // penalty, and without it (limit_weight = 0) as the control that shows the limit matters
  struct Limited {
    Outcome outcome;
    double violation_ref = 0, violation = 0;  // rad, planned and measured
    std::string limited_joints;
  };
  auto run_limited = [&](double limit_weight) {
    std::vector<std::string> s = settings;
    s.push_back("limit_weight=" + std::to_string(limit_weight));
    auto run = PrepareRun(LoadScenario("example1", Overrides("local", "mounted", s)));
    mjModel* m = run->model.get();
    const int jnt = run->arm.joints[j];
    m->jnt_limited[jnt] = 1;
    m->jnt_range[2 * jnt] = limit_lo;
    m->jnt_range[2 * jnt + 1] = limit_hi;
    m->opt.disableflags |= mjDSBL_LIMIT;
    auto out = std::make_unique<Limited>();
    out->outcome.result =
        basereact::Run(run->setup, *run->planner, {&out->outcome.stats, &out->outcome.recorder});
    const Recorder& r = out->outcome.recorder;
    for (size_t k = 0; k < r.q.size(); ++k) {
      out->violation_ref =
          std::max({out->violation_ref, limit_lo - r.q_ref[k](j), r.q_ref[k](j) - limit_hi});
      out->violation = std::max({out->violation, limit_lo - r.q[k](j), r.q[k](j) - limit_hi});
    }
    for (const auto& [key, value] : run->planner->Info()) {
      if (key == "limited_joints") out->limited_joints = value;
    }
    return out;
  };
  auto limited = run_limited(1e6);
  auto ignored = run_limited(0);
  std::cout << "example1 joint 2: free swing " << swing << " rad, range cuts it in half; violation "
            << "planned " << limited->violation_ref << " rad, measured " << limited->violation
            << " rad (limit_weight 0: " << ignored->violation_ref << ", " << ignored->violation
            << ")\n";
  ASSERT_TRUE(limited->outcome.result.ok) << limited->outcome.result.reason;
  EXPECT_EQ(limited->limited_joints, "[2]");
  EXPECT_LT(limited->violation_ref, 0.02 * swing);
  EXPECT_LT(limited->violation, 0.02 * swing);
  EXPECT_LT(limited->outcome.stats.max_path_err(), 1e-3);
  EXPECT_GT(ignored->violation_ref, 0.3 * swing);
}

// The log carries the planner's diagnostics; the summary its settings.
TEST(LocalSettingsTest, DiagnosticColumnsAndInfo) {
  auto run = PrepareRun(LoadScenario("example1", {"planner=local"}));
  run->planner->Reset(run->setup.planner);
  std::vector<std::string> names = run->planner->DiagnosticNames();
  EXPECT_EQ(names,
            std::vector<std::string>({"nlopt_status", "evals", "opt_cost", "redundant_joint"}));
  std::vector<std::string> columns = LogColumns(run->arm, names);
  EXPECT_NE(std::find(columns.begin(), columns.end(), "nlopt_status"), columns.end());
  std::map<std::string, std::string> info;
  for (const auto& [key, value] : run->planner->Info()) info[key] = value;
  EXPECT_EQ(info["algorithm"], "LD_LBFGS");
  EXPECT_EQ(info["shape_functions"], "3");
  EXPECT_EQ(info["cost"], "end");
  EXPECT_EQ(info["continuity"], "velocity");
  EXPECT_EQ(info["first_column"], "measured");
}

}  // namespace
}  // namespace basereact
