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
#include <vector>

#include "core/interrupt.h"
#include "io/run_log.h"
#include "io/run_output.h"
#include "io/scenario.h"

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

// Per-sample trace of a run: G, and which samples end a paper planner step.
class Trace : public RunObserver {
 public:
  void OnSample(const Sample& s) override {
    t.push_back(s.t);
    cost.push_back(s.cost);
    step_end.push_back(s.step_end > 0);
  }
  std::vector<double> t, cost;
  std::vector<bool> step_end;
};

struct Result {
  bool ok = false;
  std::string reason;
  double peak_force = 0, peak_moment = 0, cost_integral = 0, cost_step_sum = 0;
  double peak_cost = 0, peak_step_cost = 0;  // continuous and at step ends
  double t_peak_first = 0, t_peak_second = 0;  // argmax G in each half of the maneuver
  double maneuver = 0, c = 0, final_joint_speed = 0, max_path_err = 0, final_path_err = 0;
  double final_ori_err = 0;
  nlohmann::json planner_info;
};

Result RunOne(const std::string& example, const Strategy& strategy, const std::string& base,
              const std::vector<std::string>& extra, const fs::path& dir) {
  std::vector<std::string> overrides = {"planner=" + strategy.planner, "base=" + base};
  overrides.insert(overrides.end(), strategy.overrides.begin(), strategy.overrides.end());
  overrides.insert(overrides.end(), extra.begin(), extra.end());
  Scenario s = LoadScenario(example, overrides);
  Trace trace;
  RunOutcome o = RunScenario(s, dir, {&trace});
  ThrowIfStopped();
  const nlohmann::json& j = o.summary;
  Result r;
  r.ok = o.ok;
  r.reason = o.reason;
  r.peak_force = j["peak_force"];
  r.peak_moment = j["peak_moment"];
  r.cost_integral = j["cost_integral"];
  r.cost_step_sum = j["cost_step_sum"];
  r.maneuver = j["maneuver_time"];
  r.c = j["path_c"];
  r.final_joint_speed = j["final_joint_speed"];
  r.max_path_err = j["max_path_err"];
  r.final_path_err = j["final_path_err"];
  r.final_ori_err = j["final_ori_err"];
  r.planner_info = j["planner_info"];
  double best1 = -1, best2 = -1;
  for (size_t i = 0; i < trace.t.size(); ++i) {
    r.peak_cost = std::max(r.peak_cost, trace.cost[i]);
    if (trace.step_end[i]) r.peak_step_cost = std::max(r.peak_step_cost, trace.cost[i]);
    bool first = trace.t[i] < 0.5 * r.maneuver;
    double& best = first ? best1 : best2;
    if (trace.t[i] <= r.maneuver && trace.cost[i] > best) {
      best = trace.cost[i];
      (first ? r.t_peak_first : r.t_peak_second) = trace.t[i];
    }
  }
  std::cout << o.line << std::endl;
  return r;
}

// "rns(λ=0)" -> "rns-pure": directory names for the strategies.
std::string Slug(const std::string& label) {
  if (label == "rns(λ=0)") return "rns-pure";
  std::string out;
  for (char c : label) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
  return out;
}

std::string Num(double x) { return fmt::format("{:.4g}", x); }

std::string Cell(const Result& r, double value) { return r.ok ? Num(value) : "failed"; }

}  // namespace

int Reproduce(const ReproduceOptions& options) {
  const fs::path out(options.out);
  fs::create_directories(out / "runs");
  const std::vector<std::string> bases = {"mounted", "floating"};
  std::map<std::string, Result> results;  // key: example/base/label
  auto key = [](const std::string& e, const std::string& b, const std::string& l) {
    return e + "/" + b + "/" + l;
  };
  bool all_ok = true;
  std::string csv =
      "example,base,strategy,status,peak_force,peak_moment,cost_integral,cost_step_sum,peak_cost,"
      "peak_step_cost,final_joint_speed,max_path_err\n";
  auto record = [&](const std::string& e, const std::string& b, const std::string& l,
                    const Result& r) {
    all_ok = all_ok && r.ok;
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", e, b, l, r.ok ? "ok" : "failed",
                       r.peak_force, r.peak_moment, r.cost_integral, r.cost_step_sum, r.peak_cost,
                       r.peak_step_cost, r.final_joint_speed, r.max_path_err);
  };

  // 1. every example, base and strategy
  for (int k = 1; k <= 6; ++k) {
    std::string e = "example" + std::to_string(k);
    for (const std::string& b : bases) {
      for (const Strategy& st : Strategies()) {
        fs::path dir = out / "runs" / fmt::format("{}-{}-{}", e, b, Slug(st.label));
        Result r = RunOne(e, st, b, options.sets, dir);
        results[key(e, b, st.label)] = r;
        record(e, b, st.label, r);
      }
    }
  }

  std::string md = "# Section V reproduction (measured by basereact)\n\n";
  md += "Command: `basereact reproduce --out " + options.out + "`";
  for (const std::string& s : options.sets) md += " --set " + s;
  md += ". 1 ms RK4, 20 planner steps, W_F = W_M = 1 unless overridden.\n\n";

  // table per base
  for (const std::string& b : bases) {
    md += "## " + b + " base\n\n";
    md += "| example | strategy | peak \\|F\\| (N) | peak \\|M\\| (N m) | ∫G dt | step-sum G | "
          "unoptimized/this (∫G) | pseudoinverse/this (∫G) | final \\|q̇\\| (rad/s) | max path err (m) |\n";
    md += "|---|---|---|---|---|---|---|---|---|---|\n";
    for (int k = 1; k <= 6; ++k) {
      std::string e = "example" + std::to_string(k);
      const Result& un = results[key(e, b, "unoptimized")];
      const Result& pi = results[key(e, b, "pseudoinverse")];
      for (const Strategy& st : Strategies()) {
        const Result& r = results[key(e, b, st.label)];
        md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", k, st.label,
                          Cell(r, r.peak_force), Cell(r, r.peak_moment), Cell(r, r.cost_integral),
                          Cell(r, r.cost_step_sum), Cell(r, un.cost_integral / r.cost_integral),
                          Cell(r, pi.cost_integral / r.cost_integral), Cell(r, r.final_joint_speed),
                          Cell(r, r.max_path_err));
      }
    }
    md += "\n";
  }

  // global against the local planners
  md += "## Global optimization against the local planners\n\n∫G dt per example and base "
        "(measured); *best local* is the lowest of `local`, `local+rest`, `rns` and `horizon`; "
        "*predicted* is the ∫G `global`'s search minimized (its rollout at T/120); then each "
        "search's rollouts, NLopt objective calls and wall time (the one planning call, warm "
        "start included; *budget* when it stopped at max_evals), and the free path's end pose "
        "error at the last tick (position, orientation).\n\n"
        "| example | base | local | local+rest | rns | horizon | global | predicted | best "
        "local/global | global(free path) | best local/free path | global: evals / calls / s | "
        "free path: evals / calls / s | free path: final err (m, rad) |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (int k = 1; k <= 6; ++k) {
    std::string e = "example" + std::to_string(k);
    for (const std::string& b : bases) {
      auto r = [&](const char* label) -> const Result& { return results[key(e, b, label)]; };
      double best = std::numeric_limits<double>::infinity();
      for (const char* label : {"local", "local+rest", "rns", "horizon"}) {
        if (r(label).ok) best = std::min(best, r(label).cost_integral);
      }
      const Result& g = r("global");
      const Result& f = r("global(free path)");
      auto info = [&](const Result& x, const char* field) {
        return x.ok && x.planner_info.contains(field) ? x.planner_info[field].get<std::string>()
                                                      : std::string("-");
      };
      auto search = [&](const Result& x) {
        if (!x.ok) return std::string("-");
        return fmt::format("{} / {} / {:.2f}{}", info(x, "evals"), info(x, "iterations"),
                           std::stod(info(x, "search_s")),
                           info(x, "converged") == "true" ? "" : " (budget)");
      };
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
                        k, b, Cell(r("local"), r("local").cost_integral),
                        Cell(r("local+rest"), r("local+rest").cost_integral),
                        Cell(r("rns"), r("rns").cost_integral),
                        Cell(r("horizon"), r("horizon").cost_integral),
                        Cell(g, g.cost_integral),
                        g.ok ? Num(std::stod(info(g, "predicted_cost"))) : "-",
                        Cell(g, best / g.cost_integral),
                        Cell(f, f.cost_integral), Cell(f, best / f.cost_integral), search(g),
                        search(f),
                        f.ok ? fmt::format("{:.2g}, {:.2g}", f.final_path_err, f.final_ori_err) : "-");
    }
  }
  md += "\n";

  // (a) non-optimal vs optimized
  md += "## Claims\n\n(a) *non-optimal cost at least ~10x example 2's and ~100x example 3's* "
        "(unoptimized / optimized, mounted):\n\n| strategy | ex 2 ∫G ratio | ex 2 step-sum ratio | "
        "ex 3 ∫G ratio | ex 3 step-sum ratio |\n|---|---|---|---|---|\n";
  for (const Strategy& st : Strategies()) {
    if (st.label == "unoptimized") continue;
    auto ratio = [&](int k, bool steps) {
      const Result& u = results[key("example" + std::to_string(k), "mounted", "unoptimized")];
      const Result& r = results[key("example" + std::to_string(k), "mounted", st.label)];
      if (!r.ok) return std::string("failed");
      return Num(steps ? u.cost_step_sum / r.cost_step_sum : u.cost_integral / r.cost_integral);
    };
    md += fmt::format("| {} | {} | {} | {} | {} |\n", st.label, ratio(2, false), ratio(2, true),
                      ratio(3, false), ratio(3, true));
  }

  // (b) more redundancy
  md += "\n(b) *more redundancy lowers reactions* (∫G, mounted; holds when the second number is "
        "smaller):\n\n| strategy | ex 2 → ex 3 | ex 4 → ex 5 |\n|---|---|---|\n";
  for (const Strategy& st : Strategies()) {
    auto pair = [&](int a, int b2) {
      const Result& ra = results[key("example" + std::to_string(a), "mounted", st.label)];
      const Result& rb = results[key("example" + std::to_string(b2), "mounted", st.label)];
      if (!ra.ok || !rb.ok) return std::string("failed");
      return fmt::format("{} → {} ({})", Num(ra.cost_integral), Num(rb.cost_integral),
                         rb.cost_integral < ra.cost_integral ? "holds" : "does not hold");
    };
    md += fmt::format("| {} | {} | {} |\n", st.label, pair(2, 3), pair(4, 5));
  }

  // (c) cost peaks vs acceleration peaks
  md += "\n(c) *cost peaks coincide with end-effector acceleration peaks*: the cycloid's peak "
        "accelerations are at t1 = k(ρ - c sin ρ), ρ = acos c, and T - t1; times of the largest G "
        "in each half of the maneuver (mounted):\n\n| example | strategy | t1 (s) | argmax G, first "
        "half | T - t1 | argmax G, second half |\n|---|---|---|---|---|---|\n";
  for (int k = 1; k <= 6; ++k) {
    std::string e = "example" + std::to_string(k);
    for (const char* label : {"unoptimized", "local"}) {
      const Result& r = results[key(e, "mounted", label)];
      if (!r.ok) continue;
      double kk = r.maneuver / (2 * M_PI), rho = std::acos(r.c);
      double t1 = kk * (rho - r.c * std::sin(rho));
      md += fmt::format("| {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.3f} |\n", k, label, t1,
                        r.t_peak_first, r.maneuver - t1, r.t_peak_second);
    }
  }

  // (d) initial configurations of example 1
  const std::vector<std::string> configs = {"[108, -72.1, -38.1]", "[85.1, -24.2, -82.1]",
                                            "[62.2, 21.7, -106.1]", "[33.5, 75.9, -109.1]"};
  md += "\n(d) *the benefit depends on the initial configuration* (example 1, mounted, Fig. 4's "
        "configurations):\n\n| q0 (deg) | unoptimized ∫G | local ∫G | local+rest ∫G | rns ∫G | "
        "horizon ∫G | unoptimized/local+rest | unoptimized/horizon |\n|---|---|---|---|---|---|---|---|\n";
  for (size_t c = 0; c < configs.size(); ++c) {
    std::map<std::string, Result> rc;
    for (const Strategy& st : Strategies()) {
      if (st.label != "unoptimized" && st.label != "local" && st.label != "local+rest" &&
          st.label != "rns" && st.label != "horizon") {
        continue;
      }
      std::vector<std::string> extra = options.sets;
      extra.push_back("initial.q_deg=" + configs[c]);
      Result r = RunOne("example1", st, "mounted", extra,
                        out / "runs" / fmt::format("example1-config{}-{}", c + 1, st.planner));
      rc[st.label] = r;
      record("example1-config" + std::to_string(c + 1), "mounted", st.label, r);
    }
    md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", configs[c],
                      Cell(rc["unoptimized"], rc["unoptimized"].cost_integral),
                      Cell(rc["local"], rc["local"].cost_integral),
                      Cell(rc["local+rest"], rc["local+rest"].cost_integral),
                      Cell(rc["rns"], rc["rns"].cost_integral),
                      Cell(rc["horizon"], rc["horizon"].cost_integral),
                      Cell(rc["local+rest"],
                           rc["unoptimized"].cost_integral / rc["local+rest"].cost_integral),
                      Cell(rc["horizon"],
                           rc["unoptimized"].cost_integral / rc["horizon"].cost_integral));
  }

  // (e) number of planner steps
  md += "\n(e) *more time steps smooth and slightly reduce the peaks* (mounted):\n\n"
        "| example | strategy | steps | peak G | peak \\|F\\| | peak \\|M\\| | ∫G dt | mean G at step ends |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const Strategy* st : {&Strategies()[2], &Strategies()[3]}) {  // local, local+rest
    for (int k : {1, 3}) {
      for (int steps : {10, 20, 40, 80}) {
        std::vector<std::string> extra = options.sets;
        extra.push_back("plan.steps=" + std::to_string(steps));
        std::string e = "example" + std::to_string(k);
        Result r = RunOne(e, *st, "mounted", extra,
                          out / "runs" / fmt::format("{}-steps{}-{}", e, steps, Slug(st->label)));
        record(e + "-steps" + std::to_string(steps), "mounted", st->label, r);
        md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", k, st->label, steps,
                          Cell(r, r.peak_cost), Cell(r, r.peak_force), Cell(r, r.peak_moment),
                          Cell(r, r.cost_integral), Cell(r, r.cost_step_sum / steps));
      }
    }
  }

  // (f) continuous vs step-end peaks
  md += "\n(f) *reactions plotted only at step ends*: peak G over every 1 ms tick vs peak G at "
        "the step ends (mounted):\n\n| example | strategy | peak G (continuous) | peak G (step ends) "
        "| ratio |\n|---|---|---|---|---|\n";
  for (int k = 1; k <= 6; ++k) {
    for (const char* label : {"unoptimized", "local", "local+rest", "horizon", "global"}) {
      const Result& r = results[key("example" + std::to_string(k), "mounted", label)];
      md += fmt::format("| {} | {} | {} | {} | {} |\n", k, label, Cell(r, r.peak_cost),
                        Cell(r, r.peak_step_cost), Cell(r, r.peak_cost / r.peak_step_cost));
    }
  }

  WriteFileAtomically(out / "report.md", md);
  WriteFileAtomically(out / "results.csv", csv);
  std::cout << "\n" << md << "\nreport: " << (out / "report.md").string() << "\n";
  return all_ok ? 0 : 1;
}

}  // namespace basereact
