#include "io/log_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include <fmt/format.h>

#include "sys/errors.h"
#include "sys/interrupt.h"

namespace basereact {

int RunLog::Find(const std::string& name) const {
  for (size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int RunLog::Require(const std::string& name) const {
  int i = Find(name);
  if (i < 0) throw InputError(path.string() + ": no column '" + name + "'");
  return i;
}

std::vector<double> RunLog::Column(const std::string& name) const {
  const int c = Require(name);
  std::vector<double> out;
  out.reserve(rows.size());
  for (const std::vector<double>& r : rows) out.push_back(r[c]);
  return out;
}

namespace {
std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out(1);
  for (char c : line) {
    if (c == ',') {
      out.emplace_back();
    } else if (c != '\r') {
      out.back() += c;
    }
  }
  return out;
}
}  // namespace

RunLog ReadRunLog(const std::filesystem::path& path) {
  RunLog log;
  log.path = path;
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot read");
  std::string line;
  if (!std::getline(in, line) || line.empty())
    throw InputError(path.string() + ": empty, no header");
  log.columns = Split(line);
  long number = 1;
  bool complete = true;  // whether the line just read ended with a newline
  while (std::getline(in, line)) {
    if ((++number & 4095) == 0) ThrowIfStopped();  // a stop request ends a long read
    complete = !in.eof();
    if (line.empty()) continue;
    if (!complete) break;  // a last line without its newline was cut short: dropped
    std::vector<std::string> fields = Split(line);
    std::vector<double> row;
    row.reserve(fields.size());
    std::string error;
    if (fields.size() != log.columns.size()) {
      error = fmt::format("{}: line {} has {} cells, the header {}", path.string(), number,
                          fields.size(), log.columns.size());
    }
    for (size_t i = 0; error.empty() && i < fields.size(); ++i) {
      char* end = nullptr;
      errno = 0;
      double v = std::strtod(fields[i].c_str(), &end);
      // ERANGE: overflow is an error; underflow (a subnormal) is a number
      if (fields[i].empty() || !end || *end != '\0' || (errno == ERANGE && std::isinf(v))) {
        error = fmt::format("{}: line {}, column {}: not a number '{}'", path.string(), number,
                            log.columns[i], fields[i]);
      }
      row.push_back(v);
    }
    if (!error.empty()) throw InputError(error);
    log.rows.push_back(std::move(row));
  }
  return log;
}

}  // namespace basereact
