// Paper-style figures (render/plot.h): files written, what the pictures contain, determinism,
// errors. Runs gnuplot (gnuplot-nox).
#include "render/plot.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "assembly/run_scenario.h"
#include "io/scenario.h"
#include "render/image.h"
#include "sys/errors.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

// A fresh directory under the temporary directory; its name has spaces, as user paths may.
// Per process: ctest runs tests in parallel processes, each with its own tree.
fs::path TempDir(const std::string& name) {
  fs::path dir =
      fs::temp_directory_path() / ("basereact plot test " + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A run of `example` with `planner`, made once per test program (directory names with spaces).
fs::path ExampleRun(const std::string& example, const std::string& planner) {
  static std::map<std::string, fs::path> runs;
  const std::string name = example + " " + planner;
  auto it = runs.find(name);
  if (it != runs.end()) return it->second;
  fs::path dir = TempDir("runs/" + name);
  RunOutcome outcome = RunScenario(LoadScenario(example, {"planner=" + planner}), dir);
  EXPECT_TRUE(outcome.ok) << outcome.reason;
  return runs[name] = dir;
}

fs::path Example1Run(const std::string& planner) { return ExampleRun("example1", planner); }

bool Contains(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

// Pixels of `image` within `tolerance` (per channel) of the colour `hex` ("#RRGGBB").
int CountColour(const Image& image, const std::string& hex, int tolerance = 12) {
  const int r = std::stoi(hex.substr(1, 2), nullptr, 16);
  const int g = std::stoi(hex.substr(3, 2), nullptr, 16);
  const int b = std::stoi(hex.substr(5, 2), nullptr, 16);
  int count = 0;
  for (size_t k = 0; k + 2 < image.rgb.size(); k += 3) {
    if (std::abs(image.rgb[k] - r) <= tolerance && std::abs(image.rgb[k + 1] - g) <= tolerance &&
        std::abs(image.rgb[k + 2] - b) <= tolerance) {
      ++count;
    }
  }
  return count;
}

// Checks a PNG figure: exact size, white background, a real drawing (many non-white pixels,
// several colours).
void ExpectFigurePng(const fs::path& png, int width, int height) {
  SCOPED_TRACE(png.string());
  Image image = ReadPng(png);
  ASSERT_EQ(image.width, width);
  ASSERT_EQ(image.height, height);
  const std::uint8_t* corner = image.at(0, 0);
  EXPECT_EQ(corner[0] + corner[1] + corner[2], 3 * 255) << "background is not white";
  int non_white = 0;
  std::set<std::uint32_t> colours;
  for (size_t k = 0; k + 2 < image.rgb.size(); k += 3) {
    const std::uint8_t* p = &image.rgb[k];
    if (p[0] < 250 || p[1] < 250 || p[2] < 250) ++non_white;
    colours.insert((p[0] >> 4) << 8 | (p[1] >> 4) << 4 | (p[2] >> 4));  // 12-bit colour
  }
  EXPECT_GT(non_white, width * height / 100);  // > 1 %: axes, text and curves
  EXPECT_GE(colours.size(), 8u);
}

class PlotTest : public MujocoTest {};

// One run: every figure as png and svg, plus its script and data file, in the documented order;
// the pictures are the right size, drawn, labelled and in the run's colour.
TEST_F(PlotTest, SingleRunWritesEveryFigure) {
  PlotRun run{Example1Run("unoptimized"), ""};
  PlotOptions options;
  options.out = TempDir("single run/out");
  options.title = "Example 1";
  std::vector<fs::path> written = WritePlots({run}, options);

  std::vector<fs::path> expected;
  for (const char* figure : {"cost", "reaction", "ee_accel"}) {
    for (const char* ext : {".dat", ".gp", ".png", ".svg"}) {
      expected.push_back(options.out / (std::string(figure) + ext));
    }
  }
  ASSERT_EQ(written.size(), expected.size());
  for (size_t k = 0; k < written.size(); ++k) {
    EXPECT_TRUE(fs::equivalent(written[k], expected[k])) << written[k] << " vs " << expected[k];
  }
  for (const auto& entry : fs::directory_iterator(options.out)) {  // no temporary files left
    EXPECT_NE(entry.path().filename().string()[0], '.') << entry.path();
  }

  const std::string label = "example1 unoptimized mounted";  // from summary.json
  const std::map<std::string, std::vector<std::string>> axis_labels = {
      {"cost", {"time t (s)", "cost G"}},
      {"reaction", {"time t (s)", "base force (N)", "base moment (N m)"}},
      {"ee_accel", {"time t (s)", "end-effector acceleration |a| (m/s²)"}}};
  for (const auto& [figure, labels] : axis_labels) {
    SCOPED_TRACE(figure);
    ExpectFigurePng(options.out / (figure + ".png"), options.width, options.height);
    EXPECT_GT(CountColour(ReadPng(options.out / (figure + ".png")), "#0072B2"), 300)
        << "the first run's (or fx's) colour";
    std::string svg = ReadText(options.out / (figure + ".svg"));
    EXPECT_TRUE(Contains(svg, "<svg")) << "not an SVG";
    EXPECT_TRUE(Contains(svg, "<path")) << "no curves";
    EXPECT_TRUE(Contains(svg, label)) << "no legend entry";
    EXPECT_TRUE(Contains(svg, "Example 1: ")) << "no title prefix";
    for (const auto& text : labels) EXPECT_TRUE(Contains(svg, text)) << text;
    // the script re-runs on its own data file
    std::string gp = ReadText(options.out / (figure + ".gp"));
    EXPECT_TRUE(Contains(gp, "'" + (options.out / (figure + ".dat")).string() + "'"));
  }
  // the planar arm's out-of-plane reaction is zero: left out and said so
  std::string reaction = ReadText(options.out / "reaction.svg");
  EXPECT_TRUE(Contains(reaction, "≡ 0"));
  // the data: one block per curve, in the documented units (|a| peaks near the path's 7 m/s^2)
  std::string dat = ReadText(options.out / "ee_accel.dat");
  EXPECT_TRUE(Contains(dat, "# index 0: " + label + ", measured |a|"));
  EXPECT_TRUE(Contains(dat, "# index 1: " + label + ", desired |a|"));
  std::istringstream in(dat);
  std::string line;
  double peak = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    double t = 0, a = 0;
    std::istringstream(line) >> t >> a;
    peak = std::max(peak, a);
  }
  EXPECT_NEAR(peak, 7.0, 0.5);
}

// Two runs overlaid (different paths, so no curve hides another): both in every legend, each in
// its own colour in every figure; a label with quotes survives the script's quoting.
TEST_F(PlotTest, OverlaysRunsWithOneColourEach) {
  std::vector<PlotRun> runs = {{ExampleRun("example1", "unoptimized"), ""},
                               {ExampleRun("example2", "local"), "example 2 (it's \"Fig 8\")"}};
  PlotOptions options;
  options.out = TempDir("two runs/out's");
  std::vector<fs::path> written = WritePlots(runs, options);
  EXPECT_EQ(written.size(), 12u);
  for (const char* figure : {"cost", "reaction", "ee_accel"}) {
    SCOPED_TRACE(figure);
    fs::path png = options.out / (std::string(figure) + ".png");
    ExpectFigurePng(png, options.width, options.height);
    Image image = ReadPng(png);
    EXPECT_GT(CountColour(image, "#0072B2"), 300) << "first run's colour";
    EXPECT_GT(CountColour(image, "#D55E00"), 300) << "second run's colour";
    std::string svg = ReadText(options.out / (std::string(figure) + ".svg"));
    EXPECT_TRUE(Contains(svg, "example1 unoptimized mounted"));
    EXPECT_TRUE(Contains(svg, "example 2 (it's &quot;Fig 8&quot;)") ||
                Contains(svg, "example 2 (it's \"Fig 8\")"));
  }
  // several runs: the reaction figure shows |F| and |M| per run
  std::string reaction = ReadText(options.out / "reaction.dat");
  EXPECT_TRUE(Contains(reaction, "# index 0: example1 unoptimized mounted, |F|"));
  EXPECT_TRUE(Contains(reaction, "# index 3: example 2 (it's \"Fig 8\"), |M|"));
}

// The same inputs give byte-identical files (no time stamps), PDF included.
TEST_F(PlotTest, IdenticalCallsGiveIdenticalFiles) {
  std::vector<PlotRun> runs = {{Example1Run("unoptimized"), ""},
                               {Example1Run("pseudoinverse"), ""}};
  PlotOptions options;
  options.out = TempDir("determinism");
  options.formats = {"png", "svg", "pdf"};
  options.width = 640;
  options.height = 480;
  std::vector<fs::path> first = WritePlots(runs, options);
  std::map<fs::path, std::string> bytes;
  for (const auto& f : first) bytes[f] = ReadText(f);
  EXPECT_EQ(first.size(), 15u);
  std::vector<fs::path> second = WritePlots(runs, options);
  ASSERT_EQ(second, first);
  for (const auto& f : second) {
    EXPECT_FALSE(bytes[f].empty()) << f;
    EXPECT_TRUE(ReadText(f) == bytes[f]) << f << " differs between two identical calls";
  }
  EXPECT_EQ(ReadPng(options.out / "cost.png").width, 640);
  EXPECT_EQ(bytes[options.out / "cost.pdf"].rfind("%PDF", 0), 0u);
}

// Long logs are decimated to at most ~4000 points per curve, keeping the peaks; runs on
// different time grids share a figure.
TEST_F(PlotTest, DecimatesLongLogsKeepingPeaks) {
  fs::path dir = TempDir("long log/run");
  {
    std::ofstream log(dir / "log.csv");
    log << "t,fx,fy,fz,mx,my,mz,ee_ax,ee_ay,ee_az,ee_ref_ax,ee_ref_ay,ee_ref_az,cost\n";
    for (int k = 0; k < 100000; ++k) {
      double t = k * 1e-4, f = std::sin(t);
      double spike = k == 61803 ? 1000 : 0;  // one sample, far above the rest
      log << t << ',' << f << ",0,0,0,0," << 2 * f << ',' << f << ",0,0," << f << ",0,0,"
          << f * f + 4 * f * f + spike << '\n';
    }
  }
  PlotOptions options;
  options.out = TempDir("long log/out");
  options.formats = {"png"};
  auto start = std::chrono::steady_clock::now();
  WritePlots({{dir, "long"}, {Example1Run("unoptimized"), ""}}, options);
  double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(seconds, 20.0);
  ExpectFigurePng(options.out / "cost.png", options.width, options.height);

  std::istringstream in(ReadText(options.out / "cost.dat"));
  std::string line;
  std::vector<int> points;
  double peak = 0;
  while (std::getline(in, line)) {
    if (line.rfind("# index", 0) == 0) points.push_back(0);
    if (line.empty() || line[0] == '#') continue;
    double t = 0, g = 0;
    std::istringstream(line) >> t >> g;
    ++points.back();
    if (points.size() == 1) peak = std::max(peak, g);
  }
  ASSERT_EQ(points.size(), 2u);
  EXPECT_LE(points[0], 4000);
  EXPECT_GT(points[0], 3000);
  EXPECT_EQ(points[1], 760);  // the short run is kept whole
  EXPECT_GT(peak, 1000);      // the one-sample spike survives
}

// A missing log, or a log without a needed column: InputError naming the file (and column).
TEST_F(PlotTest, MissingLogOrColumnIsInputError) {
  PlotOptions options;
  options.out = TempDir("errors/out");
  fs::path empty = TempDir("errors/no log");
  try {
    WritePlots({{empty, "x"}}, options);
    ADD_FAILURE() << "no InputError for a missing log";
  } catch (const InputError& e) {
    EXPECT_TRUE(Contains(e.what(), (empty / "log.csv").string())) << e.what();
  }

  // a real log with the `cost` column removed
  fs::path dir = TempDir("errors/no cost");
  {
    std::ifstream in(Example1Run("unoptimized") / "log.csv");
    std::ofstream out(dir / "log.csv");
    std::string line;
    int cost_col = -1;
    while (std::getline(in, line)) {
      std::vector<std::string> cells;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) cells.push_back(cell);
      if (cost_col < 0) {
        for (size_t k = 0; k < cells.size(); ++k) {
          if (cells[k] == "cost") cost_col = static_cast<int>(k);
        }
        ASSERT_GE(cost_col, 0);
      }
      cells.erase(cells.begin() + cost_col);
      for (size_t k = 0; k < cells.size(); ++k) out << (k ? "," : "") << cells[k];
      out << '\n';
    }
  }
  try {
    WritePlots({{Example1Run("unoptimized"), ""}, {dir, ""}}, options);
    ADD_FAILURE() << "no InputError for a missing column";
  } catch (const InputError& e) {
    EXPECT_TRUE(Contains(e.what(), (dir / "log.csv").string())) << e.what();
    EXPECT_TRUE(Contains(e.what(), "missing column cost")) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(options.out)) << "nothing is written before every log has been read";
}

// A last line cut short (a run killed while logging) is dropped; a bad row elsewhere is an
// InputError naming the file and the row.
TEST_F(PlotTest, CutShortLastLineIsDroppedBadRowIsInputError) {
  const std::string log = ReadText(Example1Run("unoptimized") / "log.csv");  // header + 760 rows
  fs::path cut = TempDir("rows/cut short");
  {
    std::ofstream out(cut / "log.csv", std::ios::binary);
    out << log.substr(0, log.size() - 40);  // the last row loses its end and its newline
  }
  PlotOptions options;
  options.out = TempDir("rows/out");
  options.formats = {"svg"};
  WritePlots({{cut, "cut"}}, options);
  std::string dat = ReadText(options.out / "cost.dat");
  EXPECT_TRUE(Contains(dat, "# index 0: cut, cost G (759 of 759 samples)")) << dat.substr(0, 600);

  fs::path bad = TempDir("rows/bad row");
  {
    std::ofstream out(bad / "log.csv", std::ios::binary);
    size_t third = log.find('\n', log.find('\n', log.find('\n') + 1) + 1);  // end of row 3
    out << log.substr(0, third + 1) << "0.003,oops" << log.substr(log.find(',', third + 1));
  }
  try {
    WritePlots({{bad, "bad"}}, options);
    ADD_FAILURE() << "no InputError for a bad row";
  } catch (const InputError& e) {
    const std::string expected =
        (bad / "log.csv").string() + ": line 4 has 37 cells, the header 36";
    EXPECT_TRUE(Contains(e.what(), expected)) << e.what();
  }
}

// gnuplot not installed: an error that says so and how to install it; nothing half-written.
TEST_F(PlotTest, MissingGnuplotSaysSo) {
  PlotOptions options;
  options.out = TempDir("no gnuplot");
  options.gnuplot = "/nonexistent/gnuplot";
  try {
    WritePlots({{Example1Run("unoptimized"), ""}}, options);
    ADD_FAILURE() << "no error without gnuplot";
  } catch (const InputError& e) {
    ADD_FAILURE() << "a missing gnuplot is not bad input: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(Contains(e.what(), "gnuplot is missing")) << e.what();
    EXPECT_TRUE(Contains(e.what(), "apt-get install gnuplot-nox")) << e.what();
    EXPECT_TRUE(Contains(e.what(), "/nonexistent/gnuplot")) << e.what();
  }
  EXPECT_FALSE(fs::exists(options.out / "cost.png"));
  for (const auto& entry : fs::directory_iterator(options.out)) {
    EXPECT_NE(entry.path().extension(), ".png") << entry.path();
  }
}

// gnuplot failing: the error carries its exit status and stderr.
TEST_F(PlotTest, GnuplotFailureCarriesItsStderr) {
  fs::path dir = TempDir("failing gnuplot");
  fs::path fake = dir / "gnu plot";
  {
    std::ofstream script(fake);
    script << "#!/bin/sh\necho \"\\\"$4\\\" line 3: no such terminal\" >&2\nexit 3\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  PlotOptions options;
  options.out = dir / "out";
  options.gnuplot = fake.string();
  try {
    WritePlots({{Example1Run("unoptimized"), ""}}, options);
    ADD_FAILURE() << "no error when gnuplot fails";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(Contains(e.what(), "gnuplot failed")) << e.what();
    EXPECT_TRUE(Contains(e.what(), "exit status 3")) << e.what();
    // the script path reached it as one argument, spaces and all
    EXPECT_TRUE(Contains(e.what(),
                         "\"" + (options.out / "cost.gp").string() + "\" line 3: no such terminal"))
        << e.what();
  }
}

// Bad options are InputErrors.
TEST_F(PlotTest, RejectsBadOptions) {
  PlotOptions options;
  options.out = TempDir("bad options");
  EXPECT_THROW(WritePlots({}, options), InputError);
  options.formats = {"jpeg"};
  EXPECT_THROW(WritePlots({{Example1Run("unoptimized"), ""}}, options), InputError);
  options.formats = {"png"};
  options.width = 10;
  EXPECT_THROW(WritePlots({{Example1Run("unoptimized"), ""}}, options), InputError);
}

}  // namespace
}  // namespace basereact
