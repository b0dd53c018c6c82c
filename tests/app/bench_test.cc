// `basereact bench` as a user runs it: the same table whatever --jobs or sharding, failed runs
// reported without stopping the bench, sweeps, figures, bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "io/results.h"
#include "tests/cli_util.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) { return FreshDir("basereact_bench_test_", name); }

const char* kSmall =
    "example1 example2 --planners unoptimized,pseudoinverse --bases mounted,floating --no-figures";

// --jobs 1, --jobs 2, and two shards merged: byte-identical results (timings aside).
TEST(BenchTest, SameResultsWhateverJobsOrShards) {
  fs::path dir = TempDir("same");
  CliResult one =
      RunCli(std::string("bench ") + kSmall + " --jobs 1 --out " + (dir / "one").string());
  ASSERT_EQ(one.status, 0) << one.output;
  CliResult two =
      RunCli(std::string("bench ") + kSmall + " --jobs 2 --out " + (dir / "two").string());
  ASSERT_EQ(two.status, 0) << two.output;
  for (const char* shard : {"1/3", "2/3", "3/3"}) {
    std::string name = std::string("shard") + shard[0];
    CliResult s = RunCli(std::string("bench ") + kSmall + " --jobs 2 --shard " + shard + " --out " +
                         (dir / name).string());
    ASSERT_EQ(s.status, 0) << s.output;
  }
  CliResult merged =
      RunCli("bench --merge " + (dir / "shard3").string() + " " + (dir / "shard1").string() + " " +
             (dir / "shard2").string() + " --no-figures --out " + (dir / "merged").string());
  ASSERT_EQ(merged.status, 0) << merged.output;

  const std::string reference = ReadText(dir / "one" / "results.csv");
  ASSERT_EQ(std::count(reference.begin(), reference.end(), '\n'), 1 + 8);
  EXPECT_EQ(WithoutTimings(ReadText(dir / "two" / "results.csv")), WithoutTimings(reference));
  EXPECT_EQ(WithoutTimings(ReadText(dir / "merged" / "results.csv")), WithoutTimings(reference));
  EXPECT_EQ(WithoutCosts(ReadText(dir / "two" / "results.md")),
            WithoutCosts(ReadText(dir / "one" / "results.md")));
  EXPECT_EQ(WithoutCosts(ReadText(dir / "merged" / "results.md")),
            WithoutCosts(ReadText(dir / "one" / "results.md")));
  // a shard holds every third run
  const std::string shard2 = ReadText(dir / "shard2" / "results.csv");
  EXPECT_EQ(std::count(shard2.begin(), shard2.end(), '\n'), 1 + 3);
  // the table ranks by the cost integral with ratios against unoptimized
  const std::string md = ReadText(dir / "one" / "results.md");
  EXPECT_NE(md.find("### example2, floating"), std::string::npos) << md;
  EXPECT_NE(md.find("| unoptimized | ok |"), std::string::npos) << md;

  // a merge missing a shard says which runs are missing
  CliResult partial =
      RunCli("bench --merge " + (dir / "shard1").string() + " --out " + (dir / "partial").string());
  EXPECT_EQ(partial.status, 2) << partial.output;
  EXPECT_NE(partial.output.find("in no shard"), std::string::npos) << partial.output;
  // shards of another bench are refused
  CliResult other = RunCli("bench --merge " + (dir / "shard1").string() + " " +
                           (dir / "one").string() + " --out " + (dir / "other").string());
  EXPECT_EQ(other.status, 2) << other.output;
}

// Realism's seeds: a `seed` sweep axis; the same seed gives a byte-identical log whatever --jobs,
// and two seeds give two logs.
TEST(BenchTest, SeedsGiveTheSameLogsWhateverJobs) {
  fs::path dir = TempDir("seeds");
  const std::string bench =
      "bench example1 --planners unoptimized,base-actuators --bases mounted --no-figures "
      "--set 'realism.preset=\"flight\"' --sweep 'seed=[1, 2]'";
  CliResult one = RunCli(bench + " --jobs 1 --out " + (dir / "one").string());
  ASSERT_EQ(one.status, 0) << one.output;
  CliResult two = RunCli(bench + " --jobs 2 --out " + (dir / "two").string());
  ASSERT_EQ(two.status, 0) << two.output;
  int logs = 0;
  for (const auto& run : fs::directory_iterator(dir / "one" / "runs")) {
    const fs::path log = run.path() / "log.csv";
    const std::string text = ReadText(log);
    ASSERT_NE(text.find("sensed_fx"), std::string::npos) << log;
    EXPECT_EQ(ReadText(dir / "two" / "runs" / run.path().filename() / "log.csv"), text) << log;
    ++logs;
  }
  EXPECT_EQ(logs, 4);
  const std::string results = ReadText(dir / "one" / "results.csv");
  EXPECT_NE(results.find("realism.seed=1"), std::string::npos) << results;
  // the two seeds of a planner differ
  std::vector<std::string> seed_logs;
  for (const auto& run : fs::directory_iterator(dir / "one" / "runs")) {
    if (run.path().filename().string().find("unoptimized") != std::string::npos) {
      seed_logs.push_back(ReadText(run.path() / "log.csv"));
    }
  }
  ASSERT_EQ(seed_logs.size(), 2u);
  EXPECT_NE(seed_logs[0], seed_logs[1]);
}

// A run that fails is reported in the table (status and reason) and the others still run.
TEST(BenchTest, FailedRunIsReportedAndTheBenchGoesOn) {
  fs::path dir = TempDir("failing");
  CliResult r = RunCli(
      "bench example1 --planners unoptimized,pseudoinverse --bases mounted --no-figures "
      "--set control.kp=0 --sweep 'control.kd=[40, 3000]' --out " +
      dir.string());
  EXPECT_EQ(r.status, 1) << r.output;
  nlohmann::json rows = nlohmann::json::parse(ReadText(dir / "results.json"));
  ASSERT_EQ(rows.size(), 4u);
  int ok = 0, failed = 0;
  for (const nlohmann::json& row : rows) {
    const bool stiff = row["sweep"] == "control.kd=3000";
    EXPECT_EQ(row["status"], stiff ? "failed" : "ok") << row.dump();
    if (stiff) {
      EXPECT_FALSE(row["reason"].get<std::string>().empty());
    }
    ok += row["status"] == "ok";
    failed += row["status"] == "failed";
    EXPECT_EQ(row["point"], stiff ? 2 : 1);
  }
  EXPECT_EQ(ok, 2);
  EXPECT_EQ(failed, 2);
  const std::string md = ReadText(dir / "results.md");
  EXPECT_NE(md.find("### example1 (control.kd=3000), mounted"), std::string::npos) << md;
  EXPECT_NE(md.find("| - | unoptimized | failed: "), std::string::npos) << md;
  EXPECT_TRUE(fs::exists(dir / "runs" / "example1-p2-unoptimized-mounted" / "summary.json"));
}

// A scenario's own [sweep] table, a command-line axis making a grid, and figures.
TEST(BenchTest, ScenarioSweepGridAndFigures) {
  fs::path dir = TempDir("sweep");
  {
    std::string text = ReadText(fs::path(BASEREACT_DATA_DIR) / "scenarios" / "example1.toml");
    std::ofstream out(dir / "swept.toml");
    out << text << "\n[sweep]\n\"plan.steps\" = [10, 20]\n";
  }
  CliResult r = RunCli("bench " + (dir / "swept.toml").string() +
                       " --planners unoptimized,pseudoinverse "
                       "--bases mounted --sweep 'task.linear_accel=[5.0, 7.0]' --out " +
                       (dir / "out").string());
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json rows = nlohmann::json::parse(ReadText(dir / "out" / "results.json"));
  ASSERT_EQ(rows.size(), 8u);  // 2 x 2 points x 2 planners
  EXPECT_EQ(rows[0]["sweep"], "plan.steps=10; task.linear_accel=5.0");
  EXPECT_EQ(rows[7]["sweep"], "plan.steps=20; task.linear_accel=7.0");
  EXPECT_EQ(rows[7]["name"], "swept-p4-pseudoinverse-mounted");
  // a slower path takes longer
  ResultRow slow = ResultRow::FromJson(rows[0]), fast = ResultRow::FromJson(rows[2]);
  ASSERT_TRUE(slow.Value("maneuver_time") && fast.Value("maneuver_time"));
  EXPECT_GT(*slow.Value("maneuver_time"), *fast.Value("maneuver_time"));
  // figures: one plot set per point and base, a time-lapse per point
  EXPECT_TRUE(fs::exists(dir / "out" / "figures" / "swept-p1-mounted" / "cost.png")) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "figures" / "swept-p4-mounted" / "reaction.svg"))
      << r.output;
  int lapses = 0;
  for (const auto& e : fs::directory_iterator(dir / "out" / "figures")) {
    lapses += e.path().filename().string().find("-timelapse-") != std::string::npos;
  }
  EXPECT_EQ(lapses, 4);
}

// Options before the scenario: each --sweep / --set takes one value, the scenario stays one.
TEST(BenchTest, OptionsBeforeTheScenario) {
  fs::path dir = TempDir("order");
  CliResult r = RunCli(
      "bench --sweep 'plan.steps=[10, 20]' --set control.kd=80 example1 --planners unoptimized "
      "--bases mounted --no-figures --out " +
      dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  nlohmann::json rows = nlohmann::json::parse(ReadText(dir / "results.json"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1]["sweep"], "plan.steps=20");
}

// A run past --timeout is killed and reported; the others run.
TEST(BenchTest, TimeoutKillsTheRunNotTheBench) {
  fs::path dir = TempDir("timeout");
  CliResult r = RunCli(
      "bench example6 --planners horizon,unoptimized --bases mounted --no-figures "
      "--set sim.hold=300 --timeout 1 --out " +  // a run of ~10 s: surely past 1 s
      dir.string());
  EXPECT_EQ(r.status, 1) << r.output;
  nlohmann::json rows = nlohmann::json::parse(ReadText(dir / "results.json"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0]["status"], "timeout") << rows[0].dump();
  EXPECT_NE(ReadText(dir / "results.md").find("timeout: killed after 1 s"), std::string::npos);
}

TEST(BenchTest, BadInputRunsNothing) {
  fs::path dir = TempDir("bad");
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {"example1 --planners nope", "nope"},
           {"example1 --bases sideways", "sideways"},
           {"example1 --shard 3/2", "--shard"},
           {"example1 --shard 0/2", "--shard"},
           {"example1 --sweep plan.steps=7", "array"},
           {"example1 --sweep 'plan.stepz=[1, 2]'", "stepz"},
           {"example1 --sweep 'plan.steps=[0, 20]'", "steps"},
           {"nosuchscenario", "nosuchscenario"},
           {"example1 example1", "share the directory"},
           {"example1 --timeout -1", "--timeout"},
       }) {
    CliResult r = RunCli("bench " + c.args + " --no-figures --out " + (dir / "out").string());
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(dir / "out" / "results.csv")) << c.args;
  }
}

}  // namespace
}  // namespace basereact
