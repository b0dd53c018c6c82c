// Long runs through the CLI (docs/running.md): progress on a terminal and off one, the disk
// estimate's refusal, one writer per directory, no orphans of a bench killed twice, and stops
// honoured inside a long planning call. Every test spawns build/basereact as a user would. No timed
// assertions: waits have generous bounds (a run that should stop within a second gets 20 s).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/child_process.h"
#include "tests/cli_util.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

fs::path TempDir(const std::string& name) { return FreshDir("basereact_long_runs_", name); }

nlohmann::json ReadJson(const fs::path& path) { return nlohmann::json::parse(ReadText(path)); }

// A run that takes minutes on any machine: example1's 0.76-s maneuver and a 10-s hold at a 1-us
// tick (10.8 million ticks; the planner's plans of 38k knots each), its log decimated to stay
// small (11k rows). The tests stop it.
const std::vector<std::string> kLongRun = {"run",   "example1",    "--set", "sim.dt=1e-6",
                                           "--set", "sim.hold=10", "--set", "sim.log_every=1000"};

std::vector<std::string> With(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

// Waits until `ready()` (at most `seconds`).
template <typename Ready>
bool WaitUntil(Ready ready, double seconds) {
  for (auto end = Clock::now() + std::chrono::duration<double>(seconds); Clock::now() < end;) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return ready();
}

bool Contains(const fs::path& file, const std::string& text) {
  return fs::exists(file) && ReadText(file).find(text) != std::string::npos;
}

// The state letter of process `pid` in /proc (R, S, D, Z, ...), or 0 when it is gone.
char ProcessState(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  const size_t paren = text.rfind(')');
  return paren == std::string::npos || paren + 2 >= text.size() ? 0 : text[paren + 2];
}

// The pids whose parent is `parent` (from /proc/*/stat).
std::vector<pid_t> ChildrenOf(pid_t parent) {
  std::vector<pid_t> children;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const size_t paren = text.rfind(')');
    if (paren == std::string::npos) continue;
    std::istringstream rest(text.substr(paren + 2));
    char state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) children.push_back(std::stoi(name));
  }
  return children;
}

TEST(LongRunsTest, ProgressOnATerminalIsOneRefreshedLine) {
  const fs::path dir = TempDir("tty");
  TerminalRun r = RunOnTerminal(With(kLongRun, {"--out", (dir / "run").string()}), "ETA", 120);
  if (!r.no_terminal.empty()) GTEST_SKIP() << r.no_terminal;
  ASSERT_EQ(r.error, "");
  EXPECT_EQ(r.status, 128 + SIGTERM) << r.output;
  // a carriage return before the line, erased to its end: redrawn in place
  EXPECT_NE(r.output.find("\rrun: t "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sim-s per s · ETA"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\033[K"), std::string::npos) << r.output;
  // the usual one-line result still comes
  EXPECT_NE(r.output.find("example1 pseudoinverse mounted: INTERRUPTED"), std::string::npos)
      << r.output;

  // --quiet: no progress in the same time (the run is stopped well after the progress delay,
  // kProgressDelaySeconds = 3 s)
  TerminalRun quiet = RunOnTerminal(With(kLongRun, {"--quiet", "--out", (dir / "quiet").string()}),
                                    "never printed", 6);
  ASSERT_EQ(quiet.no_terminal + quiet.error, "");
  EXPECT_EQ(quiet.status, 128 + SIGTERM) << quiet.output;
  EXPECT_EQ(quiet.output.find("run: t "), std::string::npos) << quiet.output;
  EXPECT_EQ(quiet.output.find("ETA"), std::string::npos) << quiet.output;
}

TEST(LongRunsTest, ProgressOffATerminalIsALineEveryTenSeconds) {
  const fs::path dir = TempDir("log");
  const Child run = SpawnCli(With(kLongRun, {"--out", (dir / "run").string()}),
                             Writing(dir / "stdout.txt", dir / "stderr.txt"));
  ASSERT_TRUE(run.started()) << run.error;
  // the first line after kProgressLineSeconds = 10 s
  const bool printed = WaitUntil([&] { return Contains(dir / "stderr.txt", "ETA"); }, 120);
  Signal(run, SIGTERM);
  EXPECT_EQ(WaitExit(run), 128 + SIGTERM);
  ASSERT_TRUE(printed) << ReadText(dir / "stderr.txt");
  const std::string err = ReadText(dir / "stderr.txt");
  EXPECT_EQ(err.rfind("run: t ", 0), 0u) << err;        // a whole line, from the start
  EXPECT_EQ(err.find('\r'), std::string::npos) << err;  // no terminal control off a terminal
  EXPECT_EQ(err.find("\033["), std::string::npos) << err;
  EXPECT_NE(err.find("s simulated ("), std::string::npos) << err;
  // stdout holds the result line only
  const std::string out = ReadText(dir / "stdout.txt");
  EXPECT_EQ(out.rfind("example1 pseudoinverse mounted: INTERRUPTED", 0), 0u) << out;
}

TEST(LongRunsTest, RunsBeyondTheDiskLimitAreRefusedBeforeWriting) {
  const fs::path dir = TempDir("size");
  // a 10-ns tick: 76 million ticks, ~53 GB of log (the 1-ns tick would be 10 times more)
  CliResult run = RunCli("run example1 --set sim.dt=1e-8 --out " + (dir / "run").string());
  EXPECT_EQ(run.status, 2) << run.output;
  EXPECT_NE(run.output.find("sim.log_every="), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("--max-log-mb 1024"), std::string::npos) << run.output;
  EXPECT_FALSE(fs::exists(dir / "run"));
  // the remedy it names fits
  const size_t at = run.output.find("sim.log_every=");
  const std::string every = run.output.substr(at, run.output.find(' ', at) - at);
  CliResult refused_again = RunCli("run example1 --set sim.dt=1e-8 --set " + every +
                                   " --max-log-mb 0.001 --out " + (dir / "run").string());
  EXPECT_EQ(refused_again.status, 2) << refused_again.output;  // a tiny limit still refuses
  EXPECT_FALSE(fs::exists(dir / "run"));

  // bench: the whole matrix (two runs of ~530 MB each at a 0.1-us tick with every 10th logged)
  CliResult bench = RunCli(
      "bench example1 example2 --planners pseudoinverse --bases mounted --no-figures "
      "--set sim.dt=1e-7 --set sim.log_every=10 --out " +
      (dir / "bench").string());
  EXPECT_EQ(bench.status, 2) << bench.output;
  EXPECT_NE(bench.output.find("sim.log_every"), std::string::npos) << bench.output;
  EXPECT_NE(bench.output.find("--max-log-mb"), std::string::npos) << bench.output;
  EXPECT_FALSE(fs::exists(dir / "bench"));
}

TEST(LongRunsTest, ASecondWriterOfADirectoryIsRefused) {
  const fs::path dir = TempDir("lock");
  const fs::path out = dir / "same";
  const Child first = SpawnCli(With(kLongRun, {"--out", out.string()}), Writing(dir / "first.txt"));
  ASSERT_TRUE(first.started()) << first.error;
  ASSERT_TRUE(WaitUntil([&] { return fs::exists(out / "log.csv"); }, 60))
      << ReadText(dir / "first.txt");
  const std::string scenario = ReadText(out / "scenario.toml");
  CliResult second = RunCli("run example1 --out " + out.string());
  EXPECT_EQ(second.status, 2) << second.output;
  EXPECT_NE(second.output.find(out.string() + " is in use"), std::string::npos) << second.output;
  EXPECT_NE(second.output.find("pid " + std::to_string(first.pid)), std::string::npos)
      << second.output;
  CliResult bench = RunCli(
      "bench example1 --planners unoptimized --bases mounted --no-figures "
      "--out " +
      out.string());
  EXPECT_EQ(bench.status, 2) << bench.output;
  EXPECT_NE(bench.output.find("is in use"), std::string::npos) << bench.output;
  // the first is unharmed: its files are its own, and it ends with complete outputs
  EXPECT_EQ(ReadText(out / "scenario.toml"), scenario);
  EXPECT_FALSE(fs::exists(out / "scenario.toml.tmp"));
  Signal(first, SIGTERM);
  EXPECT_EQ(WaitExit(first), 128 + SIGTERM) << ReadText(dir / "first.txt");
  const nlohmann::json s = ReadJson(out / "summary.json");
  EXPECT_EQ(s["status"], "interrupted");
  EXPECT_EQ(s["sim_dt"], 1e-6);  // the first run's, not the second's
  const std::string log = ReadText(out / "log.csv");
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back(), '\n');
  // released when its holder ends: a new run into the directory goes
  CliResult after = RunCli("run example1 --quiet --out " + out.string());
  EXPECT_EQ(after.status, 0) << after.output;
}

TEST(LongRunsTest, ABenchKilledTwiceLeavesNoChildRunning) {
  const fs::path dir = TempDir("orphans");
  const fs::path out = dir / "bench";
  // two runs at once, each holding 3000 s after its maneuver (3 million ticks, minutes of wall
  // time): they run until killed
  const Child bench =
      SpawnCli({"bench", "example1", "example2", "--planners", "pseudoinverse", "--bases",
                "mounted", "--jobs", "2", "--no-figures", "--set", "sim.hold=3000", "--set",
                "sim.log_every=1000", "--out", out.string()},
               Writing(dir / "bench.txt"));
  ASSERT_TRUE(bench.started()) << bench.error;
  for (const char* run : {"example1-pseudoinverse-mounted", "example2-pseudoinverse-mounted"}) {
    ASSERT_TRUE(WaitUntil([&] { return fs::exists(out / "runs" / run / "log.csv"); }, 60))
        << ReadText(dir / "bench.txt");
  }
  const std::vector<pid_t> children = ChildrenOf(bench.pid);
  ASSERT_EQ(children.size(), 2u) << ReadText(dir / "bench.txt");
  for (pid_t child : children) EXPECT_EQ(getpgid(child), child);  // a group of its own
  // two signals back to back (of two kinds: a second SIGTERM still pending would merge with the
  // first): the second kills at once, before the first's stop is relayed to the runs
  Signal(bench, SIGTERM);
  Signal(bench, SIGINT);
  const int status = WaitExit(bench);  // killed by whichever came second
  EXPECT_TRUE(status == -SIGINT || status == -SIGTERM) << status << ReadText(dir / "bench.txt");
  for (pid_t child : children) {
    // gone, or a zombie waiting for init: not running (a run left going would hold for minutes)
    EXPECT_TRUE(WaitUntil(
        [&] {
          const char state = ProcessState(child);
          return state == 0 || state == 'Z';
        },
        20))
        << "child " << child << " still running, state " << ProcessState(child);
  }
}

TEST(LongRunsTest, SigtermDuringALongPlanningCallEndsTheRun) {
  const fs::path dir = TempDir("planning");
  const fs::path out = dir / "run";
  // a 10-ns tick: the planner's first call plans 3.8 million knots (about a minute unstopped)
  const Child run = SpawnCli({"run", "example1", "--set", "sim.dt=1e-8", "--set",
                              "sim.log_every=100000000", "--out", out.string()},
                             Writing(dir / "run.txt"));
  ASSERT_TRUE(run.started()) << run.error;
  ASSERT_TRUE(WaitUntil([&] { return fs::exists(out / "log.csv"); }, 60))
      << ReadText(dir / "run.txt");
  std::this_thread::sleep_for(std::chrono::seconds(1));  // inside the first planning call
  const auto sent = Clock::now();
  Signal(run, SIGTERM);
  const bool ended = WaitUntil([&] { return ProcessState(run.pid) == 'Z'; }, 20);
  const double latency = std::chrono::duration<double>(Clock::now() - sent).count();
  if (!ended) Signal(run, SIGKILL);
  EXPECT_EQ(WaitExit(run), 128 + SIGTERM) << ReadText(dir / "run.txt");
  ASSERT_TRUE(ended) << "still planning 20 s after SIGTERM";
  std::cout << "stop latency in planning: " << latency << " s\n";
  const nlohmann::json s = ReadJson(out / "summary.json");
  EXPECT_EQ(s["status"], "interrupted");
  EXPECT_NE(
      s["reason"].get<std::string>().find("interrupted by SIGTERM at t = 0.0000 s (planning)"),
      std::string::npos)
      << s["reason"];
  const std::string log = ReadText(out / "log.csv");
  EXPECT_EQ(log.rfind("t,", 0), 0u) << log.substr(0, 200);  // a header: a valid, empty log
  EXPECT_EQ(log.back(), '\n');
}

}  // namespace
}  // namespace basereact
