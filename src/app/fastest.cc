#include "app/fastest.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "app/run_matrix.h"
#include "assembly/fastest.h"
#include "assembly/prepare_run.h"
#include "assembly/run_scenario.h"
#include "io/results.h"
#include "io/scenario.h"
#include "station/microgravity_limits.h"
#include "station/station.h"
#include "sys/errors.h"
#include "sys/files.h"
#include "sys/interrupt.h"
#include "sys/process.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

// The scenario's overrides: planner, base, then `defaults`, then the user's --set (which win).
std::vector<std::string> Overrides(const FastestArgs& args,
                                   const std::vector<std::string>& defaults = {}) {
  std::vector<std::string> o = {"planner=" + args.planner, "base=" + args.base};
  o.insert(o.end(), defaults.begin(), defaults.end());
  o.insert(o.end(), args.sets.begin(), args.sets.end());
  return o;
}

// Bad input before anything runs: a base without accelerations, an unknown site.
void CheckJudgeable(const Scenario& s, const ComplianceLimit& limit) {
  if (s.base != "station" && !s.station.estimate) {
    throw InputError(s.file.string() +
                     ": fastest judges the station's accelerations: use --base station, or "
                     "--base mounted with --set station.estimate=true");
  }
  if (limit.site.empty()) return;
  std::string names;
  for (const StationSite& site : StationSites(s.station)) {
    if (site.name == limit.site) return;
    names += (names.empty() ? "" : ", ") + site.name;
  }
  throw InputError("--site '" + limit.site + "': no such accelerometer site (the scenario has " +
                   names + ")");
}

// The overrides of a probe of duration t (s): the time-scaled path, the hold that fills the
// requirement's intervals holding the maneuver (one up to 100 s), the decimated log.
std::vector<std::string> ProbeOverrides(const FastestArgs& args, const Scenario& s, double t) {
  std::vector<std::string> o =
      Overrides(args, args.options.full_logs ? std::vector<std::string>{}
                                             : std::vector<std::string>{"sim.log_every=10"});
  o.push_back("task.profile=\"time-scaled\"");
  o.push_back(fmt::format("task.duration={:.17g}", t));
  const double hold = std::max(s.hold, VibratoryIntervals(t) * kVibratoryIntervalS - t + s.dt);
  o.push_back(fmt::format("sim.hold={:.17g}", hold));
  return o;
}

struct Search {
  const FastestArgs& args;
  const Scenario& scenario;  // as given (the reference duration's)
  ComplianceLimit limit;
  fs::path out;
  std::vector<std::string> dirs;  // per probe, relative to out

  ProbeVerdict Probe(double t, bool check) {
    const std::string name =
        fmt::format("{:02d}-T{:.4g}s{}", dirs.size() + 1, t, check ? "-check" : "");
    dirs.push_back((fs::path("probes") / name).string());
    const Scenario probe = LoadScenario(args.scenario, ProbeOverrides(args, scenario, t));
    const RunOutcome outcome = RunScenario(probe, out / dirs.back());
    ProbeVerdict v = JudgeRun(outcome.summary, limit);
    if (outcome.interrupted) v.status = "interrupted";
    if (!args.quiet) {
      std::cout << fmt::format("  {} {:>2}: T {:8.4f} s  {}{}\n", check ? "check" : "probe",
                               dirs.size(), t,
                               v.status != "ok" ? v.status + ": " + v.reason
                               : v.compliant    ? "complies"
                                                : "does not comply",
                               std::isfinite(v.margin_db)
                                   ? fmt::format("  (margin {:+.1f} dB at {}, peak {:.3g} µg)",
                                                 v.margin_db, v.worst_site, v.peak_ug)
                                   : "")
                << std::flush;
    }
    return v;
  }
};

SearchOptions MakeSearchOptions(const FastestOptions& o, double t_ref) {
  SearchOptions so;
  so.t_ref = t_ref;
  so.tol = o.tol;
  so.checks = o.checks;
  if (!(o.min_factor > 0 && o.min_factor <= 1) || !(o.max_factor >= 1)) {
    throw InputError("fastest: need 0 < min factor <= 1 <= max factor");
  }
  so.min_duration = t_ref * o.min_factor;
  // probes longer than the requirement's 100-s interval are judged over every interval they
  // span (VibratoryIntervals), so the longest is max_factor T_ref, whatever T_ref
  so.max_duration = t_ref * o.max_factor;
  return so;
}

nlohmann::json SearchJson(const FastestArgs& args, const Scenario& s, const ComplianceLimit& limit,
                          const SearchOptions& so, const SearchResult& r,
                          const std::vector<std::string>& dirs) {
  nlohmann::json j = r.ToJson();
  for (size_t i = 0; i < dirs.size() && i < j["probes"].size(); ++i)
    j["probes"][i]["dir"] = dirs[i];
  j["scenario"] = s.name;
  j["planner"] = s.planner;
  j["base"] = s.base;
  j["rack"] = s.base == "station" ? s.station.rack : "";
  j["realism"] = s.realism.preset;
  j["seed"] = s.realism.seed;
  j["limit"] = limit.ToString();
  j["site"] = limit.site;
  j["tol"] = so.tol;
  j["t_ref_s"] = so.t_ref;
  j["min_duration_s"] = so.min_duration;
  j["max_duration_s"] = so.max_duration;
  j["sets"] = args.sets;
  j["status"] = r.interrupted ? "interrupted" : r.gave_up ? "none" : r.at_min ? "at_min" : "found";
  return j;
}

std::string ResultLine(const nlohmann::json& j, const fs::path& out) {
  const std::string what =
      j["status"] == "found"
          ? fmt::format("fastest compliant {:.4g} s (last non-compliant {:.4g} s)",
                        j["fastest_s"].get<double>(), j["last_noncompliant_s"].get<double>())
      : j["status"] == "at_min" ? fmt::format("compliant down to the shortest probe, {:.4g} s",
                                              j["fastest_s"].get<double>())
      : j["status"] == "none"
          ? fmt::format("no compliant duration up to {:.4g} s", j["max_duration_s"].get<double>())
          : std::string("interrupted");
  return fmt::format("{} {} {}: {} | T_ref {:.4g} s | {} probes{} | {:.1f} s | {}",
                     j["scenario"].get<std::string>(), j["planner"].get<std::string>(),
                     j["base"].get<std::string>(), what, j["t_ref_s"].get<double>(),
                     j["probes"].size(),
                     j["monotone"].is_null()     ? ""
                     : j["monotone"].get<bool>() ? " (monotone)"
                                                 : " (NOT monotone)",
                     j["wall_s"].get<double>(), out.string());
}

// Removes the log.csv of every probe but the answer's and the last non-compliant one's (their
// summaries stay); marks each probe's log_kept in j.
void PruneLogs(const SearchResult& r, const fs::path& out, nlohmann::json* j) {
  for (nlohmann::json& p : (*j)["probes"]) {
    const double t = p["duration_s"];
    const bool keep = (r.fastest && t == *r.fastest && !p["check"].get<bool>()) ||
                      (r.last_noncompliant && t == *r.last_noncompliant && !p["check"].get<bool>());
    p["log_kept"] = keep;
    if (!keep && p.contains("dir")) fs::remove(out / p["dir"].get<std::string>() / "log.csv");
  }
}

}  // namespace

int Fastest(const FastestArgs& args) {
  const Clock::time_point start = Clock::now();
  const ComplianceLimit limit = ComplianceLimit::Parse(args.options.limit, args.options.site);
  const Scenario scenario = LoadScenario(args.scenario, Overrides(args));
  CheckJudgeable(scenario, limit);
  const double t_ref = PrepareRun(scenario)->path->duration();
  const SearchOptions so = MakeSearchOptions(args.options, t_ref);
  const fs::path out = args.out.empty()
                           ? fs::path("runs") / fmt::format("fastest-{}-{}-{}", scenario.name,
                                                            scenario.planner, scenario.base)
                           : fs::path(args.out);
  DirectoryLock lock(out);  // one writer per directory
  fs::remove(out / "fastest.json");
  if (!args.quiet) {
    std::cout << fmt::format("fastest: {} {} {}, limit {}{}, T_ref {:.4g} s, tol {:g}, into {}\n",
                             scenario.name, scenario.planner, scenario.base, limit.ToString(),
                             limit.site.empty() ? "" : " at " + limit.site, t_ref, so.tol,
                             out.string());
  }
  Search search{args, scenario, limit, out, {}};
  const SearchResult result =
      FindFastest(so, [&](double t, bool check) { return search.Probe(t, check); });
  nlohmann::json j = SearchJson(args, scenario, limit, so, result, search.dirs);
  if (!args.options.keep_logs) PruneLogs(result, out, &j);
  j["wall_s"] = Seconds(start);
  WriteFileAtomically(out / "fastest.json", j.dump(1) + "\n");
  std::cout << ResultLine(j, out) << "\n";
  if (result.interrupted) return InterruptedExitStatus(StopSignal() ? StopSignal() : SIGTERM);
  return result.fastest ? 0 : 1;
}

// ---- bench --fastest ---------------------------------------------------------------------

namespace {

// `basereact fastest` for run r into dir, with the search's options.
std::vector<std::string> SearchCommandLine(const RunSpec& r, const fs::path& dir,
                                           const FastestOptions& o) {
  std::vector<std::string> options = {"--limit", o.limit,
                                      "--tol",   fmt::format("{:.17g}", o.tol),
                                      "--check", std::to_string(o.checks)};
  if (!o.site.empty()) options.insert(options.end(), {"--site", o.site});
  if (o.full_logs) options.push_back("--full-logs");
  if (o.keep_logs) options.push_back("--keep-logs");
  return ChildCommandLine(r, "fastest", dir, options);
}

// One search's row of fastest.csv.
struct FastestRow {
  const RunSpec* run = nullptr;
  std::string status, reason;  // found | at_min | none | interrupted | error | crashed
  std::optional<double> fastest_s, last_noncompliant_s;
  double t_ref_s = 0, wall_s = 0;
  int probes = 0;
  std::optional<bool> monotone;   // with checks
  std::optional<double> speedup;  // unoptimized's fastest / this one's
};

FastestRow ExecuteSearch(const RunSpec& r, const fs::path& out, const FastestOptions& o) {
  FastestRow row;
  row.run = &r;
  const fs::path dir = out / "runs" / r.name;
  fs::remove(dir / "fastest.json");
  const std::vector<std::string> argv = SearchCommandLine(r, dir, o);
  const ProgramResult child = RunProgram(argv, 0, [] { return StopSignal() != 0; });
  if (!fs::exists(dir / "fastest.json")) {
    row.status = child.exit_code == 2 ? "error" : child.cancelled ? "interrupted" : "crashed";
    row.reason = fmt::format("exit {}: {}", child.exit_code, LastLine(child.output));
    return row;
  }
  const nlohmann::json j = ReadJsonFile(dir / "fastest.json");
  row.status = j.value("status", "crashed");
  if (j["fastest_s"].is_number()) row.fastest_s = j["fastest_s"].get<double>();
  if (j["last_noncompliant_s"].is_number())
    row.last_noncompliant_s = j["last_noncompliant_s"].get<double>();
  row.t_ref_s = j.value("t_ref_s", 0.0);
  row.wall_s = j.value("wall_s", 0.0);
  row.probes = static_cast<int>(j["probes"].size());
  if (j["monotone"].is_boolean()) row.monotone = j["monotone"].get<bool>();
  return row;
}

// Speed-ups over unoptimized's search on the same scenario, point, seed and base.
void FillSpeedups(std::vector<FastestRow>* rows) {
  std::map<std::string, double> reference;
  auto key = [](const RunSpec& r) {
    return fmt::format("{}|{}|{}|{}", r.scenario, r.point, r.seed.value_or(-1), r.base);
  };
  for (const FastestRow& row : *rows) {
    if (row.run->planner == "unoptimized" && row.fastest_s)
      reference[key(*row.run)] = *row.fastest_s;
  }
  for (FastestRow& row : *rows) {
    auto it = reference.find(key(*row.run));
    if (it != reference.end() && row.fastest_s) row.speedup = it->second / *row.fastest_s;
  }
}

// The disk of the searches: per search two kept probe directories (a probe run filling the
// 100-s interval, at the probes' log decimation) and kSearchProbes probes' other files.
double EstimateSearchBytes(const std::vector<const RunSpec*>& runs, const FastestOptions& o) {
  double bytes = 0;
  for (const RunSpec* r : runs) {
    std::vector<std::string> sets = r->ScenarioOverrides();
    sets.push_back(fmt::format("sim.hold={}", kVibratoryIntervalS));
    if (!o.full_logs) sets.push_back("sim.log_every=10");
    const RunSizeEstimate e = EstimateRunSize(*PrepareRun(LoadScenario(r->file, sets)));
    const int kept = o.keep_logs ? kSearchProbes : 2;
    bytes += kept * e.log_bytes + kSearchProbes * (e.bytes - e.log_bytes);
  }
  return bytes;
}

std::string Opt(const std::optional<double>& v) { return v ? fmt::format("{:.6g}", *v) : ""; }

// fastest.csv: one row per search.
std::string FastestCsv(const std::vector<FastestRow>& rows) {
  std::string csv =
      "scenario,point,sweep,seed,base,planner,strategy,status,reason,fastest_s,"
      "last_noncompliant_s,t_ref_s,speedup_vs_unoptimized,probes,monotone,wall_s\n";
  for (const FastestRow& row : rows) {
    const RunSpec& r = *row.run;
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{:.6g},{},{},{},{:.3f}\n", r.scenario,
                       r.point, CsvField(r.sweep), r.seed ? std::to_string(*r.seed) : "", r.base,
                       r.planner, r.strategy.empty() ? r.planner : r.strategy, row.status,
                       CsvField(row.reason), Opt(row.fastest_s), Opt(row.last_noncompliant_s),
                       row.t_ref_s, Opt(row.speedup), row.probes,
                       row.monotone ? (*row.monotone ? "1" : "0") : "", row.wall_s);
  }
  return csv;
}

std::string Cell(const FastestRow& row) {
  if (!row.fastest_s)
    return row.status == "none" ? "none" : MarkdownCell(row.status + " " + row.reason);
  std::string cell = fmt::format("{:.3g} s", *row.fastest_s);
  if (row.status == "at_min") cell = "≤ " + cell;
  if (row.speedup) cell += fmt::format(" ({:.2f}×)", *row.speedup);
  if (row.monotone && !*row.monotone) cell += " (not monotone)";
  return cell;
}

// results.md: per base, point and seed a table strategy x scenario.
std::string FastestMarkdown(const std::vector<FastestRow>& rows, const FastestOptions& o) {
  std::map<std::string, std::vector<const FastestRow*>> groups;
  std::vector<std::string> scenarios;
  for (const FastestRow& row : rows) {
    const RunSpec& r = *row.run;
    const std::string group =
        fmt::format("base {}{}{}", r.base, r.point ? fmt::format(", point {}", r.point) : "",
                    r.seed ? fmt::format(", seed {}", *r.seed) : "");
    groups[group].push_back(&row);
    if (std::find(scenarios.begin(), scenarios.end(), r.scenario) == scenarios.end())
      scenarios.push_back(r.scenario);
  }
  std::string md = fmt::format(
      "# Fastest compliant maneuver\n\nEach cell: the shortest time-scaled duration of the "
      "scenario's path that keeps {} within limit `{}` (bisection to a relative {:g}), and in "
      "parentheses its speed-up over unoptimized's (unoptimized's duration / this one's). "
      "`none`: no compliant duration up to the longest probe; `≤`: compliant at the shortest "
      "probe. The probes of each search: runs/<name>/fastest.json.\n",
      o.site.empty() ? "every site" : "site `" + o.site + "`", o.limit, o.tol);
  if (!rows.empty() && !rows.front().run->overrides.empty()) {
    md += "\nSettings of the first search (`--set`; a sweep's point adds its own): `" +
          fmt::format("{}", fmt::join(rows.front().run->overrides, "`, `")) + "`.\n";
  }
  for (const auto& [group, members] : groups) {
    md += "\n## " + group + "\n\n| strategy |";
    for (const std::string& s : scenarios) md += " " + s + " |";
    md += "\n|---|";
    for (size_t k = 0; k < scenarios.size(); ++k) md += "---|";
    md += "\n";
    std::vector<std::string> strategies;
    for (const FastestRow* row : members) {
      const std::string st = row->run->strategy.empty() ? row->run->planner : row->run->strategy;
      if (std::find(strategies.begin(), strategies.end(), st) == strategies.end())
        strategies.push_back(st);
    }
    for (const std::string& st : strategies) {
      md += "| " + st + " |";
      for (const std::string& s : scenarios) {
        std::string cell;
        for (const FastestRow* row : members) {
          const std::string rs =
              row->run->strategy.empty() ? row->run->planner : row->run->strategy;
          if (rs == st && row->run->scenario == s) cell = Cell(*row);
        }
        md += " " + cell + " |";
      }
      md += "\n";
    }
  }
  return md;
}

}  // namespace

int FastestBench(const std::vector<const RunSpec*>& runs, const fs::path& out,
                 const FastestOptions& options, int jobs, double max_log_mb) {
  const Clock::time_point start = Clock::now();
  ComplianceLimit::Parse(options.limit, options.site);  // bad input before anything runs
  const double bytes = EstimateSearchBytes(runs, options);
  std::cout << fmt::format(
      "bench --fastest: {} searches on {} jobs into {}; estimated disk {:.0f} MB\n", runs.size(),
      jobs, out.string(), bytes / 1e6);
  if (max_log_mb > 0 && bytes > max_log_mb * 1e6) {
    throw InputError(fmt::format(
        "bench --fastest: the searches would write about {:.0f} MB, more than --max-log-mb {:g}: "
        "fewer runs, a larger sim.log_every, or --max-log-mb 0",
        bytes / 1e6, max_log_mb));
  }
  fs::create_directories(out / "runs");
  std::vector<FastestRow> rows(runs.size());
  std::mutex print;
  std::atomic<int> done{0};
  ParallelFor(static_cast<int>(runs.size()), jobs, [&](int i) {
    if (StopSignal()) {
      rows[i].run = runs[i];
      rows[i].status = "interrupted";
      rows[i].reason = "not started";
      return;
    }
    rows[i] = ExecuteSearch(*runs[i], out, options);
    std::lock_guard<std::mutex> lock(print);
    std::cout << fmt::format("[{}/{}] {}: {} {} ({} probes, {:.1f} s)\n", ++done, runs.size(),
                             runs[i]->name, rows[i].status,
                             rows[i].fastest_s ? fmt::format("{:.4g} s", *rows[i].fastest_s)
                                               : rows[i].reason,
                             rows[i].probes, rows[i].wall_s)
              << std::flush;
  });
  FillSpeedups(&rows);
  const std::string csv = FastestCsv(rows), md = FastestMarkdown(rows, options);
  WriteFileAtomically(out / "fastest.csv", csv);
  WriteFileAtomically(out / "results.md", md);
  if (int signal = StopSignal()) return InterruptedExitStatus(signal);
  const int missing = static_cast<int>(
      std::count_if(rows.begin(), rows.end(), [](const FastestRow& r) { return !r.fastest_s; }));
  std::cout << fmt::format(
      "bench --fastest: {} searches, {} without a compliant duration, {:.1f} s; "
      "table: {}\n",
      rows.size(), missing, Seconds(start), (out / "results.md").string());
  return missing == 0 ? 0 : 1;
}

}  // namespace basereact
