// `basereact bench --seeds N` as a user runs it: one seed is the plain bench; N seeds give N runs
// per planner, decimated logs with exact summaries, distributions that match the runs, and the
// same tables whatever the sharding or a resume.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "io/distributions.h"
#include "io/results.h"
#include "tests/cli_util.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) { return FreshDir("basereact_mc_test_", name); }

// The lines of `text`.
long Lines(const std::string& text) { return std::count(text.begin(), text.end(), '\n'); }

TEST(MonteCarloTest, OneSeedIsThePlainBench) {
  const fs::path dir = TempDir("one");
  const std::string bench =
      "bench example1 --planners unoptimized,rns --bases mounted --no-figures --jobs 2 --out ";
  CliResult plain = RunCli(bench + (dir / "plain").string());
  ASSERT_EQ(plain.status, 0) << plain.output;
  CliResult one = RunCli(bench + (dir / "one").string() + " --seeds 1");
  ASSERT_EQ(one.status, 0) << one.output;
  EXPECT_EQ(WithoutTimings(ReadText(dir / "one" / "results.csv")),
            WithoutTimings(ReadText(dir / "plain" / "results.csv")));
  EXPECT_EQ(WithoutCosts(ReadText(dir / "one" / "results.md")),
            WithoutCosts(ReadText(dir / "plain" / "results.md")));
  EXPECT_FALSE(fs::exists(dir / "one" / "distributions.csv"));
}

const char* kFlight =
    "bench example1 --planners unoptimized,rns,base-actuators --bases mounted --seeds 3 "
    "--set 'realism.preset=\"flight\"' --jobs 2";

// Three seeds: 3 runs per planner named -s<seed>, distributions that are those of the runs,
// decimated logs whose summaries equal a full-log run's, a disk estimate, seeds counted.
TEST(MonteCarloTest, SeedsGiveDistributionsOfTheirRuns) {
  const fs::path dir = TempDir("seeds");
  CliResult r = RunCli(std::string(kFlight) + " --out " + (dir / "mc").string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("bench: 9 runs (3 seeds)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("estimated disk use"), std::string::npos) << r.output;
  // seeds run one after the other: the first is done before the last has started
  EXPECT_LT(r.output.find("seeds 1/3 done"), r.output.find("example1-s2-"));
  EXPECT_NE(r.output.find("seeds 3/3 done"), std::string::npos) << r.output;
  for (long seed : {0, 1, 2}) {
    EXPECT_TRUE(
        fs::exists(dir / "mc" / "runs" / ("example1-s" + std::to_string(seed) + "-rns-mounted") /
                   "summary.json"));
  }
  // the distributions are those of results.json's rows
  std::vector<ResultRow> rows;
  for (const nlohmann::json& j : nlohmann::json::parse(ReadText(dir / "mc" / "results.json"))) {
    rows.push_back(ResultRow::FromJson(j));
  }
  ASSERT_EQ(rows.size(), 9u);
  std::map<std::string, std::vector<double>> g;
  for (const ResultRow& row : rows) {
    ASSERT_TRUE(row.seed.has_value()) << row.name;
    ASSERT_EQ(row.status, "ok") << row.name;
    g[row.planner].push_back(*row.Value("cost_integral"));
  }
  for (auto& [planner, values] : g) {
    std::sort(values.begin(), values.end());
    // median of three is the middle one; p90 lies 0.8 of the way from the middle to the top
    const std::string line = fmt::format("example1,0,,mounted,{},3,3,0,", planner);
    const std::string csv = ReadText(dir / "mc" / "distributions.csv");
    const size_t at = csv.find(line);
    ASSERT_NE(at, std::string::npos) << csv;
    std::stringstream fields(csv.substr(at, csv.find('\n', at) - at));
    std::vector<std::string> f;
    for (std::string x; std::getline(fields, x, ',');) f.push_back(x);
    EXPECT_DOUBLE_EQ(std::stod(f[9]), values[1]) << planner;
    EXPECT_NEAR(std::stod(f[10]), values[1] + 0.8 * (values[2] - values[1]), 1e-9 * values[2]);
    EXPECT_DOUBLE_EQ(std::stod(f[11]), values[2]) << planner;
  }
  const std::string md = ReadText(dir / "mc" / "results.md");
  EXPECT_NE(md.find("### example1, mounted — 3 seeds"), std::string::npos) << md;

  // the log is every 10th tick; the summary is the full-rate one (a full-log run of seed 1)
  const fs::path run = dir / "mc" / "runs" / "example1-s1-rns-mounted";
  const nlohmann::json summary = nlohmann::json::parse(ReadText(run / "summary.json"));
  const long steps = summary.at("sim_steps");
  // the header, ticks 0, 10, 20, ... and the last one
  EXPECT_EQ(Lines(ReadText(run / "log.csv")), 1 + steps / 10 + 1 + (steps % 10 != 0)) << steps;
  CliResult full = RunCli(
      "run example1 --planner rns --base mounted --quiet --set "
      "'realism.preset=\"flight\"' --set realism.seed=1 --out " +
      (dir / "full").string());
  ASSERT_EQ(full.status, 0) << full.output;
  EXPECT_EQ(Lines(ReadText(dir / "full" / "log.csv")), 1 + steps + 1);
  nlohmann::json full_summary = nlohmann::json::parse(ReadText(dir / "full" / "summary.json"));
  EXPECT_EQ(SummaryWithoutTimings(summary), SummaryWithoutTimings(full_summary));
}

// Shards split the seeds too and merge into the unsharded tables; --resume reuses every run.
TEST(MonteCarloTest, ShardsAndResumeAcrossSeeds) {
  const fs::path dir = TempDir("shards");
  const std::string bench =
      "bench example1 --planners unoptimized,pseudoinverse --bases mounted --seeds 3 "
      "--set 'realism.preset=\"flight\"' --no-figures --jobs 2 --out ";
  CliResult whole = RunCli(bench + (dir / "whole").string());
  ASSERT_EQ(whole.status, 0) << whole.output;
  for (const char* shard : {"1/2", "2/2"}) {
    CliResult s =
        RunCli(bench + (dir / (std::string("shard") + shard[0])).string() + " --shard " + shard);
    ASSERT_EQ(s.status, 0) << s.output;
  }
  CliResult merged =
      RunCli("bench --merge " + (dir / "shard1").string() + " " + (dir / "shard2").string() +
             " --no-figures --out " + (dir / "merged").string());
  ASSERT_EQ(merged.status, 0) << merged.output;
  EXPECT_EQ(Lines(ReadText(dir / "shard1" / "results.csv")), 1 + 3);
  EXPECT_EQ(WithoutTimings(ReadText(dir / "merged" / "results.csv")),
            WithoutTimings(ReadText(dir / "whole" / "results.csv")));
  EXPECT_EQ(ReadText(dir / "merged" / "distributions.csv"),
            ReadText(dir / "whole" / "distributions.csv"));
  EXPECT_EQ(WithoutCosts(ReadText(dir / "merged" / "results.md")),
            WithoutCosts(ReadText(dir / "whole" / "results.md")));

  CliResult resumed = RunCli(bench + (dir / "whole").string() + " --resume");
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("bench: 6 runs reused"), std::string::npos) << resumed.output;
}

TEST(MonteCarloTest, BadSeedsRunNothing) {
  const fs::path dir = TempDir("bad");
  CliResult zero = RunCli("bench example1 --seeds 0 --out " + dir.string());
  EXPECT_EQ(zero.status, 2) << zero.output;
  CliResult both = RunCli("bench example1 --seeds 2 --sweep 'seed=[1, 2]' --out " + dir.string());
  EXPECT_EQ(both.status, 2) << both.output;
  EXPECT_NE(both.output.find("--seeds and a seed sweep axis"), std::string::npos) << both.output;
  EXPECT_FALSE(fs::exists(dir / "runs"));
}

}  // namespace
}  // namespace basereact
