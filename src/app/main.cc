// basereact command line: run scenarios, list what exists.
//
// Exit status: 0 success; 2 bad input (unknown scenario/planner/key, malformed MJCF or scenario);
// 1 a run that started and failed (its partial log and a summary with the reason are kept).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/model.h"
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

struct RunArgs {
  std::string scenario, planner, base, out;
  std::vector<std::string> sets;
  bool quiet = false;
};

int RunCommand(const RunArgs& args) {
  std::vector<std::string> overrides;
  if (!args.planner.empty()) overrides.push_back("planner=" + args.planner);
  if (!args.base.empty()) overrides.push_back("base=" + args.base);
  overrides.insert(overrides.end(), args.sets.begin(), args.sets.end());
  Scenario scenario = LoadScenario(args.scenario, overrides);
  fs::path out = args.out.empty()
                     ? fs::path("runs") / fmt::format("{}-{}-{}", scenario.name, scenario.planner,
                                                      scenario.base)
                     : fs::path(args.out);
  RunOutcome outcome = RunScenario(scenario, out);
  if (!args.quiet) std::cout << outcome.line << "\n";
  if (!outcome.ok) {
    std::cerr << "basereact: run failed: " << outcome.reason << "\n";
    return 1;
  }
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
  run->add_option("--set", args.sets, "override a scenario key, e.g. --set plan.steps=40 (repeatable)");
  run->add_flag("--quiet", args.quiet, "print nothing on success");
  CLI::App* list = app.add_subcommand("list", "list built-in scenarios, planners and bases");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }

  try {
    if (list->parsed()) return List();
    return RunCommand(args);
  } catch (const InputError& e) {
    std::cerr << "basereact: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "basereact: error: " << e.what() << "\n";
    return 1;
  }
}
