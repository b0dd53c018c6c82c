// report.html: the results of `bench` or `reproduce` as one self-contained web page. Its data
// (the rows, grouped and ranked as results.md ranks them) is inlined as JSON and drawn by an
// inlined script (no network, no external file but the figures); the figures the bench wrote
// (OUT/figures/: plots, time-lapses, Monte Carlo box plots) and the station spectra found in the
// run directories are referenced by relative path beside the page. Per scenario, sweep point and
// base: a table of every run (rank, strategy, status and reason, ∫G dt, the gain over
// unoptimized, peaks, path error, device effort, station margins when present, a link to the
// run directory), sortable by clicking a header (numbers numerically, missing values last); a
// Monte Carlo bench's groups also get their distribution table. Runs that are not ok are listed
// at the top too.
#ifndef BASEREACT_APP_REPORT_H_
#define BASEREACT_APP_REPORT_H_

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "io/results.h"

namespace basereact {

struct ReportOptions {
  std::string title = "basereact bench";  // the page's title and heading
  std::string intro;                      // a paragraph under the heading (plain text)
};

// What WriteReport wrote.
struct ReportFiles {
  std::filesystem::path page;      // OUT/report.html
  std::uintmax_t page_bytes = 0;   // its size (bytes)
  int images = 0;                  // images it shows
  std::uintmax_t image_bytes = 0;  // their total size (bytes)
};

// The page for `rows` (ResultRow, in run-list order); `dirs[id]`: the run directory of row id
// (a row without one gets no link); `out`: the directory the page is written to, whose
// figures/ is searched for the figures (paths in the page are relative to it).
std::string ReportHtml(const std::vector<ResultRow>& rows,
                       const std::map<int, std::filesystem::path>& dirs,
                       const std::filesystem::path& out, const ReportOptions& options,
                       ReportFiles* files = nullptr);

// Writes ReportHtml to OUT/report.html (atomically) and returns what it wrote.
ReportFiles WriteReport(const std::vector<ResultRow>& rows,
                        const std::map<int, std::filesystem::path>& dirs,
                        const std::filesystem::path& out, const ReportOptions& options);

// `path` relative to `base` as a URL path: '/' separated, bytes outside [A-Za-z0-9-._~/+()]
// percent-encoded (UTF-8 bytes included).
std::string RelativeUrl(const std::filesystem::path& path, const std::filesystem::path& base);

}  // namespace basereact

#endif  // BASEREACT_APP_REPORT_H_
