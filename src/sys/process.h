// Running an external program (gnuplot, ffmpeg, a `basereact run` child of bench) without a
// shell. Low layer (src/sys): includes nothing of basereact but sys/.
#ifndef BASEREACT_SYS_PROCESS_H_
#define BASEREACT_SYS_PROCESS_H_

#include <functional>
#include <string>
#include <vector>

namespace basereact {

struct ProgramResult {
  bool found = false;      // the executable exists (PATH lookup for a bare name)
  int exit_code = -1;      // its exit status; -1 when it did not run or died of a signal
  bool timed_out = false;  // killed (SIGKILL) after the time limit
  bool cancelled = false;  // asked to stop (SIGTERM) because `cancel` returned true
  std::string output;      // its stdout and stderr, interleaved (truncated to 64 KiB)
  bool ok() const { return found && exit_code == 0; }
};

// True when `program` (a path, or a name looked up in PATH) is an executable file.
bool ProgramAvailable(const std::string& program);

// Runs argv[0] with arguments argv[1..] (posix_spawnp; no shell, so paths need no quoting),
// stdin from /dev/null, and waits for it, at most `timeout_s` seconds of wall time (0: no limit;
// then it is killed). When `cancel` (polled every 100 ms) returns true, the child gets SIGTERM
// and kGraceSeconds to exit before SIGKILL. With `own_group` the child leads a process group of
// its own (a terminal's Ctrl-C does not reach it; the parent relays stops), killed as a group
// (SIGKILL to the time limit, KillChildGroups). Safe to call from several threads at once.
ProgramResult RunProgram(const std::vector<std::string>& argv, double timeout_s = 0,
                         const std::function<bool()>& cancel = nullptr, bool own_group = false);

// SIGKILLs the process group of every child RunProgram started with `own_group` that is still
// running, and reaps them. Async-signal-safe (atomics, kill, waitpid): the stop handler's
// second signal calls it before the process dies, so that no child outlives it.
void KillChildGroups();

// The pids of the children (process-group leaders) RunProgram is running with `own_group` now.
std::vector<int> RunningChildGroups();

// Seconds a cancelled child has to exit after SIGTERM.
inline constexpr double kGraceSeconds = 30;

}  // namespace basereact

#endif  // BASEREACT_SYS_PROCESS_H_
