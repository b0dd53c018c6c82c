// Running an external program (gnuplot, ffmpeg, a `basereact run` child of bench) without a
// shell. Low layer (src/sys): includes nothing of basereact but core/errors.h.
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
// and kGraceSeconds to exit before SIGKILL. Safe to call from several threads at once.
ProgramResult RunProgram(const std::vector<std::string>& argv, double timeout_s = 0,
                         const std::function<bool()>& cancel = nullptr);

// Seconds a cancelled child has to exit after SIGTERM.
inline constexpr double kGraceSeconds = 30;

}  // namespace basereact

#endif  // BASEREACT_SYS_PROCESS_H_
