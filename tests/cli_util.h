// Running the basereact command line from tests, as a user would.
#ifndef BASEREACT_TESTS_CLI_UTIL_H_
#define BASEREACT_TESTS_CLI_UTIL_H_

#include <sys/wait.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "io/results.h"

namespace basereact {

struct CliResult {
  int status;
  std::string output;  // stdout and stderr
};

// Runs `basereact ARGS` through the shell (ARGS may quote) and collects its output.
inline CliResult RunCli(const std::string& args) {
  std::string command = std::string(BASEREACT_CLI) + " " + args + " 2>&1";
  std::FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return {-1, std::string("popen: ") + std::strerror(errno)};
  std::string output;
  std::array<char, 4096> buffer;
  while (size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe))
    output.append(buffer.data(), n);
  int status = pclose(pipe);
  return {WEXITSTATUS(status), output};
}

// An empty directory TMP/<prefix><name>, recreated.
inline std::filesystem::path FreshDir(const std::string& prefix, const std::string& name) {
  std::filesystem::path dir = std::filesystem::temp_directory_path() / (prefix + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// results.csv without its timing columns (the last kTimingColumns of every line).
// summary.json without what a clock measured: the wall-clock fields and the planning-cost
// calibration's ratios (docs/planning-cost.md).
inline nlohmann::json SummaryWithoutTimings(nlohmann::json j) {
  for (const char* key :
       {"wall_s", "plan_reset_ms", "plan_time_per_step_us", "sim_steps_per_s", "loop_steps_per_s",
        "duration_s", "mj_step_us", "plan_cost_steps_per_tick", "loop_cost_steps"}) {
    j.erase(key);
  }
  return j;
}

inline std::string WithoutTimings(const std::string& csv) {
  std::stringstream in(csv);
  std::string line, out;
  while (std::getline(in, line)) {
    for (int k = 0; k < kTimingColumns; ++k) line = line.substr(0, line.rfind(','));
    out += line + "\n";
  }
  return out;
}

// results.md without its timing section (from kCostHeading on).
inline std::string WithoutCosts(const std::string& md) {
  return md.substr(0, md.find(kCostHeading));
}

}  // namespace basereact

#endif  // BASEREACT_TESTS_CLI_UTIL_H_
