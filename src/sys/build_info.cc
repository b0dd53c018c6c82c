// DataDirectory's search order (build_info.h); the generated part is build_info.cc.in.
#include "sys/build_info.h"

#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

namespace basereact {
namespace {

namespace fs = std::filesystem;

std::string& DefaultDataDirectory() {
  static std::string dir;
  return dir;
}

// EXE_DIR/../share/basereact when it holds scenarios/ (an installed executable); "" otherwise.
std::string NextToExecutable() {
  std::error_code error;
  fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (error) return "";
  fs::path dir = exe.parent_path().parent_path() / "share" / "basereact";
  if (!fs::is_directory(dir / "scenarios", error)) return "";
  return dir.lexically_normal().string();
}

std::string ResolveDataDirectory() {
  const char* env = std::getenv("BASEREACT_DATA_DIR");
  if (env && *env) return env;
  if (!DefaultDataDirectory().empty()) return DefaultDataDirectory();
  std::string installed = NextToExecutable();
  if (!installed.empty()) return installed;
  return SourceDataDirectory();
}

}  // namespace

bool SetDefaultDataDirectory(const char* dir) {
  DefaultDataDirectory() = dir ? dir : "";
  return true;
}

const char* DataDirectory() {
  static const std::string dir = ResolveDataDirectory();
  return dir.c_str();
}

}  // namespace basereact
