// tests/child_process.{h,cc}: process creation that fails is reported with its reason, and a
// child that was never started is never signalled or waited for (kill(-1, ...) would reach every
// process the caller may signal). The failures are made for real: a per-user process limit
// (RLIMIT_NPROC, as an unprivileged user: root's is not enforced), no descriptor left for a
// pseudo-terminal (RLIMIT_NOFILE), and a mount namespace with no /dev/pts, where the suite's own
// terminal test must skip and leave a bystander process running.
#include "tests/child_process.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "tests/cli_util.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

constexpr uid_t kNobody = 65534;  // Debian's nobody and nogroup

// The failure paths run as nobody, so that a regression (a kill(-1, ...)) could reach only
// nobody's processes; as any other user it would reach all of that user's, so they are skipped.
#define SKIP_UNLESS_ROOT()                                                                    \
  if (geteuid() != 0)                                                                         \
  GTEST_SKIP() << "runs as root only: it drops to nobody, so that a regression here signals " \
                  "nobody's processes, not yours"

// In a death test's child (as root): becomes nobody (RLIMIT_NPROC binds, and a stray
// kill(-1, ...) could reach only nobody's processes), or exits 3.
void BecomeUnprivileged() {
  if (setgid(kNobody) != 0 || setuid(kNobody) != 0) {
    std::fprintf(stderr, "cannot drop privileges\n");
    std::_Exit(3);
  }
}

// A bystander of the caller's user: a process that only waits. The caller must end it.
pid_t StartBystander() {
  const pid_t pid = fork();
  if (pid == 0) {
    for (;;) pause();
  }
  return pid;
}

// True when `pid` (a child of the caller) still runs a moment from now (a signal sent to it
// just before has had 200 ms to end it): not ended, not a zombie.
bool StillRunning(pid_t pid) {
  usleep(200000);
  int status = 0;
  return pid > 0 && kill(pid, 0) == 0 && waitpid(pid, &status, WNOHANG) == 0;
}

void EndBystander(pid_t pid) {
  if (pid <= 0) return;
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
}

// In a death test's child, as an unprivileged user beside a bystander of that user (so that a
// regression reaches nobody's processes only): a child never started (pid -1, as a failed fork
// leaves it; pid 0, the caller's group) is neither signalled nor waited for. Exits 0 when so.
[[noreturn]] void SignalChildrenNeverStarted() {
  BecomeUnprivileged();
  const pid_t bystander = StartBystander();
  if (bystander < 0) std::_Exit(4);
  Child never, zero;
  zero.pid = 0;
  bool untouched = true;
  for (const Child& child : {never, zero}) {
    untouched =
        untouched && !child.started() && !Signal(child, SIGTERM) && WaitExit(child) == kNotStarted;
  }
  const bool survived = StillRunning(bystander);
  std::fprintf(stderr, "untouched %d, bystander %s\n", untouched, survived ? "running" : "ended");
  EndBystander(bystander);
  std::_Exit(untouched && survived ? 0 : 1);
}

TEST(ChildProcessTest, AChildNeverStartedIsNeitherSignalledNorWaitedFor) {
  SKIP_UNLESS_ROOT();
  EXPECT_EXIT(SignalChildrenNeverStarted(), ::testing::ExitedWithCode(0),
              "untouched 1, bystander running");
}

TEST(ChildProcessTest, AStartedChildRunsWhereAndAsItIsTold) {
  const fs::path dir = FreshDir("basereact_child_process_", "started");
  ChildOptions options;
  options.out = dir / "out.txt";
  options.cwd = dir;
  const Child child = SpawnCli({"list"}, options);
  ASSERT_TRUE(child.started()) << child.error;
  EXPECT_EQ(WaitExit(child), 0);
  EXPECT_NE(ReadText(dir / "out.txt").find("example1"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "MUJOCO_LOG.TXT"));
  // a program that is not there: it starts (fork succeeds) and exits 127, as a shell's would
  const Child missing = Spawn({(dir / "no-such-program").string()});
  ASSERT_TRUE(missing.started()) << missing.error;
  EXPECT_EQ(WaitExit(missing), 127);
}

// In a death test's child, with no process left to the user: every helper reports fork's errno
// and signals nobody; the bystander of the same user is still running afterwards. Exits 0 when
// all of that holds.
[[noreturn]] void CreateProcessesWithNoneLeft() {
  BecomeUnprivileged();
  const pid_t bystander = StartBystander();
  if (bystander < 0) std::_Exit(4);
  const rlimit none{0, 0};
  if (setrlimit(RLIMIT_NPROC, &none) != 0) std::_Exit(5);
  const Child child = SpawnCli({"list"});
  const bool reported = !child.started() && child.error.rfind("fork: ", 0) == 0;
  const bool nothing_sent = !Signal(child, SIGTERM) && WaitExit(child) == kNotStarted;
  const TerminalRun terminal = RunOnTerminal({"list"}, "never", 1);
  const bool terminal_reported =
      terminal.status == kNotStarted &&
      (terminal.error.rfind("fork: ", 0) == 0 || !terminal.no_terminal.empty());
  std::fprintf(stderr, "spawn: %s; terminal: %s%s\n", child.error.c_str(), terminal.error.c_str(),
               terminal.no_terminal.c_str());
  const bool survived = StillRunning(bystander);
  EndBystander(bystander);
  std::_Exit(reported && nothing_sent && terminal_reported && survived ? 0 : 1);
}

// In a death test's child, with no descriptor left for a pseudo-terminal: RunOnTerminal says
// there is none and starts nothing. Exits 0 when it does.
[[noreturn]] void OpenATerminalWithNoDescriptorLeft() {
  BecomeUnprivileged();
  const int lowest_free = dup(0);
  if (lowest_free < 0) std::_Exit(4);
  close(lowest_free);
  const rlimit descriptors{static_cast<rlim_t>(lowest_free), static_cast<rlim_t>(lowest_free)};
  if (setrlimit(RLIMIT_NOFILE, &descriptors) != 0) std::_Exit(5);
  const TerminalRun run = RunOnTerminal({"list"}, "never", 1);
  std::fprintf(stderr, "%s\n", run.no_terminal.c_str());
  std::_Exit(!run.no_terminal.empty() && run.status == kNotStarted ? 0 : 1);
}

TEST(ChildProcessTest, AFailedForkIsReportedAndEndsNothingElse) {
  SKIP_UNLESS_ROOT();
  EXPECT_EXIT(CreateProcessesWithNoneLeft(), ::testing::ExitedWithCode(0),
              "spawn: fork: Resource temporarily unavailable");
}

// The terminal test skips with this reason where no terminal can be had.
TEST(ChildProcessTest, NoPseudoTerminalIsReportedWithItsReason) {
  SKIP_UNLESS_ROOT();
  EXPECT_EXIT(OpenATerminalWithNoDescriptorLeft(), ::testing::ExitedWithCode(0),
              "no pseudo-terminal can be had here \\(openpty: Too many open files\\)");
}

// The case as a user met it: the suite run where /dev/pts is not mounted (here a mount
// namespace with an empty tmpfs there). The terminal test skips with its reason, and a bystander
// process of the same user survives. The nested suite runs as nobody, so that even a regression
// could reach only nobody's processes. Needs root (a mount namespace, the user change).
TEST(ChildProcessTest, WithoutDevPtsTheTerminalTestSkipsAndEndsNothingElse) {
  SKIP_UNLESS_ROOT();  // and a mount namespace without /dev/pts
  for (const char* tool : {"/usr/bin/unshare", "/usr/bin/setpriv", "/bin/sh"}) {
    if (access(tool, X_OK) != 0) GTEST_SKIP() << tool << " is not installed";
  }
  const fs::path dir = FreshDir("basereact_child_process_", "no_pts");
  fs::permissions(dir, fs::perms::all);  // nobody's temporary directory (TMPDIR below)
  const std::string suite = fs::read_symlink("/proc/self/exe").string();
  const std::string script =
      "mount -t tmpfs none /dev/pts || exit 90; "
      "exec setpriv --reuid=65534 --regid=65534 --clear-groups env TMPDIR=\"$1\" \"$0\" "
      "--gtest_filter=LongRunsTest.ProgressOnATerminalIsOneRefreshedLine";
  // the bystander: nobody's, in a group of its own, outside the nested suite
  const Child bystander = Spawn({"/usr/bin/setpriv", "--reuid=65534", "--regid=65534",
                                 "--clear-groups", "/bin/sleep", "600"});
  ASSERT_TRUE(bystander.started()) << bystander.error;
  ChildOptions options;
  options.out = dir / "suite.txt";
  const Child nested = Spawn({"/usr/bin/unshare", "--mount", "--propagation", "private", "/bin/sh",
                              "-c", script, suite, dir.string()},
                             options);
  ASSERT_TRUE(nested.started()) << nested.error;
  const int status = WaitExit(nested);
  const std::string output = ReadText(dir / "suite.txt");
  const bool survived = StillRunning(bystander.pid);
  Signal(bystander, SIGKILL);
  WaitExit(bystander);
  if (status == 90 || (status == 1 && output.find("unshare: ") == 0)) {
    GTEST_SKIP() << "no mount namespace here: " << output;
  }
  if (status == 126 || status == 127)
    GTEST_SKIP() << "nobody cannot run " << suite << ": " << output;
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("[  SKIPPED ] LongRunsTest.ProgressOnATerminalIsOneRefreshedLine"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("no pseudo-terminal can be had here (openpty: "), std::string::npos)
      << output;
  EXPECT_TRUE(survived) << "the bystander was ended";
}

}  // namespace
}  // namespace basereact
