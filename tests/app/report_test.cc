// report.html (app/report.h): one self-contained page whose inlined data holds every run, ranked
// as results.md ranks them, failed runs with their reason, the figures beside it by relative
// path, a Monte Carlo bench's distributions; and `bench` writes it. The page in a real browser
// (sorting, images, console): ctest ReportBrowser (tests/report_browser.sh).
#include "app/report.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "io/results.h"
#include "render/image.h"
#include "tests/cli_util.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path TempDir(const std::string& name) { return FreshDir("basereact_report_test_", name); }

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

ResultRow Row(int id, const std::string& planner, const std::string& status,
              std::optional<double> cost_integral, std::optional<long> seed = std::nullopt) {
  ResultRow r;
  r.id = id;
  r.scenario = "example1";
  r.base = "mounted";
  r.planner = r.strategy = planner;
  r.status = status;
  r.seed = seed;
  r.name = "example1" + (seed ? "-s" + std::to_string(*seed) : std::string()) + "-" + planner +
           "-mounted";
  r.sweep = seed ? "realism.seed=" + std::to_string(*seed) : "";
  r.values.assign(ResultColumns().size(), std::nullopt);
  const auto& c = ResultColumns();
  r.values[std::find(c.begin(), c.end(), "cost_integral") - c.begin()] = cost_integral;
  return r;
}

// The page's inlined data: the text of its first application/json script element, which must
// end where the data ends (nothing in the data may close the element early).
json PageData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"data\">";
  const size_t begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  const size_t start = begin + open.size(), end = html.find("</script>", start);
  return json::parse(html.substr(start, end - start));
}

// A plain bench: the ranked table, the failed run with its reason (a reason that holds
// "</script>" included), the figures beside the page, links to the run directories, no
// reference to anything outside the page's directory.
TEST(ReportTest, PageHoldsEveryRunRankedWithItsFiguresAndNoNetwork) {
  const fs::path out = TempDir("plain");
  Image png{30, 20, std::vector<std::uint8_t>(30 * 20 * 3, 200)};
  fs::create_directories(out / "figures" / "example1-mounted");
  WritePng(out / "figures" / "example1-mounted" / "cost.png", png);
  WritePng(out / "figures" / "example1-timelapse-local-mounted.png", png);
  WritePng(out / "figures" / "unclaimed.png", png);
  std::vector<ResultRow> rows = {Row(0, "unoptimized", "ok", 10.0),
                                 Row(1, "pseudoinverse", "failed", 50.0),
                                 Row(2, "local", "ok", 2.0)};
  rows[1].reason = "diverged </script><b>here</b>";
  std::map<int, fs::path> dirs;
  for (const ResultRow& r : rows) dirs[r.id] = out / "runs" / r.name;

  ReportFiles files = WriteReport(rows, dirs, out, {"a title <&>", "intro"});
  const std::string html = ReadText(out / "report.html");
  EXPECT_EQ(files.page_bytes, html.size());
  EXPECT_EQ(files.images, 3);
  EXPECT_NE(html.find("<title>a title &lt;&amp;&gt;</title>"), std::string::npos);
  for (const char* outside : {"http:", "https:", "<script src", "<link", "@import", "fetch("}) {
    EXPECT_EQ(html.find(outside), std::string::npos) << outside;
  }
  const json data = PageData(html);
  ASSERT_EQ(data["groups"].size(), 1u);
  const json& g = data["groups"][0];
  EXPECT_EQ(g["title"], "example1, mounted");
  // rank, strategy, status, ∫G, unoptimized / this, ...; run (last)
  const json& t = g["runs"]["rows"];
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0][1], "local");
  EXPECT_EQ(t[0][0], 1);
  EXPECT_DOUBLE_EQ(t[0][4].get<double>(), 5.0);  // 10 / 2
  EXPECT_EQ(t[1][1], "unoptimized");
  EXPECT_EQ(t[2][1], "pseudoinverse");
  EXPECT_TRUE(t[2][0].is_null());  // a failed run has no rank
  EXPECT_EQ(t[2][2], json::array({"failed", rows[1].reason}));
  EXPECT_EQ(t[0].back(), json::array({"example1-local-mounted", "runs/example1-local-mounted/"}));
  EXPECT_EQ(g["runs"]["cols"][3]["h"], "∫G dt (N² s)");
  ASSERT_EQ(data["not_ok"]["rows"].size(), 1u);
  EXPECT_EQ(data["not_ok"]["rows"][0][1][1], rows[1].reason);
  ASSERT_EQ(g["plots"].size(), 1u);
  EXPECT_EQ(g["plots"][0]["src"], "figures/example1-mounted/cost.png");
  EXPECT_EQ(g["plots"][0]["h"], 200);  // 300 px wide, the PNG's 3:2
  ASSERT_EQ(g["lapses"].size(), 1u);
  EXPECT_EQ(g["lapses"][0]["src"], "figures/example1-timelapse-local-mounted.png");
  ASSERT_EQ(data["other"].size(), 1u);
  EXPECT_EQ(data["other"][0]["src"], "figures/unclaimed.png");
}

// A Monte Carlo bench: the group's distribution table, a seed column, the gain over
// unoptimized paired seed by seed.
TEST(ReportTest, MonteCarloGroupsHaveDistributionsAndPairedGains) {
  const fs::path out = TempDir("seeds");
  std::vector<ResultRow> rows = {
      Row(0, "unoptimized", "ok", 10.0, 1), Row(1, "local", "ok", 2.0, 1),
      Row(2, "unoptimized", "ok", 30.0, 2), Row(3, "local", "failed", std::nullopt, 2)};
  const json data = PageData(ReportHtml(rows, {}, out, {}));
  ASSERT_EQ(data["groups"].size(), 1u);
  const json& g = data["groups"][0];
  EXPECT_EQ(g["title"], "example1, mounted");  // the seed is not a sweep point
  EXPECT_EQ(g["seeds"], 2);
  const json& d = g["dist"]["rows"];
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0][0], "local");  // median ∫G 2 before 20
  EXPECT_EQ(d[0][1], 1);        // ok
  EXPECT_EQ(d[0][2], 2);        // runs
  EXPECT_DOUBLE_EQ(d[0][3].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(d[1][3].get<double>(), 20.0);
  const json& t = g["runs"]["rows"];  // rank, strategy, seed, status, ∫G, ratio
  ASSERT_EQ(t.size(), 4u);
  EXPECT_EQ(t[0][1], "local");
  EXPECT_EQ(t[0][2], 1);
  EXPECT_DOUBLE_EQ(t[0][5].get<double>(), 5.0);  // seed 1's unoptimized: 10, not 30
  EXPECT_EQ(t[3][3][0], "failed");
  EXPECT_EQ(t[3].back(), "example1-s2-local-mounted");  // no directory given: no link
}

// reproduce's runs of one scenario differ by their assignments (point 0): one table each.
TEST(ReportTest, RunsWithOtherAssignmentsAreOtherGroups) {
  std::vector<ResultRow> rows = {Row(0, "unoptimized", "ok", 10.0), Row(1, "local", "ok", 2.0),
                                 Row(2, "local", "ok", 3.0)};
  rows[1].sweep = rows[2].sweep = "plan.steps=40";
  const json data = PageData(ReportHtml(rows, {}, TempDir("sweeps"), {}));
  ASSERT_EQ(data["groups"].size(), 2u);
  EXPECT_EQ(data["groups"][0]["title"], "example1, mounted");
  EXPECT_EQ(data["groups"][1]["title"], "example1 (plan.steps=40), mounted");
  EXPECT_EQ(data["groups"][1]["runs"]["rows"].size(), 2u);
}

// A reason is a child's last output line: invalid UTF-8 in it is replaced, the page still made.
TEST(ReportTest, InvalidUtf8InAReasonIsReplaced) {
  std::vector<ResultRow> rows = {Row(0, "unoptimized", "crashed", std::nullopt)};
  rows[0].reason = "bad \xff byte";
  const json data = PageData(ReportHtml(rows, {}, TempDir("utf8"), {}));
  EXPECT_EQ(data["not_ok"]["rows"][0][1][1], "bad \xEF\xBF\xBD byte");  // U+FFFD
}

TEST(ReportTest, RelativeUrlsArePercentEncoded) {
  EXPECT_EQ(RelativeUrl("/a/b/runs/x y(λ)+z", "/a/b"), "runs/x%20y(%CE%BB)+z");
  EXPECT_EQ(RelativeUrl("/a/c/d.png", "/a/b"), "../c/d.png");
  EXPECT_EQ(RelativeUrl("/a/b/#1?.png", "/a/b"), "%231%3F.png");
}

// bench writes report.html beside results.md, with a link to every run.
TEST(ReportTest, BenchWritesThePage) {
  const fs::path dir = TempDir("bench");
  CliResult r = RunCli(
      "bench example1 --planners unoptimized,pseudoinverse --bases mounted "
      "--no-figures --out " +
      dir.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("report: " + (dir / "report.html").string()), std::string::npos)
      << r.output;
  const json data = PageData(ReadText(dir / "report.html"));
  ASSERT_EQ(data["groups"].size(), 1u);
  const json& t = data["groups"][0]["runs"]["rows"];
  ASSERT_EQ(t.size(), 2u);
  for (const json& row : t) {
    const std::string link = row.back()[1];
    EXPECT_TRUE(fs::exists(dir / link / "summary.json")) << link;
  }
}

}  // namespace
}  // namespace basereact
