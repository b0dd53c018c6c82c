// Writing files so that a reader never sees half of one (run directories, bench tables, plot
// data). Low layer (src/sys): includes nothing of basereact but sys/.
#ifndef BASEREACT_SYS_FILES_H_
#define BASEREACT_SYS_FILES_H_

#include <filesystem>
#include <string>

namespace basereact {

// Writes `text` to `path` atomically: a temporary file PATH.tmp, then a rename over `path`.
// Throws RunError when the write fails.
// \param[in] path the file to write (its directory must exist)
// \param[in] text its whole contents
void WriteFileAtomically(const std::filesystem::path& path, const std::string& text);

// The lock file of a directory in use (DirectoryLock).
inline constexpr const char* kLockFileName = ".basereact.lock";

// One writer per directory: an advisory lock (flock, exclusive) on DIR/.basereact.lock, held
// while the object lives (the kernel releases it when the process dies, however it dies), the
// holder's pid written into the file. The file stays behind (unlocked) when the holder ends.
// Only the directory itself is locked: a run directory inside a locked bench directory has a
// lock of its own.
class DirectoryLock {
 public:
  // Creates `dir` if needed and locks it. Throws InputError naming the directory and the
  // holder's pid when another process holds it (or when it cannot be created or locked).
  explicit DirectoryLock(const std::filesystem::path& dir);
  ~DirectoryLock();
  DirectoryLock(const DirectoryLock&) = delete;
  DirectoryLock& operator=(const DirectoryLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace basereact

#endif  // BASEREACT_SYS_FILES_H_
