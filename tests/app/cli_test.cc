// The command line as a user runs it: files written, documented CSV schema, exit statuses.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "io/log_reader.h"
#include "io/scenario.h"
#include "model/arm.h"
#include "model/reaction.h"
#include "planners/planners.h"
#include "render/image.h"
#include "sys/errors.h"
#include "tests/cli_util.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

fs::path TempDir(const std::string& name) { return FreshDir("basereact_cli_test_", name); }

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

std::vector<std::vector<std::string>> ReadCsv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) rows.push_back(SplitCsv(line));
  return rows;
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The documented schema (docs/outputs.md, log.csv) for a 3-joint arm.
std::vector<std::string> DocumentedColumns(bool floating) {
  std::vector<std::string> c = {"t",     "q_j1",   "q_j2",   "q_j3",   "qd_j1", "qd_j2",
                                "qd_j3", "qdd_j1", "qdd_j2", "qdd_j3", "fx",    "fy",
                                "fz",    "mx",     "my",     "mz"};
  if (floating) {
    for (const char* n : {"base_x", "base_y", "base_z", "base_rx", "base_ry", "base_rz", "base_ax",
                          "base_ay", "base_az", "base_alx", "base_aly", "base_alz"}) {
      c.push_back(n);
    }
  }
  for (const char* n : {"ee_x", "ee_y", "ee_z", "ee_ref_x", "ee_ref_y", "ee_ref_z", "ee_ax",
                        "ee_ay", "ee_az", "ee_ref_ax", "ee_ref_ay", "ee_ref_az", "path_err",
                        "ori_err", "cost", "qref_j1", "qref_j2", "qref_j3", "step_end"}) {
    c.push_back(n);
  }
  return c;
}

TEST(CliTest, RunWritesDocumentedFiles) {
  for (const char* base : {"mounted", "floating"}) {
    fs::path out = TempDir(std::string("run_") + base);
    CliResult r = RunCli(std::string("run example1 --planner unoptimized --base ") + base +
                         " --out " + out.string());
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("example1 unoptimized"), std::string::npos);

    // log.csv: the documented columns, then the planner's diagnostics
    auto rows = ReadCsv(out / "log.csv");
    ASSERT_GT(rows.size(), 700u);
    std::vector<std::string> expected = DocumentedColumns(std::string(base) == "floating");
    ASSERT_GE(rows[0].size(), expected.size());
    EXPECT_EQ(std::vector<std::string>(rows[0].begin(), rows[0].begin() + expected.size()),
              expected);
    EXPECT_EQ(rows[0].back(), "sigma_min");
    for (const auto& row : rows) ASSERT_EQ(row.size(), rows[0].size());

    // summary.json
    nlohmann::json s = ReadJson(out / "summary.json");
    for (const char* key : {"scenario",
                            "model",
                            "planner",
                            "base",
                            "status",
                            "mujoco_version",
                            "git_sha",
                            "sim_dt",
                            "plan_steps",
                            "duration_s",
                            "peak_force",
                            "peak_moment",
                            "rms_force",
                            "rms_moment",
                            "cost_integral",
                            "cost_step_sum",
                            "max_path_err",
                            "max_ori_err",
                            "plan_time_per_step_us",
                            "sim_steps_per_s"}) {
      EXPECT_TRUE(s.contains(key)) << key;
    }
    EXPECT_EQ(s["status"], "ok");
    EXPECT_EQ(s["mujoco_version"], "2.2.2");
    EXPECT_EQ(s["base"], base);
    EXPECT_GT(s["peak_force"].get<double>(), 1.0);

    // model.xml replays: it loads and is the model that ran
    ModelPtr m = LoadModel(out / "model.xml");
    EXPECT_EQ(m->opt.timestep, 0.001);
    EXPECT_EQ(m->opt.gravity[0] + m->opt.gravity[1] + m->opt.gravity[2], 0.0);
    // and so does the effective scenario
    CliResult replay = RunCli("run " + (out / "scenario.toml").string() + " --quiet --out " +
                              (out / "replay").string());
    EXPECT_EQ(replay.status, 0) << replay.output;
    EXPECT_EQ(ReadJson(out / "replay" / "summary.json")["cost_integral"], s["cost_integral"]);
  }
}

// `global` writes its convergence log next to log.csv (and a planner that does not search leaves
// none behind in the same directory); summary.json has the search's totals.
TEST(CliTest, GlobalWritesItsConvergence) {
  fs::path out = TempDir("convergence");
  ASSERT_EQ(RunCli("run example2 --planner global --out " + out.string()).status, 0);
  RunLog log = ReadRunLog(out / "convergence.csv");
  EXPECT_EQ(log.columns,
            (std::vector<std::string>{"plan_time", "stage", "iteration", "evals", "cost",
                                      "best_cost", "gradient_norm", "wall_s"}));
  ASSERT_GE(log.rows.size(), 3u);
  nlohmann::json summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  const nlohmann::json& info = summary["planner_info"];
  const int evals = log.Require("evals"), cost = log.Require("cost"),
            best = log.Require("best_cost");
  EXPECT_EQ(log.rows.size(), std::stoul(info["iterations"].get<std::string>()) + 2);
  EXPECT_EQ(log.rows.back()[evals], std::stod(info["evals"].get<std::string>()));
  EXPECT_NEAR(log.rows.back()[cost], std::stod(info["predicted_cost"].get<std::string>()),
              1e-5 * log.rows.back()[cost]);
  EXPECT_LT(log.rows.back()[best], log.rows.front()[cost]);
  ASSERT_EQ(RunCli("run example2 --planner horizon --out " + out.string()).status, 0);
  EXPECT_FALSE(fs::exists(out / "convergence.csv"));
}

// The logged tip acceleration (MuJoCo's, mj_objectAcceleration) is the second time derivative
// of the logged tip position, and follows the desired one (the path's), on both bases.
TEST(CliTest, LoggedTipAccelerationIsTheTipsMotion) {
  for (const char* base : {"mounted", "floating"}) {
    fs::path out = TempDir(std::string("tip_acc_") + base);
    ASSERT_EQ(RunCli(std::string("run example1 --planner pseudoinverse --base ") + base +
                     " --out " + out.string())
                  .status,
              0);
    RunLog log = ReadRunLog(out / "log.csv");
    const int t = log.Require("t"), p = log.Require("ee_x"), a = log.Require("ee_ax"),
              ref = log.Require("ee_ref_ax");
    double peak = 0, fd_err = 0, track_err = 0;
    for (size_t r = 1; r + 1 < log.rows.size(); ++r) {
      const std::vector<double>&prev = log.rows[r - 1], &row = log.rows[r], &next = log.rows[r + 1];
      const double h = row[t] - prev[t];
      ASSERT_NEAR(next[t] - row[t], h, 1e-9);
      Eigen::Vector3d fd, logged, desired;
      for (int i = 0; i < 3; ++i) {
        fd(i) = (next[p + i] - 2 * row[p + i] + prev[p + i]) / (h * h);
        logged(i) = row[a + i];
        desired(i) = row[ref + i];
      }
      peak = std::max(peak, desired.norm());
      fd_err = std::max(fd_err, (fd - logged).norm());
      track_err = std::max(track_err, (desired - logged).norm());
    }
    EXPECT_NEAR(peak, 7.0, 0.01) << base;  // example 1: a_max = 7 m/s^2
    EXPECT_LT(fd_err, 0.02 * peak) << base;
    EXPECT_LT(track_err, 0.05 * peak) << base;
    std::cout << base << ": peak " << peak << " m/s^2, |fd - logged| <= " << fd_err
              << ", |desired - logged| <= " << track_err << "\n";
  }
}

// The logged reaction equals the momentum balance of the logged motion (mounted: the CSV's q,
// qd, qdd are the whole state), to 1e-6 relative.
TEST(CliTest, LoggedReactionMatchesLoggedMotion) {
  fs::path out = TempDir("logged");
  ASSERT_EQ(RunCli("run example3 --out " + out.string()).status, 0);
  ModelPtr m = LoadModel(out / "model.xml");
  ArmIndex arm = IndexArm(m.get());
  DataPtr scratch = MakeData(m.get());
  auto rows = ReadCsv(out / "log.csv");
  const int n = arm.n();
  double peak = 0, worst = 0;
  for (size_t r = 1; r < rows.size(); r += 7) {
    std::vector<double> v;
    for (const std::string& cell : rows[r]) v.push_back(std::stod(cell));
    std::vector<double> q(v.begin() + 1, v.begin() + 1 + n),
        qd(v.begin() + 1 + n, v.begin() + 1 + 2 * n),
        qdd(v.begin() + 1 + 2 * n, v.begin() + 1 + 3 * n);
    Wrench w = ReactionFromMomentum(m.get(), scratch.get(), arm, q.data(), qd.data(), qdd.data());
    Eigen::Vector3d f(v[1 + 3 * n], v[2 + 3 * n], v[3 + 3 * n]);
    Eigen::Vector3d mo(v[4 + 3 * n], v[5 + 3 * n], v[6 + 3 * n]);
    peak = std::max(peak, f.norm() + mo.norm());
    worst = std::max({worst, (w.force - f).norm(), (w.moment - mo).norm()});
  }
  EXPECT_GT(peak, 1.0);
  EXPECT_LT(worst, 1e-6 * peak);
}

TEST(CliTest, ListAndHelp) {
  CliResult list = RunCli("list");
  EXPECT_EQ(list.status, 0);
  for (const char* word :
       {"example1", "example6", "unoptimized", "pseudoinverse", "mounted", "floating"}) {
    EXPECT_NE(list.output.find(word), std::string::npos) << word;
  }
  EXPECT_EQ(RunCli("--help").status, 0);
  EXPECT_EQ(RunCli("run --help").status, 0);
  EXPECT_EQ(RunCli("list --help").status, 0);
}

// `list --json`: the planner list a program reads (the report generators), the registry's own
// order and flags, nothing else in its output.
TEST(CliTest, ListAsJsonIsTheRegistry) {
  CliResult list = RunCli("list --json");
  ASSERT_EQ(list.status, 0) << list.output;
  const nlohmann::json j = nlohmann::json::parse(list.output);
  std::vector<std::string> planners;
  for (const nlohmann::json& p : j["planners"]) {
    planners.push_back(p["name"]);
    EXPECT_EQ(p["compensated"].get<bool>(), FindPlanner(p["name"]).compensated()) << p["name"];
  }
  std::vector<std::string> registry;
  for (const PlannerEntry& e : PlannerList()) registry.push_back(e.name);
  EXPECT_EQ(planners, registry);
  ASSERT_EQ(j["scenarios"].size(), BuiltinScenarios().size());
  EXPECT_EQ(j["scenarios"][0]["name"], "example1");
  EXPECT_EQ(j["bases"], nlohmann::json({"mounted", "floating", "station"}));
  EXPECT_FALSE(j["robots"].empty());
  EXPECT_GT(j["robots"][0]["joints"].get<int>(), 0);
}

TEST(CliTest, BadInputExitsWithTwo) {
  fs::path dir = TempDir("bad");
  struct Case {
    std::string args, message;
  };
  std::ofstream(dir / "broken.toml") << "arm = [\n";
  std::ofstream(dir / "bad.xml") << "<mujoco><worldbody><body name='base'><geom size='x'/></body>";
  std::ifstream in(SourcePath("scenarios/example1.toml"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir / "bad_model.toml") << "model = \"bad.xml\"\n" << text;
  std::vector<Case> cases = {
      {"run example9", "unknown scenario 'example9'"},
      {"run example1 --planner magic", "unknown planner 'magic'"},
      {"run example1 --set plan.colour=red", "unknown key 'colour'"},
      {"run example1 --base orbit", "mounted, floating or station"},
      {"run " + (dir / "broken.toml").string(), "broken.toml:"},
      {"run " + (dir / "bad_model.toml").string(), "bad.xml"},
      {"run", "scenario is required"},
      {"fly", "subcommand"},
  };
  for (const Case& c : cases) {
    CliResult r = RunCli(c.args + " --out " + (dir / "out").string());
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
}

// A run that fails keeps its partial log and a summary saying why, and exits with 1. Here the
// tracking feedback is made unstable for the 1 ms step (kd dt = 3 > 2).
TEST(CliTest, FailedRunExitsWithOne) {
  fs::path out = TempDir("failed");
  CliResult r =
      RunCli("run example1 --set control.kd=3000 --set control.kp=0 --out " + out.string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("run failed"), std::string::npos) << r.output;
  nlohmann::json s = ReadJson(out / "summary.json");
  EXPECT_EQ(s["status"], "failed");
  EXPECT_FALSE(s["reason"].get<std::string>().empty());
  auto rows = ReadCsv(out / "log.csv");
  EXPECT_GT(rows.size(), 1u);
  EXPECT_LT(rows.size(), 700u);
}

}  // namespace
}  // namespace basereact

namespace basereact {
namespace {

// `run --frames --timelapse --plots`, then `render` and `plot` on the run directory.
// `compare` is a front of `bench`: bench's results.csv (one schema, with the strategy label)
// and no figures.
TEST(CliTest, CompareIsAFrontOfBench) {
  fs::path out = TempDir("compare");
  CliResult r = RunCli(
      "compare --scenarios example1 --planners unoptimized --bases mounted "
      "--out " +
      out.string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream in(out / "results.csv");
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  const std::string columns = "id,name,scenario,point,sweep,planner,strategy,base,status,reason,";
  const std::string values =
      "0,example1-unoptimized-mounted,example1,0,,unoptimized,unoptimized,"
      "mounted,ok,,";
  EXPECT_EQ(header.rfind(columns, 0), 0u) << header;
  EXPECT_EQ(row.rfind(values, 0), 0u) << row;
  EXPECT_TRUE(fs::exists(out / "results.md"));
  EXPECT_TRUE(fs::exists(out / "runs" / "example1-unoptimized-mounted" / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "figures"));
}

TEST(CliVisualsTest, RunRenderAndPlot) {
  fs::path dir = TempDir("visuals");
  fs::path run = dir / "run one";  // a space in the path
  CliResult r = RunCli("run example1 --planner unoptimized --out '" + run.string() +
                       "' --frames --fps 10 --size 160x120 --video none --timelapse --poses 3 "
                       "--timelapse-size 320x240 --plots");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(fs::exists(run / "frames" / "000000.png")) << r.output;
  EXPECT_TRUE(fs::exists(run / "timelapse.png"));
  EXPECT_TRUE(fs::exists(run / "plots" / "cost.png"));
  EXPECT_TRUE(fs::exists(run / "plots" / "cost.svg"));
  EXPECT_EQ(ReadPng(run / "timelapse.png").width, 320);

  // render from the directory: a time-lapse at another size, frames again from the log
  fs::remove(run / "timelapse.png");
  r = RunCli("render '" + run.string() + "' --timelapse --timelapse-size 200x150 --camera oblique");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(ReadPng(run / "timelapse.png").height, 150);
  r = RunCli("render '" + run.string() + "' --frames --fps 5 --size 80x60 --video none");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(ReadPng(run / "frames" / "000000.png").width, 80);

  // plot two runs overlaid
  fs::path second = dir / "second";
  ASSERT_EQ(
      RunCli("run example1 --planner pseudoinverse --quiet --out '" + second.string() + "'").status,
      0);
  r = RunCli("plot '" + run.string() + "' '" + second.string() + "' --labels first,second --out '" +
             (dir / "overlay").string() + "'");
  ASSERT_EQ(r.status, 0) << r.output;
  std::ifstream svg(dir / "overlay" / "cost.svg");
  std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("first"), std::string::npos);
  EXPECT_NE(text.find("second"), std::string::npos);
}

TEST(CliVisualsTest, BadVisualOptionsExitWithTwo) {
  fs::path dir = TempDir("visuals_bad");
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {"run example1 --frames --size 0x10", "image size"},
           {"run example1 --frames --fps 0", "--fps"},
           {"run example1 --frames --video avi", "--video"},
           {"run example1 --frames --camera nope", "unknown camera 'nope'"},
           {"render " + dir.string(), "nothing to do"},
           {"render " + dir.string() + " --timelapse", "model.xml"},
           {"plot " + dir.string(), "log.csv"},
       }) {
    CliResult r = RunCli(c.args + " --out " + (dir / "out").string());
    if (c.args.rfind("run", 0) != 0) r = RunCli(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
  }
  // a run rejected before it starts leaves no run directory behind
  EXPECT_FALSE(fs::exists(dir / "out" / "log.csv"));
}

}  // namespace
}  // namespace basereact

namespace basereact {
namespace {

// log.csv read back: a last line without its newline is dropped even when it parses; subnormal
// numbers are numbers; a malformed row elsewhere names the line.
TEST(LogReaderTest, CutLastLineSubnormalsAndBadRows) {
  fs::path dir = TempDir("log_reader");
  {
    std::ofstream out(dir / "cut.csv");
    out << "t,x\n0,1e-310\n0.001,2\n0.002,3.1";
  }
  RunLog log = ReadRunLog(dir / "cut.csv");
  ASSERT_EQ(log.rows.size(), 2u);
  EXPECT_EQ(log.rows[0][1], 1e-310);
  EXPECT_EQ(log.Column("x")[1], 2);
  EXPECT_THROW(log.Require("y"), InputError);
  {
    std::ofstream out(dir / "bad.csv");
    out << "t,x\n0,1\n0.001,oops\n0.002,3\n";
  }
  try {
    ReadRunLog(dir / "bad.csv");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3, column x: not a number 'oops'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(ReadRunLog(dir / "missing.csv"), InputError);
}

}  // namespace
}  // namespace basereact
