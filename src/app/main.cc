// basereact command line: run scenarios, bench them head to head, draw and plot runs, list what
// exists.
//
// Exit status: 0 success; 2 bad input (unknown scenario/planner/key, malformed MJCF or scenario);
// 1 a run that started and failed (its partial log and a summary with the reason are kept).
#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <algorithm>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/bench.h"
#include "app/fastest.h"
#include "app/main.h"
#include "app/reproduce.h"
#include "app/run_command.h"
#include "app/visuals.h"
#include "assembly/prepare_run.h"
#include "assembly/run_scenario.h"
#include "compose/robot_model.h"
#include "io/scenario.h"
#include "planners/planners.h"
#include "settings/params.h"
#include "sys/build_info.h"
#include "sys/errors.h"
#include "sys/interrupt.h"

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
  std::cout << "robots (arm = NAME; your own MJCF or URDF: [robot], docs/robot.md):\n";
  for (const std::string& name : ShippedRobots(fs::path(DataDirectory()) / "models")) {
    ModelPtr m = LoadModel(fs::path(DataDirectory()) / "models" / (name + "_mounted.xml"));
    std::cout << fmt::format("  {:<14} {} joints, models/{}_{{mounted,floating}}.xml\n", name,
                             IndexArm(m.get()).n(), name);
  }
  std::cout << "bases:\n"
            << "  mounted        base welded to the station; reaction = wrench on the station\n"
            << "  floating       free-floating base (free joint); reaction = wrench on the base\n"
            << "  station        the mounted arm on a simulated free station (optionally a rack);\n"
            << "                 accelerations at its sites in µg (docs/microgravity.md)\n";
  return 0;
}

// `list --json`: the same lists as `List`, for programs (the report generators read the planner
// list from here, never from a copy): {"scenarios": [{"name", "description"}], "planners":
// [{"name", "summary", "compensated"}], "robots": [{"name", "joints"}], "bases": [names]}.
int ListJson() {
  nlohmann::json out;
  out["scenarios"] = nlohmann::json::array();
  for (const std::string& name : BuiltinScenarios()) {
    out["scenarios"].push_back({{"name", name}, {"description", LoadScenario(name).description}});
  }
  out["planners"] = nlohmann::json::array();
  for (const PlannerEntry& e : PlannerList()) {
    out["planners"].push_back(
        {{"name", e.name}, {"summary", e.summary}, {"compensated", e.compensated()}});
  }
  out["robots"] = nlohmann::json::array();
  for (const std::string& name : ShippedRobots(fs::path(DataDirectory()) / "models")) {
    ModelPtr m = LoadModel(fs::path(DataDirectory()) / "models" / (name + "_mounted.xml"));
    out["robots"].push_back({{"name", name}, {"joints", IndexArm(m.get()).n()}});
  }
  out["bases"] = {"mounted", "floating", "station"};
  std::cout << out.dump(2) << "\n";
  return 0;
}

// `list --settings [NAME]`: every setting of every strategy (or of NAME), from the declarations.
int ListSettings(const std::string& name, bool markdown) {
  if (markdown && name.empty()) {
    std::cout << SettingsDocument();
    return 0;
  }
  if (name == "realism") {
    std::cout << "[realism]\n" << SettingsTable(RealismSettingsInfo(), markdown);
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

// `compare`: a thin front of `bench` (kept for the command lines that use it): the same
// scenarios x bases x planners matrix, its defaults, no figures; writes OUT/results.{csv,md,json}.
struct CompareArgs {
  std::string scenarios = "example1,example2,example3,example4,example5,example6";
  std::string planners = "unoptimized,pseudoinverse";
  std::string bases = "mounted,floating";
  std::string out = "runs/compare";
  std::vector<std::string> sets;
};

int Compare(const CompareArgs& args) {
  BenchArgs bench;
  bench.scenarios = SplitList(args.scenarios);
  if (bench.scenarios.empty()) throw InputError("--scenarios: no scenario given");
  bench.planners = args.planners;
  bench.bases = args.bases;
  bench.out = args.out;
  bench.sets = args.sets;
  bench.figures = false;
  std::cout << "compare: `basereact bench --no-figures` of these runs (results.csv, results.md)\n";
  return Bench(bench);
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

void AddRunCommand(CLI::App* app, RunRequest* args) {
  CLI::App* run = app->add_subcommand(
      "run", "run one scenario and write DIR/{log.csv,summary.json,model.xml,scenario.toml}");
  run->add_option("scenario", args->scenario,
                  "scenario file, or a built-in name (example1 ... example6)")
      ->required();
  run->add_option("--planner", args->planner, "planner name (see `basereact list`)");
  run->add_option("--base", args->base, "mounted | floating");
  run->add_option("--robot", args->robot,
                  "your own arm's MJCF, or URDF (FILE.urdf), for the scenario's [robot] table "
                  "(sets robot.mjcf or robot.urdf; docs/robot.md)");
  run->add_option("--out", args->out,
                  "output directory (default runs/<scenario>-<planner>-<base>)");
  run->add_option("--set", args->sets,
                  "override a scenario key, e.g. --set plan.steps=40 (repeatable)")
      ->allow_extra_args(false);
  run->add_flag("--quiet", args->quiet, "print nothing on success (and no progress)");
  run->add_option("--max-log-mb", args->max_log_mb,
                  "refuse a run whose estimated disk use exceeds this many MB (0: no limit)")
      ->capture_default_str();
  AddVisualOptions(run, &args->visuals);
}

CLI::App* AddRenderCommand(CLI::App* app, RenderArgs* args) {
  CLI::App* render = app->add_subcommand(
      "render",
      "draw a finished run from its directory: --timelapse, --frames (and video), --plots");
  render->add_option("dir", args->dir, "run directory (model.xml, log.csv, summary.json)")
      ->required();
  AddVisualOptions(render, &args->visuals);
  return render;
}

CLI::App* AddPlotCommand(CLI::App* app, PlotArgs* args) {
  CLI::App* plot = app->add_subcommand("plot",
                                       "figures of one or more runs overlaid: cost, base reaction, "
                                       "end-effector acceleration vs time");
  plot->add_option("runs", args->runs, "run directories")->required();
  plot->add_option("--out", args->out, "output directory (default: FIRST_RUN/plots)");
  plot->add_option("--labels", args->labels, "legend labels, one per run")->delimiter(',');
  plot->add_option("--formats", args->formats, "png, svg, pdf (comma-separated)")
      ->capture_default_str();
  plot->add_option("--size", args->size, "figure size WxH (pixels)")->capture_default_str();
  plot->add_option("--title", args->title, "title prefix");
  plot->add_flag("--log-cost", args->log_cost, "cost figure on a logarithmic axis");
  return plot;
}

CLI::App* AddCompareCommand(CLI::App* app, CompareArgs* args) {
  CLI::App* compare = app->add_subcommand(
      "compare",
      "bench's matrix under compare's defaults, no figures (a front of `bench`); "
      "writes OUT/results.{csv,md,json}");
  compare->add_option("--scenarios", args->scenarios, "comma-separated scenarios")
      ->capture_default_str();
  compare->add_option("--planners", args->planners, "comma-separated planners")
      ->capture_default_str();
  compare->add_option("--bases", args->bases, "comma-separated bases")->capture_default_str();
  compare->add_option("--out", args->out, "output directory")->capture_default_str();
  compare->add_option("--set", args->sets, "override a key in every scenario (repeatable)")
      ->allow_extra_args(false);
  return compare;
}

// The search's options, shared by `fastest` and `bench --fastest`.
// (bench has its own --full-logs, which serves both.)
void AddFastestOptions(CLI::App* app, FastestOptions* o, bool full_logs_flag) {
  app->add_option("--limit", o->limit, "iss (the ISS vibratory and transient limits) | peak_ug=X")
      ->capture_default_str();
  app->add_option("--site", o->site, "judge only this accelerometer site (default: every site)");
  app->add_option("--tol", o->tol, "relative width of the final bracket")->capture_default_str();
  app->add_option("--check", o->checks,
                  "after the search, N more probes inside the probed range: is compliance "
                  "monotone in the duration?")
      ->capture_default_str();
  if (full_logs_flag) {
    app->add_flag("--full-logs", o->full_logs, "probes log every tick (default: every 10th)");
  }
  app->add_flag("--keep-logs", o->keep_logs,
                "keep every probe's log.csv (default: the answer's and the last non-compliant's)");
}

CLI::App* AddBenchCommand(CLI::App* app, BenchArgs* args) {
  CLI::App* bench = app->add_subcommand(
      "bench",
      "the head-to-head benchmark: scenarios x sweep points x bases x planners in parallel; "
      "writes OUT/results.{csv,md,json}, OUT/figures/");
  bench->add_option("scenarios", args->scenarios, "scenarios (default: every built-in one)");
  bench->add_option("--planners", args->planners, "comma-separated planners (default: all)");
  bench->add_option("--bases", args->bases, "comma-separated bases")->capture_default_str();
  bench->add_option("--out", args->out, "output directory")->capture_default_str();
  bench->add_option("--jobs,-j", args->jobs, "runs at a time (default: the number of cores)");
  bench->add_option("--shard", args->shard, "run only part I of N of the list (1 <= I <= N)");
  bench
      ->add_option("--sweep", args->sweeps,
                   "sweep a key: KEY=[v1, v2, ...] (TOML array; repeatable: a grid)")
      ->allow_extra_args(false);
  bench->add_option("--set", args->sets, "override a key in every run (repeatable)")
      ->allow_extra_args(false);
  bench->add_flag("!--no-figures", args->figures, "skip the plots and time-lapses");
  bench
      ->add_option("--seeds", args->seeds,
                   "Monte Carlo: every run under N realism seeds (results.md: distributions)")
      ->check(CLI::PositiveNumber);
  bench->add_flag("--full-logs", args->full_logs,
                  "Monte Carlo: log every tick (default: every 10th; summaries are exact)");
  bench->add_flag("--resume", args->resume,
                  "reuse the runs an earlier, interrupted bench into --out finished");
  bench
      ->add_option("--timeout", args->timeout,
                   "wall seconds a run may take before it is killed (0: no limit)")
      ->capture_default_str();
  bench->add_option("--merge", args->merge, "merge these shard directories into --out")
      ->expected(1, -1);
  bench->add_flag("--quiet", args->quiet, "no progress line on stderr");
  bench
      ->add_option("--max-log-mb", args->max_log_mb,
                   "refuse a bench whose estimated disk use exceeds this many MB (0: no limit)")
      ->capture_default_str();
  bench->add_flag("--fastest", args->fastest,
                  "each run a `fastest` search instead (results.md: the fastest compliant "
                  "durations and speed-ups over unoptimized)");
  AddFastestOptions(bench, &args->fastest_options, false);
  return bench;
}

CLI::App* AddFastestCommand(CLI::App* app, FastestArgs* args) {
  CLI::App* fastest = app->add_subcommand(
      "fastest",
      "the shortest time-scaled maneuver that keeps the station's sites within a limit; "
      "writes OUT/fastest.json and OUT/probes/");
  fastest->add_option("scenario", args->scenario, "scenario file, or a built-in name")->required();
  fastest->add_option("--planner", args->planner, "planner name")->required();
  fastest->add_option("--base", args->base, "station | mounted (with station.estimate=true)")
      ->capture_default_str();
  fastest->add_option("--out", args->out,
                      "output directory (default runs/fastest-<scenario>-<planner>-<base>)");
  fastest->add_option("--set", args->sets, "override a scenario key (repeatable)")
      ->allow_extra_args(false);
  fastest
      ->add_option("--min-factor", args->options.min_factor,
                   "shortest probe, as a fraction of the scenario's duration")
      ->capture_default_str();
  fastest
      ->add_option("--max-factor", args->options.max_factor,
                   "longest probe, as a multiple of it (at most the 100-s interval)")
      ->capture_default_str();
  fastest->add_flag("--quiet", args->quiet, "print only the result line");
  AddFastestOptions(fastest, &args->options, true);
  return fastest;
}

CLI::App* AddReproduceCommand(CLI::App* app, ReproduceOptions* options) {
  CLI::App* reproduce = app->add_subcommand("reproduce",
                                            "the paper's Section V: every example, base and "
                                            "strategy, claims (a)-(f); writes OUT/report.md");
  reproduce->add_option("--out", options->out, "output directory")->capture_default_str();
  reproduce->add_option("--set", options->sets, "override a key in every run (repeatable)")
      ->allow_extra_args(false);
  reproduce->add_option("--jobs,-j", options->jobs, "runs at a time (0: the number of cores)")
      ->capture_default_str();
  reproduce
      ->add_option("--timeout", options->timeout,
                   "wall seconds a run may take before it is killed (0: no limit)")
      ->capture_default_str();
  return reproduce;
}

// The exit status of a command that threw.
int ExitStatusOf(const std::exception_ptr& error) {
  try {
    std::rethrow_exception(error);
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
  return 1;
}

}  // namespace

int basereact::Main(int argc, char** argv) {
  RegisterBuiltinPlanners();  // first: a planner registered before Main follows them
  CLI::App app{"basereact: base reactions of space robots, measured in MuJoCo"};
  app.require_subcommand(1);
  RunRequest args;
  AddRunCommand(&app, &args);
  RenderArgs render_args;
  CLI::App* render = AddRenderCommand(&app, &render_args);
  PlotArgs plot_args;
  CLI::App* plot = AddPlotCommand(&app, &plot_args);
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
  bool list_json = false;
  list->add_flag("--json", list_json, "the lists as JSON, for programs (the report generators)");

  CompareArgs cmp;
  CLI::App* compare = AddCompareCommand(&app, &cmp);
  BenchArgs bench_args;
  CLI::App* bench = AddBenchCommand(&app, &bench_args);
  ReproduceOptions rep;
  CLI::App* reproduce = AddReproduceCommand(&app, &rep);
  FastestArgs fastest_args;
  CLI::App* fastest = AddFastestCommand(&app, &fastest_args);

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
    if (list->parsed()) return list_json ? ListJson() : List();
    if (compare->parsed()) return Compare(cmp);
    if (bench->parsed()) return Bench(bench_args);
    if (reproduce->parsed()) return Reproduce(rep);
    if (fastest->parsed()) return Fastest(fastest_args);
    if (render->parsed()) return RenderCommand(render_args);
    if (plot->parsed()) return PlotCommand(plot_args);
    return RunCommand(args);
  } catch (...) {
    return ExitStatusOf(std::current_exception());
  }
}
