#include "tests/child_process.h"

#include <fcntl.h>
#include <poll.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <utmp.h>

#include <cerrno>
#include <chrono>
#include <cstring>

namespace basereact {
namespace {

namespace fs = std::filesystem;

std::string Failed(const char* call, int error) {
  return std::string(call) + ": " + std::strerror(error);
}

// argv as execv wants it: pointers into `args`, null-terminated.
std::vector<char*> ArgvOf(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  return argv;
}

std::vector<std::string> CliArgv(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {BASEREACT_CLI};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

// In the forked child (async-signal-safe calls only): `path` opened for writing as `fd`.
bool Redirect(const char* path, int fd) {
  const int opened = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (opened < 0) return false;
  const bool ok = dup2(opened, fd) >= 0;
  if (opened != fd) close(opened);
  return ok;
}

// In the forked child: its group, output and directory as `options` say, then the program.
[[noreturn]] void ExecChild(const std::vector<char*>& argv, const ChildOptions& options,
                            const std::string& out, const std::string& err) {
  if (options.own_group) setpgid(0, 0);
  if (!Redirect(out.empty() ? "/dev/null" : out.c_str(), 1)) _exit(127);
  const bool with_stdout = err.empty() || err == out;
  if (with_stdout ? dup2(1, 2) < 0 : !Redirect(err.c_str(), 2)) _exit(127);
  if (!options.cwd.empty() && chdir(options.cwd.c_str()) != 0) _exit(127);
  execv(argv[0], argv.data());
  _exit(127);
}

using Clock = std::chrono::steady_clock;

// Reads the terminal's master side until the child and its terminal are gone, signalling the
// child once `until` shows (or at `deadline`).
std::string ReadTerminal(int master, const Child& child, const std::string& until,
                         Clock::time_point deadline) {
  std::string output;
  bool signalled = false;
  char buffer[4096];
  for (;;) {
    if (!signalled && (output.find(until) != std::string::npos || Clock::now() > deadline)) {
      signalled = Signal(child, SIGTERM);
    }
    pollfd p{master, POLLIN, 0};
    const int ready = poll(&p, 1, 100);
    if (ready < 0 && errno != EINTR) break;
    if (ready <= 0) continue;
    const ssize_t n = read(master, buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EIO once the child and its terminal are gone
    output.append(buffer, static_cast<size_t>(n));
  }
  return output;
}

}  // namespace

Child Spawn(const std::vector<std::string>& argv, const ChildOptions& options) {
  Child child;
  if (argv.empty()) {
    child.error = "spawn: no program";
    return child;
  }
  const std::vector<char*> args = ArgvOf(argv);
  const std::string out = options.out.string(), err = options.err.string();
  const pid_t pid = fork();
  if (pid < 0) {
    child.error = Failed("fork", errno);
    return child;
  }
  if (pid == 0) ExecChild(args, options, out, err);
  child.pid = pid;
  return child;
}

Child SpawnCli(const std::vector<std::string>& args, const ChildOptions& options) {
  return Spawn(CliArgv(args), options);
}

bool Signal(const Child& child, int signal) {
  return child.started() && kill(child.pid, signal) == 0;
}

int WaitExit(const Child& child) {
  if (!child.started()) return kNotStarted;
  int status = 0;
  pid_t waited;
  while ((waited = waitpid(child.pid, &status, 0)) < 0 && errno == EINTR) {
  }
  if (waited != child.pid) return kNotStarted;  // not ours to wait for (ECHILD)
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

TerminalRun RunOnTerminal(const std::vector<std::string>& args, const std::string& until,
                          double seconds) {
  TerminalRun run;
  // 1. the terminal (openpty, then fork and login_tty: forkpty's steps, each checked)
  int master = -1, terminal = -1;
  if (openpty(&master, &terminal, nullptr, nullptr, nullptr) != 0) {
    run.no_terminal = "no pseudo-terminal can be had here (" + Failed("openpty", errno) + ")";
    return run;
  }
  fcntl(master, F_SETFD, FD_CLOEXEC);
  // 2. the child, the terminal's session leader (its own group), on it as stdin, stdout, stderr
  const std::vector<std::string> argv = CliArgv(args);
  const std::vector<char*> exec_args = ArgvOf(argv);
  Child child;
  child.pid = fork();
  if (child.pid < 0) {
    run.error = Failed("fork", errno);
    close(master);
    close(terminal);
    return run;
  }
  if (child.pid == 0) {
    if (login_tty(terminal) != 0) _exit(127);
    execv(exec_args[0], exec_args.data());
    _exit(127);
  }
  close(terminal);
  // 3. its output, then its status
  const Clock::time_point deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                        std::chrono::duration<double>(seconds));
  run.output = ReadTerminal(master, child, until, deadline);
  close(master);
  run.status = WaitExit(child);
  return run;
}

}  // namespace basereact
