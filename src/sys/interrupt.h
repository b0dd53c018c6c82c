// Stop requests by signal: SIGINT (Ctrl-C) and SIGTERM (kill, Slurm's time limit) end a run
// cleanly instead of killing it. The handler only records the signal; the run loop checks it
// every tick and ends the run as "interrupted" with its outputs complete, and a bench stops
// launching runs and asks the running ones to stop. A second signal of either kind kills the
// process groups of the children started with their own (sys/process.h: bench's runs), reaps
// them, and gets the default action (the process dies at once, leaving no child running).
#ifndef BASEREACT_SYS_INTERRUPT_H_
#define BASEREACT_SYS_INTERRUPT_H_

#include <csignal>
#include <stdexcept>
#include <string>

namespace basereact {

// Installs the SIGINT and SIGTERM handlers (process-wide; idempotent).
void InstallStopHandlers();

// The stop handlers for a scope, in a process that has handlers of its own (the Python module:
// Ctrl-C stops a run or bench as on the command line, then Python's handler is back): installs
// them and forgets any earlier stop request; on destruction restores the SIGINT and SIGTERM
// handlers that were there and forgets the stop request again. Not reentrant (one at a time).
class ScopedStopHandlers {
 public:
  ScopedStopHandlers();
  ~ScopedStopHandlers();
  ScopedStopHandlers(const ScopedStopHandlers&) = delete;
  ScopedStopHandlers& operator=(const ScopedStopHandlers&) = delete;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

// The signal whose stop was requested (SIGINT, SIGTERM), or 0.
int StopSignal();

// Records a stop request as the handler does (tests, and commands that stop themselves).
void RequestStop(int signal);

// Forgets a stop request (tests).
void ClearStop();

// "SIGINT", "SIGTERM", or "signal N".
std::string SignalName(int signal);

// Thrown by commands that run several things in turn (reproduce, compare) when a stop was
// requested, after the run in progress ended; the CLI exits with InterruptedExitStatus.
struct Interrupted : std::runtime_error {
  explicit Interrupted(int signal)
      : std::runtime_error("interrupted by " + SignalName(signal)), signal(signal) {}
  int signal;
};

// Throws Interrupted when a stop was requested.
inline void ThrowIfStopped() {
  if (int signal = StopSignal()) throw Interrupted(signal);
}

// The exit status of a process stopped by `signal`: 128 + signal, the shells' convention.
inline int InterruptedExitStatus(int signal) { return 128 + signal; }

}  // namespace basereact

#endif  // BASEREACT_SYS_INTERRUPT_H_
