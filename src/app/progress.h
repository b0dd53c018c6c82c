// Progress of long commands on stderr: `run` (simulated time, rate, ETA) and `bench` (runs done,
// failures, ETA). Nothing for the first kProgressDelaySeconds (short commands stay silent); then
// on a terminal one line refreshed in place every kTerminalRefreshSeconds, elsewhere (a log file,
// a pipe, Slurm) a line every kProgressLineSeconds. Stdout is left as it is.
#ifndef BASEREACT_APP_PROGRESS_H_
#define BASEREACT_APP_PROGRESS_H_

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "sim/runner.h"

namespace basereact {

inline constexpr double kProgressDelaySeconds = 3;      // wall s before the first report
inline constexpr double kTerminalRefreshSeconds = 0.5;  // wall s between refreshes on a TTY
inline constexpr double kProgressLineSeconds = 10;      // wall s between lines off a TTY

// A reporter thread printing status() on stderr (see above) until destroyed. status() is called
// on that thread, so it must read shared state safely (atomics, or its own locking).
class ProgressReporter {
 public:
  // \param[in] status the line to show (no newline), e.g. "run: t 0.5/1.8 s ..."
  // \param[in] enabled false: a reporter that prints nothing (--quiet)
  ProgressReporter(std::function<std::string()> status, bool enabled);
  ~ProgressReporter();  // stops the thread; on a TTY the line is erased
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  // Runs `print` (which writes whole lines to stdout or stderr) with the terminal's progress
  // line erased first, so the two do not mix; the line comes back at the next refresh.
  void Print(const std::function<void()>& print);

  // Wall seconds since the reporter started.
  double Elapsed() const;

 private:
  void Loop();
  void EraseLine();  // under mutex_

  std::function<std::string()> status_;
  bool enabled_, tty_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false, drawn_ = false;
  std::thread thread_;
};

// "12 s", "4 min 05 s", "2 h 03 min": a wall-time span for ETAs.
std::string Duration(double seconds);

// The simulated time a run has reached, for its progress line (a RunObserver; lock-free).
class SimClock : public RunObserver {
 public:
  void OnSample(const Sample& s) override { t_.store(s.t, std::memory_order_relaxed); }
  double t() const { return t_.load(std::memory_order_relaxed); }

 private:
  std::atomic<double> t_{-1};  // -1: no tick yet (preparing, planning)
};

// `run`'s progress line: "run: t 0.51 of 1.76 s simulated (29%) · 0.12 sim-s per s · ETA 10 s".
// \param[in] t simulated time reached (s; < 0 before the first tick)
// \param[in] duration simulated time of the whole run (s)
// \param[in] elapsed wall time so far (s)
std::string RunStatus(double t, double duration, double elapsed);

}  // namespace basereact

#endif  // BASEREACT_APP_PROGRESS_H_
