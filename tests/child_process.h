// Child processes for the tests: the one place the suite creates, signals and waits for them.
// Every fork and pseudo-terminal is checked, and a signal or a wait is only ever addressed to a
// child that was started (pid > 0): never to pid 0 or -1, which POSIX reads as "the caller's
// group" and "every process the caller may signal". A helper that cannot start a child says why
// (the call and errno's text) and the test fails or skips with it.
#ifndef BASEREACT_TESTS_CHILD_PROCESS_H_
#define BASEREACT_TESTS_CHILD_PROCESS_H_

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace basereact {

// A process a test started, or why it could not be started.
struct Child {
  pid_t pid = -1;     // > 0 when started
  std::string error;  // when not started: the failed call and errno's text ("fork: ...")
  bool started() const { return pid > 0; }
};

// Where a child's output goes and where it runs.
struct ChildOptions {
  std::filesystem::path out;  // its stdout (empty: /dev/null)
  std::filesystem::path err;  // its stderr (empty, or the same path as `out`: with its stdout)
  std::filesystem::path cwd;  // its working directory (empty: the test's)
  bool own_group = true;      // leads a process group of its own: a signal to it is not the test's
};

// Options for a child whose stdout goes to `out` and stderr to `err` (empty: with its stdout).
inline ChildOptions Writing(const std::filesystem::path& out,
                            const std::filesystem::path& err = {}) {
  ChildOptions options;
  options.out = out;
  options.err = err;
  return options;
}

// Starts the program argv[0] (a path: no PATH lookup) with arguments argv[1..].
Child Spawn(const std::vector<std::string>& argv, const ChildOptions& options = {});

// Starts `basereact ARGS` (the CLI under test, BASEREACT_CLI).
Child SpawnCli(const std::vector<std::string>& args, const ChildOptions& options = {});

// Sends `signal` to the child's own pid. Nothing is sent, and false returned, when it was not
// started.
bool Signal(const Child& child, int signal);

// The status `WaitExit` returns for a child that was not started.
inline constexpr int kNotStarted = -1000;

// Waits for the child to end: its exit status, -signal when it died of one, kNotStarted when it
// was not started.
int WaitExit(const Child& child);

// A run of the CLI on a pseudo-terminal.
struct TerminalRun {
  std::string no_terminal;   // set when no pseudo-terminal could be had (the reason): skip
  std::string error;         // set when the terminal was there but the child could not start
  int status = kNotStarted;  // as WaitExit
  std::string output;        // everything it wrote (stdout and stderr)
};

// Runs `basereact ARGS` with a new pseudo-terminal as its controlling terminal (stdout and
// stderr), sends it SIGTERM once its output holds `until` (or after `seconds`), and returns what
// it wrote and its status.
TerminalRun RunOnTerminal(const std::vector<std::string>& args, const std::string& until,
                          double seconds);

}  // namespace basereact

#endif  // BASEREACT_TESTS_CHILD_PROCESS_H_
