#include "sys/process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <sstream>

extern char** environ;

namespace basereact {
namespace {

// The running own-group children, for KillChildGroups (a signal handler): a fixed table of
// lock-free slots (0: free). More children at once than slots are not tracked (none of our
// commands runs that many).
constexpr int kChildSlots = 256;
std::array<std::atomic<pid_t>, kChildSlots> g_child_groups{};
static_assert(std::atomic<pid_t>::is_always_lock_free, "the handler needs lock-free slots");

int RegisterChild(pid_t pid) {
  for (int i = 0; i < kChildSlots; ++i) {
    pid_t expected = 0;
    if (g_child_groups[i].compare_exchange_strong(expected, pid)) return i;
  }
  return -1;
}

void UnregisterChild(int slot) {
  if (slot >= 0) g_child_groups[slot].store(0);
}

// Spawns argv with stdin from /dev/null and stdout + stderr into a pipe whose read end is left
// in pipe_fd[0] (its write end closed here); in a new process group when `own_group`. Returns
// the pid, -1 when no pipe could be made, -2 when the spawn failed.
pid_t SpawnPiped(const std::vector<std::string>& argv, bool own_group, int pipe_fd[2]) {
  // close-on-exec: a child spawned meanwhile by another thread must not inherit this pipe
  // (it would hold its write end open); the dup2 actions below clear the flag on 1 and 2
  if (pipe2(pipe_fd, O_CLOEXEC) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 1);
  posix_spawn_file_actions_adddup2(&actions, pipe_fd[1], 2);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[0]);
  posix_spawn_file_actions_addclose(&actions, pipe_fd[1]);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  if (own_group) {
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);  // its pid is its group's id
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int error = posix_spawnp(&pid, args[0], &actions, &attributes, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  close(pipe_fd[1]);
  if (error != 0) {
    close(pipe_fd[0]);
    return -2;
  }
  return pid;
}

}  // namespace

void KillChildGroups() {
  for (std::atomic<pid_t>& slot : g_child_groups) {
    if (const pid_t pid = slot.load(); pid > 0) kill(-pid, SIGKILL);  // its group's own id
  }
  for (std::atomic<pid_t>& slot : g_child_groups) {
    if (const pid_t pid = slot.load(); pid > 0) {
      while (waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
      }
    }
  }
}

std::vector<int> RunningChildGroups() {
  std::vector<int> pids;
  for (std::atomic<pid_t>& slot : g_child_groups) {
    if (pid_t pid = slot.load()) pids.push_back(pid);
  }
  return pids;
}

bool ProgramAvailable(const std::string& program) {
  if (program.empty()) return false;
  auto executable = [](const std::string& path) {
    struct stat st;
    return stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(path.c_str(), X_OK) == 0;
  };
  if (program.find('/') != std::string::npos) return executable(program);
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    if (!dir.empty() && executable(dir + "/" + program)) return true;
  }
  return false;
}

ProgramResult RunProgram(const std::vector<std::string>& argv, double timeout_s,
                         const std::function<bool()>& cancel, bool own_group) {
  ProgramResult result;
  if (argv.empty() || !ProgramAvailable(argv[0])) return result;
  result.found = true;

  // 1. spawn it, its stdout + stderr into a pipe
  int pipe_fd[2];
  const pid_t pid = SpawnPiped(argv, own_group, pipe_fd);
  if (pid <= 0) {  // never signalled or waited for: kill(-1, ...) would reach every process
    result.found = pid != -2;
    return result;
  }
  const int slot = own_group ? RegisterChild(pid) : -1;

  // 2. collect its output until it closes the pipe or the time limit passes, then its status
  //    (a cancelled child: SIGTERM, then SIGKILL when the grace period passes)
  using Clock = std::chrono::steady_clock;
  auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  bool limited = timeout_s > 0;
  char buffer[4096];
  for (;;) {
    if (cancel && !result.cancelled && cancel()) {
      kill(pid, SIGTERM);
      result.cancelled = true;
      auto grace = Clock::now() + std::chrono::duration<double>(kGraceSeconds);
      if (!limited || grace < deadline) deadline = grace;
      limited = true;
    }
    int wait_ms = cancel ? 100 : -1;
    if (limited) {
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0) {
        kill(own_group ? -pid : pid, SIGKILL);
        result.timed_out = !result.cancelled;
        break;
      }
      wait_ms = static_cast<int>(std::min<long long>(left.count(), wait_ms < 0 ? 1000 : wait_ms));
    }
    pollfd p{pipe_fd[0], POLLIN, 0};
    int ready = poll(&p, 1, wait_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) continue;  // the deadline is checked above
    ssize_t n = read(pipe_fd[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    if (result.output.size() < 65536) result.output.append(buffer, static_cast<size_t>(n));
  }
  close(pipe_fd[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  UnregisterChild(slot);
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  return result;
}

}  // namespace basereact
