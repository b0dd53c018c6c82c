#include "sys/interrupt.h"

#include <atomic>
#include <csignal>
#include <cstring>

#include "sys/process.h"

namespace basereact {
namespace {

std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the handler needs a lock-free flag");

extern "C" void OnStopSignal(int signal) {
  // async-signal-safe: atomics, kill, waitpid, signal, raise
  int expected = 0;
  if (g_stop_signal.compare_exchange_strong(expected, signal)) return;  // the first: a stop
  // the second of either kind: the children's process groups are killed and reaped, then this
  // process dies of the signal as it would without the handler
  KillChildGroups();
  std::signal(signal, SIG_DFL);
  raise(signal);
}

}  // namespace

void InstallStopHandlers() {
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: blocking calls return EINTR and look at the flag
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

ScopedStopHandlers::ScopedStopHandlers() {
  sigaction(SIGINT, nullptr, &previous_int_);
  sigaction(SIGTERM, nullptr, &previous_term_);
  ClearStop();
  InstallStopHandlers();
}

ScopedStopHandlers::~ScopedStopHandlers() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
  ClearStop();
}

int StopSignal() { return g_stop_signal.load(); }

void RequestStop(int signal) { g_stop_signal.store(signal); }

void ClearStop() { g_stop_signal.store(0); }

std::string SignalName(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "signal " + std::to_string(signal);
  }
}

}  // namespace basereact
