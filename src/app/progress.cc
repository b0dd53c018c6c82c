#include "app/progress.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace basereact {

ProgressReporter::ProgressReporter(std::function<std::string()> status, bool enabled)
    : status_(std::move(status)),
      enabled_(enabled),
      tty_(isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()) {
  if (enabled_) thread_ = std::thread([this] { Loop(); });
}

ProgressReporter::~ProgressReporter() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  EraseLine();
}

double ProgressReporter::Elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressReporter::EraseLine() {
  if (!drawn_) return;
  std::fputs("\r\033[K", stderr);  // carriage return, erase to the end of the line
  std::fflush(stderr);
  drawn_ = false;
}

void ProgressReporter::Print(const std::function<void()>& print) {
  std::lock_guard<std::mutex> lock(mutex_);
  EraseLine();
  print();
}

void ProgressReporter::Loop() {
  const double every = tty_ ? kTerminalRefreshSeconds : kProgressLineSeconds;
  // the first report after the delay (off a terminal: after a whole interval, at least the delay)
  double next = tty_ ? kProgressDelaySeconds : std::max(kProgressDelaySeconds, every);
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    const auto at = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(next));
    if (wake_.wait_until(lock, at, [this] { return stop_; })) return;
    const std::string line = status_();
    if (tty_) {
      std::fprintf(stderr, "\r%s\033[K", line.c_str());
      drawn_ = true;
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
    next += every;
  }
}

std::string Duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{} min {:02} s", s / 60, s % 60);
  return fmt::format("{} h {:02} min", s / 3600, (s % 3600) / 60);
}

std::string RunStatus(double t, double duration, double elapsed) {
  if (t <= 0) {
    return fmt::format("run: preparing and planning before the first tick · {} elapsed",
                       Duration(elapsed));
  }
  const double rate = t / std::max(elapsed, 1e-9);  // simulated s per wall s
  const double percent = duration > 0 ? 100 * std::min(1.0, t / duration) : 100;
  return fmt::format("run: t {:.4g} of {:.4g} s simulated ({:.0f}%) · {:.3g} sim-s per s · ETA {}",
                     t, duration, percent, rate, Duration((duration - t) / rate));
}

}  // namespace basereact
