#include "app/bench.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "app/run_matrix.h"
#include "core/errors.h"
#include "core/interrupt.h"
#include "io/params.h"
#include "io/results.h"
#include "io/scenario.h"
#include "planners/planners.h"
#include "sys/files.h"
#include "sys/process.h"

namespace basereact {
namespace fs = std::filesystem;

namespace {

// FNV-1a of the run list (identifies a bench across its shards and for --resume; the runs'
// digests make it change when a scenario file does).
std::string ListHash(const std::vector<RunSpec>& runs) {
  nlohmann::json list = nlohmann::json::array();
  for (const RunSpec& r : runs) list.push_back(r.ToJson());
  return Fnv1a(list.dump());
}

// The planners and bases of the bench, checked.
void PlannersAndBases(const BenchArgs& args, std::vector<std::string>* planners,
                      std::vector<std::string>* bases) {
  *planners = SplitList(args.planners);
  *bases = SplitList(args.bases);
  if (planners->empty()) {
    for (const PlannerEntry& e : PlannerList()) planners->push_back(e.name);
  }
  for (const std::string& p : *planners) FindPlanner(p);
  for (const std::string& b : *bases) {
    if (b != "mounted" && b != "floating") throw InputError("--bases: unknown base '" + b + "'");
  }
  if (bases->empty()) throw InputError("--bases: no base given");
}

// A scenario's sweep axes: its own, a command-line axis replacing one of the same key.
std::vector<SweepAxis> SweepAxes(const Scenario& s, const std::vector<SweepAxis>& cli) {
  std::vector<SweepAxis> axes = s.sweep;
  for (const SweepAxis& a : cli) {
    auto same =
        std::find_if(axes.begin(), axes.end(), [&](const SweepAxis& b) { return b.key == a.key; });
    if (same != axes.end()) {
      *same = a;
    } else {
      axes.push_back(a);
    }
  }
  return axes;
}

// The points of the cartesian product of `axes`, the last axis fastest: "key=value" per axis,
// in axis order.
std::vector<std::vector<std::string>> SweepPoints(const std::vector<SweepAxis>& axes,
                                                  const std::string& name) {
  size_t points = 1;
  for (const SweepAxis& a : axes) points *= a.values.size();
  if (points > 10000) {
    throw InputError(fmt::format("{}: the sweep has {} points (> 10000)", name, points));
  }
  std::vector<std::vector<std::string>> out(points);
  for (size_t k = 0; k < points; ++k) {
    size_t rest = k;
    for (size_t i = axes.size(); i-- > 0;) {
      const SweepAxis& a = axes[i];
      out[k].insert(out[k].begin(), a.key + "=" + a.values[rest % a.values.size()]);
      rest /= a.values.size();
    }
  }
  return out;
}

// The run of scenario `s` at sweep point k (of `points`), base and planner.
RunSpec MakeRun(const Scenario& s, size_t k, size_t points,
                const std::vector<std::string>& assignments, const std::string& base,
                const std::string& planner, const std::vector<std::string>& sets) {
  RunSpec r;
  r.scenario = s.name;
  r.file = fs::absolute(s.file).lexically_normal().string();
  r.point = points > 1 ? static_cast<int>(k) + 1 : 0;
  r.sweep = fmt::format("{}", fmt::join(assignments, "; "));
  r.planner = planner;
  r.base = base;
  r.overrides = sets;
  r.overrides.insert(r.overrides.end(), assignments.begin(), assignments.end());
  r.name = points > 1 ? fmt::format("{}-p{}-{}-{}", s.name, k + 1, planner, base)
                      : fmt::format("{}-{}-{}", s.name, planner, base);
  return r;
}

// The full run list: scenarios x sweep points x bases x planners, in that nesting; every run's
// scenario checked before anything runs (bad input stops the bench).
std::vector<RunSpec> ExpandRuns(const BenchArgs& args) {
  std::vector<std::string> scenarios = args.scenarios, planners, bases;
  if (scenarios.empty()) scenarios = BuiltinScenarios();
  PlannersAndBases(args, &planners, &bases);
  std::vector<SweepAxis> cli;
  for (const std::string& s : args.sweeps) cli.push_back(ParseSweepAxis(s));

  std::vector<RunSpec> runs;
  for (const std::string& name : scenarios) {
    Scenario s = LoadScenario(name, args.sets);
    const std::vector<std::vector<std::string>> points = SweepPoints(SweepAxes(s, cli), name);
    for (size_t k = 0; k < points.size(); ++k) {
      for (const std::string& base : bases) {
        for (const std::string& planner : planners) {
          runs.push_back(MakeRun(s, k, points.size(), points[k], base, planner, args.sets));
          runs.back().id = static_cast<int>(runs.size()) - 1;
        }
      }
    }
  }
  CheckUniqueNames(runs);
  for (RunSpec& r : runs) CheckRun(&r);
  return runs;
}

void ParseShard(const std::string& text, int* index, int* count) {
  std::smatch m;
  static const std::regex kShard("([0-9]{1,6})/([0-9]{1,6})");
  if (!std::regex_match(text, m, kShard) || std::stoi(m[2]) < 1 || std::stoi(m[1]) < 1 ||
      std::stoi(m[1]) > std::stoi(m[2])) {
    throw InputError("--shard '" + text + "': expected I/N with 1 <= I <= N, e.g. 2/8");
  }
  *index = std::stoi(m[1]);
  *count = std::stoi(m[2]);
}

// Plots per scenario/point/base and a time-lapse per scenario/point, from the rows' run
// directories (dirs[id]).
void WriteFigures(const std::vector<ResultRow>& rows, const std::map<int, fs::path>& dirs,
                  const fs::path& out, int jobs) {
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  std::vector<std::vector<std::string>> commands;
  std::vector<std::pair<fs::path, fs::path>> copies;  // after the commands: (from, to)
  std::map<std::string, std::vector<const ResultRow*>> plot_groups, lapse_groups;
  std::vector<std::string> plot_order, lapse_order;
  auto group_name = [](const ResultRow& r) {
    return r.point ? fmt::format("{}-p{}", r.scenario, r.point) : r.scenario;
  };
  for (const ResultRow& r : rows) {
    if (r.status != "ok") continue;
    std::string g = group_name(r) + "-" + r.base;
    if (!plot_groups.count(g)) plot_order.push_back(g);
    plot_groups[g].push_back(&r);
    if (!FindPlanner(r.planner).compensated()) {
      if (!lapse_groups.count(group_name(r))) lapse_order.push_back(group_name(r));
      lapse_groups[group_name(r)].push_back(&r);
    }
  }
  for (const std::string& g : plot_order) {
    std::vector<std::string> cmd = {self, "plot"};
    std::vector<std::string> labels;
    for (const ResultRow* r : plot_groups[g]) {
      cmd.push_back(dirs.at(r->id).string());
      labels.push_back(r->planner);
    }
    for (std::string a : {std::string("--labels"), fmt::format("{}", fmt::join(labels, ",")),
                          std::string("--log-cost"), std::string("--title"), g,
                          std::string("--out"), (out / "figures" / g).string()}) {
      cmd.push_back(a);
    }
    commands.push_back(cmd);
  }
  for (const std::string& g : lapse_order) {
    // the arm planner with the lowest cost integral, on the first base of the bench
    const std::string first_base = lapse_groups[g].front()->base;
    const ResultRow* best = nullptr;
    for (const ResultRow* r : lapse_groups[g]) {
      if (r->base != first_base || !r->Value("cost_integral")) continue;
      if (!best || *r->Value("cost_integral") < *best->Value("cost_integral")) best = r;
    }
    if (!best) continue;
    fs::path dir = dirs.at(best->id);
    commands.push_back(
        {self, "render", dir.string(), "--timelapse", "--timelapse-size", "900x675"});
    copies.push_back(
        {dir / "timelapse.png",
         out / "figures" / fmt::format("{}-timelapse-{}-{}.png", g, best->planner, first_base)});
  }
  fs::create_directories(out / "figures");
  std::mutex mutex;
  ParallelFor(static_cast<int>(commands.size()), jobs, [&](int i) {
    ProgramResult p = RunProgram(commands[i], 600);
    if (!p.ok()) {
      std::lock_guard<std::mutex> lock(mutex);
      std::cerr << "bench: figure failed: " << LastLine(p.output) << "\n";
    }
  });
  for (const auto& [from, to] : copies) {
    if (fs::exists(from)) fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  }
  std::cout << fmt::format("figures: {} ({} plots, {} time-lapses)\n", (out / "figures").string(),
                           plot_order.size(), copies.size());
}

void WriteResults(const std::vector<ResultRow>& rows, const nlohmann::json& manifest,
                  const fs::path& out) {
  nlohmann::json json = nlohmann::json::array();
  for (const ResultRow& r : rows) json.push_back(r.ToJson());
  WriteFileAtomically(out / "results.json", json.dump(1) + "\n");
  WriteFileAtomically(out / "results.csv", ResultsCsv(rows));
  const int ok = static_cast<int>(
      std::count_if(rows.begin(), rows.end(), [](const ResultRow& r) { return r.status == "ok"; }));
  std::string md = fmt::format(
      "# basereact bench\n\n{} runs ({} ok). Per scenario, sweep point and base, the planners "
      "ranked by "
      "the measured cost integral ∫G dt; `unoptimized / this` is how many times lower than "
      "unoptimized's it is. Every run's directory is runs/<scenario>-<planner>-<base>/; the "
      "figures are in figures/.\n\n",
      rows.size(), ok);
  WriteFileAtomically(out / "results.md", md + ResultsMarkdown(rows));
  WriteFileAtomically(out / "bench.json", manifest.dump(1) + "\n");
}

int Merge(const BenchArgs& args) {
  // 1. the shards: one bench (the same list hash), every run exactly once
  std::string hash;
  int total = -1;
  nlohmann::json runs;
  std::map<int, ResultRow> rows;
  std::map<int, fs::path> dirs;
  for (const std::string& d : args.merge) {
    nlohmann::json manifest = ReadJsonFile(fs::path(d) / "bench.json");
    if (hash.empty()) {
      hash = manifest.at("list_hash");
      total = manifest.at("total");
      runs = manifest.at("runs");
    } else if (manifest.at("list_hash") != hash) {
      throw InputError(d + ": a shard of another bench (its run list differs)");
    }
    for (const nlohmann::json& j : ReadJsonFile(fs::path(d) / "results.json")) {
      ResultRow r = ResultRow::FromJson(j);
      if (rows.count(r.id))
        throw InputError(fmt::format("{}: run {} ({}) is in two shards", d, r.id, r.name));
      dirs[r.id] = fs::path(d) / "runs" / r.name;
      rows[r.id] = r;
    }
  }
  std::vector<std::string> missing;
  for (int i = 0; i < total; ++i) {
    if (!rows.count(i)) missing.push_back(runs[i].at("name"));
  }
  if (!missing.empty()) {
    throw InputError(fmt::format("--merge: {} of {} runs are in no shard given: {}", missing.size(),
                                 total, fmt::join(missing, ", ")));
  }
  // 2. the table of the whole bench
  std::vector<ResultRow> all;
  for (auto& [id, r] : rows) all.push_back(r);
  fs::create_directories(args.out);
  nlohmann::json manifest = {{"list_hash", hash},
                             {"total", total},
                             {"shard", "merged"},
                             {"runs", runs},
                             {"merged_from", args.merge}};
  WriteResults(all, manifest, args.out);
  if (args.figures)
    WriteFigures(all, dirs, args.out,
                 args.jobs > 0 ? args.jobs : std::thread::hardware_concurrency());
  std::cout << fmt::format("merged {} runs from {} shards: {}\n", all.size(), args.merge.size(),
                           (fs::path(args.out) / "results.md").string());
  return std::all_of(all.begin(), all.end(), [](const ResultRow& r) { return r.status == "ok"; })
             ? 0
             : 1;
}

// bench.json: the run list, its hash and the shard.
nlohmann::json Manifest(const std::vector<RunSpec>& all, int shard, int shards) {
  nlohmann::json list = nlohmann::json::array();
  for (const RunSpec& r : all) list.push_back(r.ToJson());
  return {{"list_hash", ListHash(all)},
          {"total", all.size()},
          {"shard", fmt::format("{}/{}", shard, shards)},
          {"runs", list}};
}

// --resume: the same bench (list hash and shard) into the same directory.
void CheckResumable(const fs::path& out, const nlohmann::json& manifest) {
  if (!fs::exists(out / "bench.json")) return;
  nlohmann::json previous = ReadJsonFile(out / "bench.json");
  if (previous.value("list_hash", "") != manifest["list_hash"] ||
      previous.value("shard", "") != manifest["shard"]) {
    throw InputError(out.string() +
                     " holds a different bench (its run list, shard or scenario "
                     "files differ): run without --resume, or into another --out");
  }
}

// An interrupted bench: what is left, and the exit status 128 + signal.
int ReportInterrupted(int signal, const std::vector<ResultRow>& rows) {
  const long left = std::count_if(rows.begin(), rows.end(),
                                  [](const ResultRow& r) { return r.status == "interrupted"; });
  std::cout << fmt::format(
      "bench: interrupted by {}; {} of {} runs not finished; the tables "
      "hold the finished ones. Resume: the same command with --resume\n",
      SignalName(signal), left, rows.size());
  return InterruptedExitStatus(signal);
}

int CountNotOk(const std::vector<ResultRow>& rows) {
  return static_cast<int>(
      std::count_if(rows.begin(), rows.end(), [](const ResultRow& r) { return r.status != "ok"; }));
}

}  // namespace

int Bench(const BenchArgs& args) {
  if (!args.merge.empty()) return Merge(args);
  const auto start = std::chrono::steady_clock::now();
  const int jobs = args.jobs > 0 ? args.jobs : std::max(1u, std::thread::hardware_concurrency());
  if (args.jobs < 0) throw InputError("--jobs must be >= 1");
  if (!(args.timeout >= 0)) throw InputError("--timeout must be >= 0 (0: no limit)");

  // 1. the run list, this shard's part of it
  std::vector<RunSpec> all = ExpandRuns(args);
  int shard = 1, shards = 1;
  if (!args.shard.empty()) ParseShard(args.shard, &shard, &shards);
  std::vector<const RunSpec*> mine;
  for (const RunSpec& r : all) {
    if (r.id % shards == shard - 1) mine.push_back(&r);
  }
  const fs::path out = args.out;
  const nlohmann::json manifest = Manifest(all, shard, shards);
  if (args.resume) CheckResumable(out, manifest);
  fs::create_directories(out / "runs");
  WriteFileAtomically(out / "bench.json", manifest.dump(1) + "\n");  // before any run: resumable
  std::cout << fmt::format(
      "bench: {} runs{} on {} jobs into {}\n", mine.size(),
      shards > 1 ? fmt::format(" (shard {}/{} of {})", shard, shards, all.size()) : "", jobs,
      out.string());

  // 2. the runs, in parallel; progress as they finish
  const MatrixResult result = ExecuteRuns(mine, out, {jobs, args.timeout, args.resume});
  const std::vector<ResultRow>& rows = result.rows;

  // 3. tables and figures (none for an interrupted bench: resume it)
  WriteResults(rows, manifest, out);
  if (int signal = StopSignal()) return ReportInterrupted(signal, rows);
  if (result.resumed > 0) {
    std::cout << fmt::format("bench: {} runs reused from {}\n", result.resumed, out.string());
  }
  if (args.figures && shards == 1) {
    std::map<int, fs::path> dirs;
    for (const RunSpec* r : mine) dirs[r->id] = out / "runs" / r->name;
    WriteFigures(rows, dirs, out, jobs);
  }
  const int failed = CountNotOk(rows);
  std::cout << fmt::format(
      "bench: {} runs, {} not ok, {:.1f} s; table: {}\n", rows.size(), failed,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
      (out / "results.md").string());
  return failed == 0 ? 0 : 1;
}

}  // namespace basereact
