// basereact command line: run scenarios, bench them head to head, draw and plot runs, list what
// exists.
//
// Exit status: 0 success; 2 bad input (unknown scenario/planner/key, malformed MJCF or scenario);
// 1 a run that started and failed (its partial log and a summary with the reason are kept).
#include <algorithm>
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "app/bench.h"
#include "app/reproduce.h"
#include "io/results.h"
#include "app/visuals.h"
#include "core/errors.h"
#include "core/interrupt.h"
#include "io/params.h"
#include "core/model.h"
#include "io/run_log.h"
#include "io/run_output.h"
#include "io/scenario.h"
#include "planners/planners.h"

namespace {

namespace fs = std::filesystem;
using namespace basereact;

int List() {
  std::cout << "scenarios:\n";
  for (const std::string& name : BuiltinScenarios()) {
    Scenario s = LoadScenario(name);
    std::cout << fmt::format("  {:<12} {}\n", name, s.description);
  }
  std::cout << "planners:\n";
  for (const PlannerEntry& e : PlannerList()) {
    std::cout << fmt::format("  {:<14} {}\n", e.name, e.summary);
  }
  std::cout << "bases:\n"
            << "  mounted        base welded to the station; reaction = wrench on the station\n"
            << "  floating       free-floating base (free joint); reaction = wrench on the base\n";
  return 0;
}

// `list --settings [NAME]`: every setting of every strategy (or of NAME), from the declarations.
int ListSettings(const std::string& name, bool markdown) {
  if (markdown && name.empty()) {
    std::cout << SettingsDocument();
    return 0;
  }
  std::vector<const PlannerEntry*> entries;
  if (!name.empty()) {
    entries.push_back(&FindPlanner(name));
  } else {
    for (const PlannerEntry& e : PlannerList()) entries.push_back(&e);
  }
  for (const PlannerEntry* e : entries) {
    if (markdown) {
      std::cout << "## " << e->name << "\n\n" << SettingsTable(e->settings(), true);
    } else {
      std::cout << "[planners." << e->name << "]\n" << SettingsTable(e->settings(), false) << "\n";
    }
  }
  return 0;
}


struct CompareArgs {
  std::string scenarios = "example1,example2,example3,example4,example5,example6";
  std::string planners = "unoptimized,pseudoinverse";
  std::string bases = "mounted,floating";
  std::string out = "runs/compare";
  std::vector<std::string> sets;
};


// Runs every scenario x planner x base into OUT/<scenario>-<planner>-<base>/ and writes
// OUT/table.md and OUT/table.csv with the headline numbers of each run.
int Compare(const CompareArgs& args) {
  std::vector<std::string> scenarios = SplitList(args.scenarios), planners = SplitList(args.planners),
                           bases = SplitList(args.bases);
  // validate everything before running anything
  for (const std::string& p : planners) FindPlanner(p);
  for (const std::string& s : scenarios) ResolveScenario(s);
  fs::create_directories(args.out);
  std::string md =
      "| scenario | base | planner | status | peak F (N) | peak M (N m) | int G dt | step-sum G | "
      "max path err (m) | added mass, device effort | wall (s) |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::string csv =
      "scenario,base,planner,status,peak_force,peak_moment,rms_force,rms_moment,cost_integral,"
      "cost_step_sum,max_path_err,max_ori_err,maneuver_time,added_mass,wheel_momentum,stroke,"
      "thruster_impulse,arm2_peak_speed,saturated_ticks,wall_s\n";
  bool all_ok = true;
  for (const std::string& scenario : scenarios) {
    for (const std::string& base : bases) {
      for (const std::string& planner : planners) {
        std::vector<std::string> overrides = {"planner=" + planner, "base=" + base};
        overrides.insert(overrides.end(), args.sets.begin(), args.sets.end());
        Scenario s = LoadScenario(scenario, overrides);
        RunOutcome o = RunScenario(s, fs::path(args.out) / fmt::format("{}-{}-{}", s.name, planner, base));
        ThrowIfStopped();
        std::cout << o.line << std::endl;
        const nlohmann::json& j = o.summary;
        all_ok = all_ok && o.ok;
        Effort e = DeviceEffort(j);
        md += fmt::format("| {} | {} | {} | {} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.2g} | {} | {:.2f} |\n",
                          s.name, base, planner, o.ok ? "ok" : "failed", j["peak_force"].get<double>(),
                          j["peak_moment"].get<double>(), j["cost_integral"].get<double>(),
                          j["cost_step_sum"].get<double>(), j["max_path_err"].get<double>(), e.text,
                          j["wall_s"].get<double>());
        csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", s.name,
                           base, planner, o.ok ? "ok" : "failed", j["peak_force"].get<double>(),
                           j["peak_moment"].get<double>(), j["rms_force"].get<double>(),
                           j["rms_moment"].get<double>(), j["cost_integral"].get<double>(),
                           j["cost_step_sum"].get<double>(), j["max_path_err"].get<double>(),
                           j["max_ori_err"].get<double>(), j["maneuver_time"].get<double>(),
                           e.added_mass, e.wheel_momentum, e.stroke, e.impulse, e.arm2_speed,
                           e.saturated_ticks, j["wall_s"].get<double>());
      }
    }
  }
  WriteFileAtomically(fs::path(args.out) / "table.md", md);
  WriteFileAtomically(fs::path(args.out) / "table.csv", csv);
  std::cout << md << "tables: " << (fs::path(args.out) / "table.md").string() << ", table.csv\n";
  return all_ok ? 0 : 1;
}

struct RunArgs {
  std::string scenario, planner, base, out;
  std::vector<std::string> sets;
  bool quiet = false;
  VisualArgs visuals;
};

int RunCommand(const RunArgs& args) {
  std::vector<std::string> overrides;
  if (!args.planner.empty()) overrides.push_back("planner=" + args.planner);
  if (!args.base.empty()) overrides.push_back("base=" + args.base);
  overrides.insert(overrides.end(), args.sets.begin(), args.sets.end());
  ValidateVisualArgs(args.visuals);
  VisualArgs visuals = args.visuals;
  visuals.quiet = args.quiet;
  Scenario scenario = LoadScenario(args.scenario, overrides);
  fs::path out = args.out.empty()
                     ? fs::path("runs") / fmt::format("{}-{}-{}", scenario.name, scenario.planner,
                                                      scenario.base)
                     : fs::path(args.out);
  CheckCamera(args.visuals, scenario.model);
  std::unique_ptr<FrameRecorder> frames = MakeFrameObserver(args.visuals, out);
  std::vector<RunObserver*> observers;
  if (frames) observers.push_back(frames.get());
  RunOutcome outcome = RunScenario(scenario, out, observers);
  if (!args.quiet) std::cout << outcome.line << "\n";
  if (outcome.interrupted) {
    std::cerr << "basereact: " << outcome.reason << "; the outputs in " << out.string()
              << " are complete up to there\n";
    return InterruptedExitStatus(outcome.interrupted);
  }
  if (!outcome.ok) {
    std::cerr << "basereact: run failed: " << outcome.reason << "\n";
    return 1;
  }
  if (frames && !frames->error().empty()) {
    std::cerr << "basereact: writing frames failed: " << frames->error() << "\n";
    return 1;
  }
  WriteVisuals(visuals, out, /*frames_rendered=*/true);
  return 0;
}

struct RenderArgs {
  std::string dir;
  VisualArgs visuals;
};

int RenderCommand(const RenderArgs& args) {
  ValidateVisualArgs(args.visuals);
  if (!args.visuals.frames && !args.visuals.timelapse && !args.visuals.plots) {
    throw InputError("render: nothing to do; give --timelapse, --frames and/or --plots");
  }
  CheckCamera(args.visuals, fs::path(args.dir) / "model.xml");
  WriteVisuals(args.visuals, args.dir, /*frames_rendered=*/false);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"basereact: base reactions of space robots, measured in MuJoCo"};
  app.require_subcommand(1);

  RunArgs args;
  CLI::App* run = app.add_subcommand("run", "run one scenario and write DIR/{log.csv,summary.json,model.xml,scenario.toml}");
  run->add_option("scenario", args.scenario, "scenario file, or a built-in name (example1 ... example6)")
      ->required();
  run->add_option("--planner", args.planner, "planner name (see `basereact list`)");
  run->add_option("--base", args.base, "mounted | floating");
  run->add_option("--out", args.out, "output directory (default runs/<scenario>-<planner>-<base>)");
  run->add_option("--set", args.sets, "override a scenario key, e.g. --set plan.steps=40 (repeatable)")
      ->allow_extra_args(false);
  run->add_flag("--quiet", args.quiet, "print nothing on success");
  AddVisualOptions(run, &args.visuals);

  RenderArgs render_args;
  CLI::App* render = app.add_subcommand(
      "render", "draw a finished run from its directory: --timelapse, --frames (and video), --plots");
  render->add_option("dir", render_args.dir, "run directory (model.xml, log.csv, summary.json)")->required();
  AddVisualOptions(render, &render_args.visuals);

  PlotArgs plot_args;
  CLI::App* plot = app.add_subcommand(
      "plot", "figures of one or more runs overlaid: cost, base reaction, end-effector acceleration vs time");
  plot->add_option("runs", plot_args.runs, "run directories")->required();
  plot->add_option("--out", plot_args.out, "output directory (default: FIRST_RUN/plots)");
  plot->add_option("--labels", plot_args.labels, "legend labels, one per run")->delimiter(',');
  plot->add_option("--formats", plot_args.formats, "png, svg, pdf (comma-separated)")->capture_default_str();
  plot->add_option("--size", plot_args.size, "figure size WxH (pixels)")->capture_default_str();
  plot->add_option("--title", plot_args.title, "title prefix");
  plot->add_flag("--log-cost", plot_args.log_cost, "cost figure on a logarithmic axis");
  CLI::App* list = app.add_subcommand("list", "list built-in scenarios, planners and bases");
  std::string settings_of;
  bool settings_markdown = false;
  CLI::Option* list_settings =
      list->add_option("--settings", settings_of,
                       "list every planner's and compensator's settings (or NAME's): default, "
                       "range, unit, doc")
          ->expected(0, 1);
  list->add_flag("--markdown", settings_markdown,
                 "with --settings: markdown tables (docs/settings.md is this output)");

  CompareArgs cmp;
  CLI::App* compare = app.add_subcommand(
      "compare", "run scenarios x planners x bases head to head; write OUT/table.{md,csv}");
  compare->add_option("--scenarios", cmp.scenarios, "comma-separated scenarios")->capture_default_str();
  compare->add_option("--planners", cmp.planners, "comma-separated planners")->capture_default_str();
  compare->add_option("--bases", cmp.bases, "comma-separated bases")->capture_default_str();
  compare->add_option("--out", cmp.out, "output directory")->capture_default_str();
  compare->add_option("--set", cmp.sets, "override a key in every scenario (repeatable)")
      ->allow_extra_args(false);

  BenchArgs bench_args;
  CLI::App* bench = app.add_subcommand(
      "bench", "the head-to-head benchmark: scenarios x sweep points x bases x planners in parallel; "
               "writes OUT/results.{csv,md,json}, OUT/figures/");
  bench->add_option("scenarios", bench_args.scenarios, "scenarios (default: every built-in one)");
  bench->add_option("--planners", bench_args.planners, "comma-separated planners (default: all)");
  bench->add_option("--bases", bench_args.bases, "comma-separated bases")->capture_default_str();
  bench->add_option("--out", bench_args.out, "output directory")->capture_default_str();
  bench->add_option("--jobs,-j", bench_args.jobs, "runs at a time (default: the number of cores)");
  bench->add_option("--shard", bench_args.shard, "run only part I of N of the list (1 <= I <= N)");
  bench->add_option("--sweep", bench_args.sweeps, "sweep a key: KEY=[v1, v2, ...] (TOML array; repeatable: a grid)")
      ->allow_extra_args(false);
  bench->add_option("--set", bench_args.sets, "override a key in every run (repeatable)")
      ->allow_extra_args(false);
  bench->add_flag("!--no-figures", bench_args.figures, "skip the plots and time-lapses");
  bench->add_flag("--resume", bench_args.resume,
                  "reuse the runs an earlier, interrupted bench into --out finished");
  bench->add_option("--timeout", bench_args.timeout, "wall seconds a run may take before it is killed (0: no limit)")
      ->capture_default_str();
  bench->add_option("--merge", bench_args.merge, "merge these shard directories into --out")->expected(1, -1);

  ReproduceOptions rep;
  CLI::App* reproduce = app.add_subcommand(
      "reproduce", "the paper's Section V: every example, base and strategy, claims (a)-(f); writes OUT/report.md");
  reproduce->add_option("--out", rep.out, "output directory")->capture_default_str();
  reproduce->add_option("--set", rep.sets, "override a key in every run (repeatable)")
      ->allow_extra_args(false);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  // SIGINT / SIGTERM end runs cleanly (interrupt.h)
  InstallStopHandlers();
  try {
    if (list->parsed() && list_settings->count()) {
      return ListSettings(settings_of, settings_markdown);
    }
    if (list->parsed()) return List();
    if (compare->parsed()) return Compare(cmp);
    if (bench->parsed()) return Bench(bench_args);
    if (reproduce->parsed()) return Reproduce(rep);
    if (render->parsed()) return RenderCommand(render_args);
    if (plot->parsed()) return PlotCommand(plot_args);
    return RunCommand(args);
  } catch (const Interrupted& e) {
    std::cerr << "basereact: " << e.what() << "\n";
    return InterruptedExitStatus(e.signal);
  } catch (const InputError& e) {
    std::cerr << "basereact: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "basereact: error: " << e.what() << "\n";
    return 1;
  }
}
