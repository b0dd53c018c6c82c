#include "app/bench.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <csignal>
#include <regex>
#include <sstream>
#include <thread>

#include "core/build_info.h"
#include "core/errors.h"
#include "core/interrupt.h"
#include "io/results.h"
#include "io/params.h"
#include "io/run_log.h"
#include "io/scenario.h"
#include "planners/planners.h"
#include "render/process.h"

namespace basereact {
namespace fs = std::filesystem;

namespace {

// One run of the list.
struct RunSpec {
  int id = 0;
  std::string name;           // OUT/runs/<name>
  std::string scenario;       // the scenario's name (file stem)
  std::string file;           // its file, absolute
  int point = 0;              // sweep point
  std::string sweep;          // "key=value; ..." of the point
  std::string planner, base;
  std::vector<std::string> overrides;  // --set of every run, then the point's assignments
  std::string digest;         // FNV-1a of the run's effective scenario (file contents included)

  nlohmann::json ToJson() const {
    return {{"id", id},         {"name", name},   {"scenario", scenario}, {"file", file},
            {"point", point},   {"sweep", sweep}, {"planner", planner},   {"base", base},
            {"overrides", overrides}, {"digest", digest}};
  }
};

std::string Fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}


// FNV-1a of the run list (identifies a bench across its shards and for --resume; the runs'
// digests make it change when a scenario file does).
std::string ListHash(const std::vector<RunSpec>& runs) {
  nlohmann::json list = nlohmann::json::array();
  for (const RunSpec& r : runs) list.push_back(r.ToJson());
  return Fnv1a(list.dump());
}

// The full run list: scenarios x sweep points x bases x planners, in that nesting.
std::vector<RunSpec> ExpandRuns(const BenchArgs& args) {
  std::vector<std::string> scenarios = args.scenarios;
  if (scenarios.empty()) scenarios = BuiltinScenarios();
  std::vector<std::string> planners = SplitList(args.planners), bases = SplitList(args.bases);
  if (planners.empty()) {
    for (const PlannerEntry& e : PlannerList()) planners.push_back(e.name);
  }
  for (const std::string& p : planners) FindPlanner(p);
  for (const std::string& b : bases) {
    if (b != "mounted" && b != "floating") throw InputError("--bases: unknown base '" + b + "'");
  }
  if (bases.empty()) throw InputError("--bases: no base given");
  std::vector<SweepAxis> cli;
  for (const std::string& s : args.sweeps) cli.push_back(ParseSweepAxis(s));

  std::vector<RunSpec> runs;
  for (const std::string& name : scenarios) {
    Scenario s = LoadScenario(name, args.sets);
    // axes: the scenario's, a command-line axis replacing one of the same key
    std::vector<SweepAxis> axes = s.sweep;
    for (const SweepAxis& a : cli) {
      auto same = std::find_if(axes.begin(), axes.end(), [&](const SweepAxis& b) { return b.key == a.key; });
      if (same != axes.end()) {
        *same = a;
      } else {
        axes.push_back(a);
      }
    }
    // the cartesian product, the last axis fastest
    size_t points = 1;
    for (const SweepAxis& a : axes) points *= a.values.size();
    if (points > 10000) throw InputError(fmt::format("{}: the sweep has {} points (> 10000)", name, points));
    for (size_t k = 0; k < points; ++k) {
      std::vector<std::string> assignments;  // "key=value" per axis, in axis order
      size_t rest = k;
      for (size_t i = axes.size(); i-- > 0;) {
        const SweepAxis& a = axes[i];
        assignments.insert(assignments.begin(), a.key + "=" + a.values[rest % a.values.size()]);
        rest /= a.values.size();
      }
      for (const std::string& base : bases) {
        for (const std::string& planner : planners) {
          RunSpec r;
          r.id = static_cast<int>(runs.size());
          r.scenario = s.name;
          r.file = fs::absolute(s.file).lexically_normal().string();
          r.point = points > 1 ? static_cast<int>(k) + 1 : 0;
          r.sweep = fmt::format("{}", fmt::join(assignments, "; "));
          r.planner = planner;
          r.base = base;
          r.overrides = args.sets;
          r.overrides.insert(r.overrides.end(), assignments.begin(), assignments.end());
          r.name = points > 1 ? fmt::format("{}-p{}-{}-{}", s.name, k + 1, planner, base)
                              : fmt::format("{}-{}-{}", s.name, planner, base);
          runs.push_back(r);
        }
      }
    }
  }
  // unique run directories (the same scenario twice, or two files of one name, would share one)
  std::map<std::string, int> names;
  for (const RunSpec& r : runs) {
    if (names.count(r.name)) {
      throw InputError("two runs would share the directory runs/" + r.name +
                       " (the same scenario twice, or two scenario files with one name)");
    }
    names[r.name] = r.id;
  }
  // every run's scenario must load before anything runs (bad input stops the bench)
  for (RunSpec& r : runs) {
    std::vector<std::string> o = r.overrides;
    o.push_back("planner=" + r.planner);
    o.push_back("base=" + r.base);
    try {
      std::ostringstream text;
      text << LoadScenario(r.file, o).table;
      r.digest = Fnv1a(text.str());
    } catch (const InputError& e) {
      throw InputError(r.name + ": " + e.what());
    }
  }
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

nlohmann::json ReadJsonFile(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot read");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

// The last non-empty line of a child's output (its error message).
std::string LastLine(const std::string& text) {
  size_t end = text.find_last_not_of("\n ");
  if (end == std::string::npos) return "";
  size_t begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1, end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

// Runs jobs [0, n) on `jobs` threads; `work(i)` must be thread-safe.
void ParallelFor(int n, int jobs, const std::function<void(int)>& work) {
  std::atomic<int> next{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < std::max(1, std::min(jobs, n)); ++t) {
    threads.emplace_back([&] {
      for (int i; (i = next++) < n;) work(i);
    });
  }
  for (std::thread& t : threads) t.join();
}

// A row naming run `r`, with no values yet.
ResultRow RowFor(const RunSpec& r) {
  ResultRow row;
  row.id = r.id;
  row.name = r.name;
  row.scenario = r.scenario;
  row.point = r.point;
  row.sweep = r.sweep;
  row.planner = r.planner;
  row.base = r.base;
  FillFromSummary(nlohmann::json::object(), &row);
  return row;
}

// The row of run `r` from its summary.json: values, status and reason.
ResultRow RowFromSummary(const RunSpec& r, const nlohmann::json& summary) {
  ResultRow row = RowFor(r);
  FillFromSummary(summary, &row);
  row.status = summary.value("status", "failed");
  row.reason = summary.value("reason", "");
  return row;
}

// Executes one run as a child process and reads its summary into a row.
ResultRow Execute(const RunSpec& r, const fs::path& out, double timeout) {
  ResultRow row = RowFor(r);
  const fs::path dir = out / "runs" / r.name;
  fs::remove(dir / "summary.json");
  std::vector<std::string> argv = {fs::read_symlink("/proc/self/exe").string(), "run", r.file,
                                   "--planner", r.planner, "--base", r.base, "--out", dir.string(), "--quiet"};
  for (const std::string& o : r.overrides) {
    argv.push_back("--set");
    argv.push_back(o);
  }
  ProgramResult child = RunProgram(argv, timeout, [] { return StopSignal() != 0; });
  const bool finished = child.exit_code == 0 || child.exit_code == 1 ||
                        child.exit_code == InterruptedExitStatus(SIGINT) ||
                        child.exit_code == InterruptedExitStatus(SIGTERM);
  if (child.timed_out) {
    row.status = "timeout";
    row.reason = fmt::format("killed after {} s", timeout);
  } else if (fs::exists(dir / "summary.json") && finished) {
    row = RowFromSummary(r, ReadJsonFile(dir / "summary.json"));
  } else {
    row.status = child.exit_code == 2 ? "error" : child.cancelled ? "interrupted" : "crashed";
    row.reason = child.exit_code >= 0 ? fmt::format("exit {}: {}", child.exit_code, LastLine(child.output))
                                      : "killed by a signal: " + LastLine(child.output);
  }
  return row;
}

// The row of a run that an earlier bench into the same directory finished (status ok or failed)
// with this build (git sha), for --resume; nullopt when it has to run again.
std::optional<ResultRow> FinishedRow(const RunSpec& r, const fs::path& out) {
  const fs::path summary_file = out / "runs" / r.name / "summary.json";
  if (!fs::exists(summary_file)) return std::nullopt;
  nlohmann::json summary;
  try {
    summary = ReadJsonFile(summary_file);
  } catch (const InputError&) {
    return std::nullopt;  // unreadable: run it again
  }
  const std::string status = summary.value("status", "");
  if (status != "ok" && status != "failed") return std::nullopt;
  if (summary.value("git_sha", "") != GitSha()) return std::nullopt;
  return RowFromSummary(r, summary);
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
    commands.push_back({self, "render", dir.string(), "--timelapse", "--timelapse-size", "900x675"});
    copies.push_back({dir / "timelapse.png", out / "figures" / fmt::format("{}-timelapse-{}-{}.png", g, best->planner, first_base)});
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

void WriteResults(const std::vector<ResultRow>& rows, const nlohmann::json& manifest, const fs::path& out) {
  nlohmann::json json = nlohmann::json::array();
  for (const ResultRow& r : rows) json.push_back(r.ToJson());
  WriteFileAtomically(out / "results.json", json.dump(1) + "\n");
  WriteFileAtomically(out / "results.csv", ResultsCsv(rows));
  const int ok = static_cast<int>(std::count_if(rows.begin(), rows.end(), [](const ResultRow& r) { return r.status == "ok"; }));
  std::string md = fmt::format(
      "# basereact bench\n\n{} runs ({} ok). Per scenario, sweep point and base, the planners ranked by "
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
      if (rows.count(r.id)) throw InputError(fmt::format("{}: run {} ({}) is in two shards", d, r.id, r.name));
      dirs[r.id] = fs::path(d) / "runs" / r.name;
      rows[r.id] = r;
    }
  }
  std::vector<std::string> missing;
  for (int i = 0; i < total; ++i) {
    if (!rows.count(i)) missing.push_back(runs[i].at("name"));
  }
  if (!missing.empty()) {
    throw InputError(fmt::format("--merge: {} of {} runs are in no shard given: {}", missing.size(), total,
                                 fmt::join(missing, ", ")));
  }
  // 2. the table of the whole bench
  std::vector<ResultRow> all;
  for (auto& [id, r] : rows) all.push_back(r);
  fs::create_directories(args.out);
  nlohmann::json manifest = {{"list_hash", hash}, {"total", total}, {"shard", "merged"}, {"runs", runs},
                             {"merged_from", args.merge}};
  WriteResults(all, manifest, args.out);
  if (args.figures) WriteFigures(all, dirs, args.out, args.jobs > 0 ? args.jobs : std::thread::hardware_concurrency());
  std::cout << fmt::format("merged {} runs from {} shards: {}\n", all.size(), args.merge.size(),
                           (fs::path(args.out) / "results.md").string());
  return std::all_of(all.begin(), all.end(), [](const ResultRow& r) { return r.status == "ok"; }) ? 0 : 1;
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
  nlohmann::json list = nlohmann::json::array();
  for (const RunSpec& r : all) list.push_back(r.ToJson());
  nlohmann::json manifest = {{"list_hash", ListHash(all)}, {"total", all.size()},
                             {"shard", fmt::format("{}/{}", shard, shards)}, {"runs", list}};
  // --resume: the same bench (list hash and shard) into the same directory
  if (args.resume && fs::exists(out / "bench.json")) {
    nlohmann::json previous = ReadJsonFile(out / "bench.json");
    if (previous.value("list_hash", "") != manifest["list_hash"] ||
        previous.value("shard", "") != manifest["shard"]) {
      throw InputError(out.string() + " holds a different bench (its run list, shard or scenario "
                       "files differ): run without --resume, or into another --out");
    }
  }
  fs::create_directories(out / "runs");
  WriteFileAtomically(out / "bench.json", manifest.dump(1) + "\n");  // before any run: resumable
  std::cout << fmt::format("bench: {} runs{} on {} jobs into {}\n", mine.size(),
                           shards > 1 ? fmt::format(" (shard {}/{} of {})", shard, shards, all.size()) : "",
                           jobs, out.string());

  // 2. the runs, in parallel; progress as they finish
  std::vector<ResultRow> rows(mine.size());
  std::mutex mutex;
  int done = 0;
  int resumed = 0;
  ParallelFor(static_cast<int>(mine.size()), jobs, [&](int i) {
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<ResultRow> finished = args.resume ? FinishedRow(*mine[i], out) : std::nullopt;
    if (finished) {
      rows[i] = *finished;
    } else if (StopSignal()) {  // interrupted: launch nothing more
      rows[i] = RowFor(*mine[i]);
      rows[i].status = "interrupted";
      rows[i].reason = "not started: the bench was interrupted";
      return;
    } else {
      try {
        rows[i] = Execute(*mine[i], out, args.timeout);
      } catch (const std::exception& e) {  // e.g. an unreadable summary: this run's problem only
        rows[i] = RowFor(*mine[i]);
        rows[i].status = "crashed";
        rows[i].reason = e.what();
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::lock_guard<std::mutex> lock(mutex);
    if (finished) ++resumed;
    const std::optional<double> g = rows[i].Value("cost_integral");
    std::cout << fmt::format("[{:>{}}/{}] {:<40} {:<8} {} ({})\n", ++done, std::to_string(mine.size()).size(),
                             mine.size(), rows[i].name, rows[i].status,
                             g ? fmt::format("int G {:.4g}", *g) : rows[i].reason,
                             finished ? "resumed" : fmt::format("{:.2f} s", wall))
              << std::flush;
  });

  // 3. tables and figures (none for an interrupted bench: resume it)
  WriteResults(rows, manifest, out);
  if (int signal = StopSignal()) {
    const long left = std::count_if(rows.begin(), rows.end(), [](const ResultRow& r) {
      return r.status == "interrupted";
    });
    std::cout << fmt::format("bench: interrupted by {}; {} of {} runs not finished; the tables "
                             "hold the finished ones. Resume: the same command with --resume\n",
                             SignalName(signal), left, rows.size());
    return InterruptedExitStatus(signal);
  }
  if (resumed > 0) std::cout << fmt::format("bench: {} runs reused from {}\n", resumed, out.string());
  if (args.figures && shards == 1) {
    std::map<int, fs::path> dirs;
    for (const RunSpec* r : mine) dirs[r->id] = out / "runs" / r->name;
    WriteFigures(rows, dirs, out, jobs);
  }
  const int failed = static_cast<int>(std::count_if(rows.begin(), rows.end(), [](const ResultRow& r) { return r.status != "ok"; }));
  std::cout << fmt::format("bench: {} runs, {} not ok, {:.1f} s; table: {}\n", rows.size(), failed,
                           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
                           (out / "results.md").string());
  return failed == 0 ? 0 : 1;
}

}  // namespace basereact
