#include "sys/files.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "sys/errors.h"

namespace basereact {

void WriteFileAtomically(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw RunError(tmp.string() + ": write failed");
  }
  std::filesystem::rename(tmp, path);
}

namespace {

// The pid a lock file names ("unknown" while its holder is still writing it).
std::string HolderPid(int fd) {
  char text[32] = "";
  const ssize_t n = pread(fd, text, sizeof text - 1, 0);
  std::string pid = n > 0 ? std::string(text, static_cast<size_t>(n)) : "";
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid.empty() ? "unknown" : pid;
}

}  // namespace

DirectoryLock::DirectoryLock(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError(dir.string() + ": cannot create directory: " + ec.message());
  const std::filesystem::path file = dir / kLockFileName;
  // close-on-exec: a child (bench's runs, gnuplot) must not hold the lock after this process
  fd_ = open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(file.string() + ": cannot open the lock: " + std::strerror(errno));
  int locked;
  while ((locked = flock(fd_, LOCK_EX | LOCK_NB)) != 0 && errno == EINTR) {
  }
  if (locked != 0) {
    const int error = errno;
    const std::string pid = HolderPid(fd_);
    close(fd_);
    if (error == EWOULDBLOCK) {
      throw InputError(dir.string() + " is in use by another basereact (pid " + pid + ", lock " +
                       file.string() + "): wait for it to end, or write into another --out");
    }
    throw InputError(file.string() + ": cannot lock: " + std::strerror(error));
  }
  const std::string pid = std::to_string(getpid()) + "\n";
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // the lock holds all the same; only the message of a second writer lacks the pid
  }
}

DirectoryLock::~DirectoryLock() {
  if (fd_ >= 0) close(fd_);
}

}  // namespace basereact
