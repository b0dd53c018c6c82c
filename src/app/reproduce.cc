#include "app/reproduce.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "app/report.h"
#include "app/run_matrix.h"
#include "io/results.h"
#include "io/scenario.h"
#include "sys/errors.h"
#include "sys/files.h"
#include "sys/interrupt.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

// A strategy: a planner with overrides, under a label.
struct Strategy {
  std::string label, planner;
  std::vector<std::string> overrides;
};

const std::vector<Strategy>& Strategies() {
  static const std::vector<Strategy> list = {
      {"unoptimized", "unoptimized", {}},
      {"pseudoinverse", "pseudoinverse", {}},
      {"local", "local", {}},
      {"local+rest", "local", {"planners.local.rest_weight=100"}},
      {"rns(λ=0)", "rns", {"planners.rns.damping=0"}},
      {"rns", "rns", {}},
      {"horizon", "horizon", {}},
      {"global", "global", {}},
      {"global(free path)", "global", {"planners.global.mode=\"free_path\""}},
  };
  return list;
}

const std::vector<std::string> kBases = {"mounted", "floating"};

// Fig. 4's initial configurations of example 1 (claim d), and the planner steps of claim (e).
const std::vector<std::string> kConfigs = {"[108, -72.1, -38.1]", "[85.1, -24.2, -82.1]",
                                           "[62.2, 21.7, -106.1]", "[33.5, 75.9, -109.1]"};
const std::vector<int> kSteps = {10, 20, 40, 80};

bool InConfigStudy(const std::string& label) {
  return label == "unoptimized" || label == "local" || label == "local+rest" || label == "rns" ||
         label == "horizon";
}

// "rns(λ=0)" -> "rns-pure": directory names for the strategies.
std::string Slug(const std::string& label) {
  if (label == "rns(λ=0)") return "rns-pure";
  std::string out;
  for (char c : label) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
  return out;
}

std::string Key(const std::string& group, const std::string& base, const std::string& label) {
  return group + "/" + base + "/" + label;
}

// The run list and, per run, its key "group/base/label" (group: exampleK, example1-configC,
// exampleK-stepsN).
struct RunList {
  std::vector<RunSpec> runs;
  std::vector<std::string> keys;

  void Add(const std::string& example, const std::string& group, const Strategy& st,
           const std::string& base, const std::vector<std::string>& sets,
           const std::string& assignment, const std::string& name) {
    RunSpec r;
    r.id = static_cast<int>(runs.size());
    r.name = name;
    r.scenario = example;
    r.file = fs::absolute(ResolveScenario(example)).lexically_normal().string();
    r.sweep = assignment;
    r.planner = st.planner;
    r.strategy = st.label;
    r.base = base;
    r.overrides = st.overrides;
    r.overrides.insert(r.overrides.end(), sets.begin(), sets.end());
    if (!assignment.empty()) r.overrides.push_back(assignment);
    runs.push_back(r);
    keys.push_back(Key(group, base, st.label));
  }
};

// Every example, base and strategy; example 1's configurations (d); planner steps (e).
RunList ReproduceRuns(const std::vector<std::string>& sets) {
  RunList list;
  for (int k = 1; k <= 6; ++k) {
    const std::string e = "example" + std::to_string(k);
    for (const std::string& b : kBases) {
      for (const Strategy& st : Strategies()) {
        list.Add(e, e, st, b, sets, "", fmt::format("{}-{}-{}", e, b, Slug(st.label)));
      }
    }
  }
  for (size_t c = 0; c < kConfigs.size(); ++c) {
    for (const Strategy& st : Strategies()) {
      if (!InConfigStudy(st.label)) continue;
      const std::string group = fmt::format("example1-config{}", c + 1);
      list.Add("example1", group, st, "mounted", sets, "initial.q_deg=" + kConfigs[c],
               fmt::format("{}-{}", group, Slug(st.label)));
    }
  }
  for (const Strategy* st : {&Strategies()[2], &Strategies()[3]}) {  // local, local+rest
    for (int k : {1, 3}) {
      for (int steps : kSteps) {
        const std::string e = "example" + std::to_string(k);
        const std::string group = fmt::format("{}-steps{}", e, steps);
        list.Add(e, group, *st, "mounted", sets, "plan.steps=" + std::to_string(steps),
                 fmt::format("{}-{}", group, Slug(st->label)));
      }
    }
  }
  return list;
}

// The rows by key; a missing run reads as a failed one.
class Results {
 public:
  Results(const RunList& list, const std::vector<ResultRow>& rows) {
    for (size_t i = 0; i < rows.size(); ++i) rows_[list.keys[i]] = rows[i];
  }
  const ResultRow& Get(const std::string& group, const std::string& base,
                       const std::string& label) const {
    auto it = rows_.find(Key(group, base, label));
    return it == rows_.end() ? missing_ : it->second;
  }

 private:
  std::map<std::string, ResultRow> rows_;
  ResultRow missing_;
};

bool Ok(const ResultRow& r) { return r.status == "ok"; }

double V(const ResultRow& r, const char* column) { return r.Value(column).value_or(0); }

std::string Num(double x) { return fmt::format("{:.4g}", x); }

std::string Cell(const ResultRow& r, double value) { return Ok(r) ? Num(value) : "failed"; }

std::string Example(int k) { return "example" + std::to_string(k); }

std::string Header(const ReproduceOptions& options) {
  std::string md = "# Section V reproduction (measured by basereact)\n\n";
  md += "Command: `basereact reproduce --out " + options.out + "`";
  for (const std::string& s : options.sets) md += " --set " + s;
  md += ". 1 ms RK4, 20 planner steps, W_F = W_M = 1 unless overridden.\n\n";
  return md;
}

// Every example and strategy on each base.
std::string BaseTables(const Results& results) {
  std::string md;
  for (const std::string& b : kBases) {
    md += "## " + b + " base\n\n";
    md +=
        "| example | strategy | peak \\|F\\| (N) | peak \\|M\\| (N m) | ∫G dt | step-sum G | "
        "unoptimized/this (∫G) | pseudoinverse/this (∫G) | final \\|q̇\\| (rad/s) | max path err "
        "(m) |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|\n";
    for (int k = 1; k <= 6; ++k) {
      const ResultRow& un = results.Get(Example(k), b, "unoptimized");
      const ResultRow& pi = results.Get(Example(k), b, "pseudoinverse");
      for (const Strategy& st : Strategies()) {
        const ResultRow& r = results.Get(Example(k), b, st.label);
        const double g = V(r, "cost_integral");
        md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", k, st.label,
                          Cell(r, V(r, "peak_force")), Cell(r, V(r, "peak_moment")), Cell(r, g),
                          Cell(r, V(r, "cost_step_sum")), Cell(r, V(un, "cost_integral") / g),
                          Cell(r, V(pi, "cost_integral") / g), Cell(r, V(r, "final_joint_speed")),
                          Cell(r, V(r, "max_path_err")));
      }
    }
    md += "\n";
  }
  return md;
}

std::string Info(const ResultRow& r, const char* field) {
  auto it = r.planner_info.find(field);
  return Ok(r) && it != r.planner_info.end() ? it->second : std::string("-");
}

// global's search: rollouts / objective calls / wall time, "(budget)" at max_evals.
std::string Search(const ResultRow& r) {
  if (!Ok(r)) return "-";
  return fmt::format("{} / {} / {:.2f}{}", Info(r, "evals"), Info(r, "iterations"),
                     std::stod(Info(r, "search_s")),
                     Info(r, "converged") == "true" ? "" : " (budget)");
}

std::string GlobalRow(const Results& results, int k, const std::string& b) {
  auto r = [&](const char* label) -> const ResultRow& { return results.Get(Example(k), b, label); };
  double best = std::numeric_limits<double>::infinity();
  for (const char* label : {"local", "local+rest", "rns", "horizon"}) {
    if (Ok(r(label))) best = std::min(best, V(r(label), "cost_integral"));
  }
  const ResultRow& g = r("global");
  const ResultRow& f = r("global(free path)");
  const double gg = V(g, "cost_integral"), fg = V(f, "cost_integral");
  return fmt::format(
      "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", k, b,
      Cell(r("local"), V(r("local"), "cost_integral")),
      Cell(r("local+rest"), V(r("local+rest"), "cost_integral")),
      Cell(r("rns"), V(r("rns"), "cost_integral")),
      Cell(r("horizon"), V(r("horizon"), "cost_integral")), Cell(g, gg),
      Ok(g) ? Num(std::stod(Info(g, "predicted_cost"))) : "-", Cell(g, best / gg), Cell(f, fg),
      Cell(f, best / fg), Search(g), Search(f),
      Ok(f) ? fmt::format("{:.2g}, {:.2g}", V(f, "final_path_err"), V(f, "final_ori_err")) : "-");
}

// global against the local planners
std::string GlobalTable(const Results& results) {
  std::string md =
      "## Global optimization against the local planners\n\n∫G dt per example and base "
      "(measured); *best local* is the lowest of `local`, `local+rest`, `rns` and `horizon`; "
      "*predicted* is the ∫G `global`'s search minimized (its rollout at T/120); then each "
      "search's rollouts, objective calls and wall time (the one planning call, warm "
      "start included; *budget* when it stopped at max_evals), and the free path's end pose "
      "error at the last tick (position, orientation).\n\n"
      "| example | base | local | local+rest | rns | horizon | global | predicted | best "
      "local/global | global(free path) | best local/free path | global: evals / calls / s | "
      "free path: evals / calls / s | free path: final err (m, rad) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (int k = 1; k <= 6; ++k) {
    for (const std::string& b : kBases) md += GlobalRow(results, k, b);
  }
  return md + "\n";
}

// (a) non-optimal vs optimized
std::string ClaimA(const Results& results) {
  std::string md =
      "## Claims\n\n(a) *non-optimal cost at least ~10x example 2's and ~100x example 3's* "
      "(unoptimized / optimized, mounted):\n\n| strategy | ex 2 ∫G ratio | ex 2 step-sum ratio | "
      "ex 3 ∫G ratio | ex 3 step-sum ratio |\n|---|---|---|---|---|\n";
  for (const Strategy& st : Strategies()) {
    if (st.label == "unoptimized") continue;
    auto ratio = [&](int k, bool steps) {
      const ResultRow& u = results.Get(Example(k), "mounted", "unoptimized");
      const ResultRow& r = results.Get(Example(k), "mounted", st.label);
      if (!Ok(r)) return std::string("failed");
      return Num(steps ? V(u, "cost_step_sum") / V(r, "cost_step_sum")
                       : V(u, "cost_integral") / V(r, "cost_integral"));
    };
    md += fmt::format("| {} | {} | {} | {} | {} |\n", st.label, ratio(2, false), ratio(2, true),
                      ratio(3, false), ratio(3, true));
  }
  return md;
}

// (b) more redundancy
std::string ClaimB(const Results& results) {
  std::string md =
      "\n(b) *more redundancy lowers reactions* (∫G, mounted; holds when the second number is "
      "smaller):\n\n| strategy | ex 2 → ex 3 | ex 4 → ex 5 |\n|---|---|---|\n";
  for (const Strategy& st : Strategies()) {
    auto pair = [&](int a, int b) {
      const ResultRow& ra = results.Get(Example(a), "mounted", st.label);
      const ResultRow& rb = results.Get(Example(b), "mounted", st.label);
      if (!Ok(ra) || !Ok(rb)) return std::string("failed");
      const double ga = V(ra, "cost_integral"), gb = V(rb, "cost_integral");
      return fmt::format("{} → {} ({})", Num(ga), Num(gb), gb < ga ? "holds" : "does not hold");
    };
    md += fmt::format("| {} | {} | {} |\n", st.label, pair(2, 3), pair(4, 5));
  }
  return md;
}

// (c) cost peaks vs acceleration peaks
std::string ClaimC(const Results& results) {
  std::string md =
      "\n(c) *cost peaks coincide with end-effector acceleration peaks*: the cycloid's peak "
      "accelerations are at t1 = k(ρ - c sin ρ), ρ = acos c, and T - t1; times of the largest G "
      "in each half of the maneuver (mounted):\n\n| example | strategy | t1 (s) | argmax G, first "
      "half | T - t1 | argmax G, second half |\n|---|---|---|---|---|---|\n";
  for (int k = 1; k <= 6; ++k) {
    for (const char* label : {"unoptimized", "local"}) {
      const ResultRow& r = results.Get(Example(k), "mounted", label);
      if (!Ok(r)) continue;
      const double maneuver = V(r, "maneuver_time"), c = V(r, "path_c");
      const double kk = maneuver / (2 * M_PI), rho = std::acos(c);
      const double t1 = kk * (rho - c * std::sin(rho));
      md += fmt::format("| {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} |\n", k, label, t1,
                        V(r, "t_peak_cost_first_half"), maneuver - t1,
                        V(r, "t_peak_cost_second_half"));
    }
  }
  return md;
}

// (d) initial configurations of example 1
std::string ClaimD(const Results& results) {
  std::string md =
      "\n(d) *the benefit depends on the initial configuration* (example 1, mounted, Fig. 4's "
      "configurations):\n\n| q0 (deg) | unoptimized ∫G | local ∫G | local+rest ∫G | rns ∫G | "
      "horizon ∫G | unoptimized/local+rest | unoptimized/horizon "
      "|\n|---|---|---|---|---|---|---|---|\n";
  for (size_t c = 0; c < kConfigs.size(); ++c) {
    auto g = [&](const char* label) -> const ResultRow& {
      return results.Get(fmt::format("example1-config{}", c + 1), "mounted", label);
    };
    auto cell = [&](const char* label) { return Cell(g(label), V(g(label), "cost_integral")); };
    const double un = V(g("unoptimized"), "cost_integral");
    md +=
        fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", kConfigs[c], cell("unoptimized"),
                    cell("local"), cell("local+rest"), cell("rns"), cell("horizon"),
                    Cell(g("local+rest"), un / V(g("local+rest"), "cost_integral")),
                    Cell(g("horizon"), un / V(g("horizon"), "cost_integral")));
  }
  return md;
}

// (e) number of planner steps
std::string ClaimE(const Results& results) {
  std::string md =
      "\n(e) *more time steps smooth and slightly reduce the peaks* (mounted):\n\n"
      "| example | strategy | steps | peak G | peak \\|F\\| | peak \\|M\\| | ∫G dt | mean G at "
      "step ends |\n"
      "|---|---|---|---|---|---|---|---|\n";
  for (const Strategy* st : {&Strategies()[2], &Strategies()[3]}) {  // local, local+rest
    for (int k : {1, 3}) {
      for (int steps : kSteps) {
        const ResultRow& r =
            results.Get(fmt::format("{}-steps{}", Example(k), steps), "mounted", st->label);
        md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", k, st->label, steps,
                          Cell(r, V(r, "peak_cost")), Cell(r, V(r, "peak_force")),
                          Cell(r, V(r, "peak_moment")), Cell(r, V(r, "cost_integral")),
                          Cell(r, V(r, "cost_step_sum") / steps));
      }
    }
  }
  return md;
}

// (f) continuous vs step-end peaks
std::string ClaimF(const Results& results) {
  std::string md =
      "\n(f) *reactions plotted only at step ends*: peak G over every 1 ms tick vs peak G at "
      "the step ends (mounted):\n\n| example | strategy | peak G (continuous) | peak G (step ends) "
      "| ratio |\n|---|---|---|---|---|\n";
  for (int k = 1; k <= 6; ++k) {
    for (const char* label : {"unoptimized", "local", "local+rest", "horizon", "global"}) {
      const ResultRow& r = results.Get(Example(k), "mounted", label);
      const double peak = V(r, "peak_cost"), step = V(r, "peak_step_cost");
      md += fmt::format("| {} | {} | {} | {} | {} |\n", k, label, Cell(r, peak), Cell(r, step),
                        Cell(r, peak / step));
    }
  }
  return md;
}

std::string Report(const ReproduceOptions& options, const Results& results) {
  return Header(options) + BaseTables(results) + GlobalTable(results) + ClaimA(results) +
         ClaimB(results) + ClaimC(results) + ClaimD(results) + ClaimE(results) + ClaimF(results);
}

}  // namespace

int Reproduce(const ReproduceOptions& options) {
  if (options.jobs < 0) throw InputError("--jobs must be >= 1");
  const int jobs =
      options.jobs > 0 ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  const fs::path out(options.out);

  // 1. the run list, checked before anything runs
  RunList list = ReproduceRuns(options.sets);
  CheckUniqueNames(list.runs);
  for (RunSpec& r : list.runs) CheckRun(&r);
  DirectoryLock lock(out);  // one writer per directory (sys/files.h)
  fs::create_directories(out / "runs");
  std::cout << fmt::format("reproduce: {} runs on {} jobs into {}\n", list.runs.size(), jobs,
                           out.string());

  // 2. the runs, in parallel, as bench runs them
  std::vector<const RunSpec*> runs;
  for (const RunSpec& r : list.runs) runs.push_back(&r);
  const MatrixResult result = ExecuteRuns(runs, out, {jobs, options.timeout, false});
  WriteFileAtomically(out / "results.csv", ResultsCsv(result.rows));
  if (int signal = StopSignal()) {
    std::cout << fmt::format("reproduce: interrupted by {}; no report\n", SignalName(signal));
    return InterruptedExitStatus(signal);
  }

  // 3. the report
  const std::string md = Report(options, Results(list, result.rows));
  WriteFileAtomically(out / "report.md", md);
  std::map<int, fs::path> dirs;
  for (const RunSpec& r : list.runs) dirs[r.id] = out / "runs" / r.name;
  try {
    WriteReport(result.rows, dirs, out,
                {"basereact reproduce",
                 "Every run of the Section V study, per example, base and assignment, ranked by "
                 "the measured cost integral (click a column header to sort); the claims: "
                 "report.md."});
  } catch (const std::exception& e) {  // report.md stands
    std::cerr << "reproduce: report.html failed: " << e.what() << "\n";
  }
  std::cout << "\n"
            << md << "\nreport: " << (out / "report.md").string() << ", "
            << (out / "report.html").string() << "\n";
  const bool all_ok = std::all_of(result.rows.begin(), result.rows.end(), Ok);
  return all_ok ? 0 : 1;
}

}  // namespace basereact
