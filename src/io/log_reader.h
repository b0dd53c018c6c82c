// Reading a run's log.csv back (figures, time-lapse, tools).
#ifndef BASEREACT_IO_LOG_READER_H_
#define BASEREACT_IO_LOG_READER_H_

#include <filesystem>
#include <string>
#include <vector>

namespace basereact {

// log.csv as numbers: the header's column names and one row of doubles per logged instant.
struct RunLog {
  std::filesystem::path path;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  // Index of `name` in columns, or -1.
  int Find(const std::string& name) const;
  // Index of `name`; throws InputError naming the file and the column when it is absent.
  int Require(const std::string& name) const;
  // Every row's value in column `name` (Require).
  std::vector<double> Column(const std::string& name) const;
};

// Reads `path`. Throws InputError naming the file for a missing or unreadable file, an empty
// header, a row with the wrong number of cells or a cell that is not a number (with the line
// number and the column).
// A last line without its newline (a run killed while writing it) is dropped, not an error.
RunLog ReadRunLog(const std::filesystem::path& path);

}  // namespace basereact

#endif  // BASEREACT_IO_LOG_READER_H_
