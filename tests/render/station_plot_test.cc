// Station figures (render/station_plot.h) on a synthetic station run: the files written, what
// the figures contain, determinism, errors. Runs gnuplot (gnuplot-nox).
#include "render/station_plot.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Core>

#include "render/image.h"
#include "station/microgravity_limits.h"
#include "sys/errors.h"
#include "tests/fixture.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

constexpr double kDt = 0.01;            // s: a decimated log (100 Hz, Nyquist 50 Hz)
constexpr int kRows = 10000;            // 100 s, one analysis interval
constexpr double kManeuverEnd = 50;     // s
constexpr double kRackAmplitude = 40;   // µg, x axis of site "rack1", 1 Hz: 28.3 µg RMS > 16
constexpr double kHullAmplitude = 150;  // µg, x axis of site "hull", 20 Hz, decays after 50 s
constexpr double kHullDecayS = 2;       // s, its time constant after the maneuver
constexpr double kSettleLevel = 1;      // µg
constexpr double kPi = 3.14159265358979323846;

// A fresh directory under the temporary directory, per process; its name has spaces.
fs::path TempDir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() /
                 ("basereact station plot test " + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

bool Contains(const std::string& text, const std::string& what) {
  return text.find(what) != std::string::npos;
}

// The synthetic accelerations (µg) of both sites at row k: rack1 a sine at the 1 Hz band centre
// (100 whole cycles in the interval) in x and a tenth of it at 10 Hz in y; hull a 20 Hz sine in
// x (limit 320 µg there: it complies) that decays exponentially after the maneuver ends; z zero.
Eigen::Matrix<double, 2, 3> Accelerations(int k) {
  const double t = k * kDt;
  Eigen::Matrix<double, 2, 3> a = Eigen::Matrix<double, 2, 3>::Zero();
  a(0, 0) = kRackAmplitude * std::sin(2 * kPi * 1.0 * t);
  a(0, 1) = 0.1 * kRackAmplitude * std::sin(2 * kPi * 10.0 * t);
  const double envelope = t < kManeuverEnd ? 1 : std::exp(-(t - kManeuverEnd) / kHullDecayS);
  a(1, 0) = kHullAmplitude * envelope * std::sin(2 * kPi * 20.0 * t);
  return a;
}

// A site's summary entry in the contract's shape, its numbers from the analysis itself.
std::string SiteJson(const Eigen::MatrixX3d& a, const char* body, const std::string& settle) {
  const MicrogravityReport report = CheckMicrogravity(a, kDt);
  std::string bands;
  for (const VibratoryBandMargin& b : report.bands) {
    bands +=
        fmt::format("{}{{\"center_hz\": {}, \"rms_ug\": {}, \"limit_ug\": {}, \"margin_db\": {}}}",
                    bands.empty() ? "" : ", ", b.band.center, b.rms_ug, b.limit_ug,
                    std::isfinite(b.margin_db) ? fmt::format("{}", b.margin_db) : "null");
  }
  return fmt::format(
      "{{\"body\": \"{}\", \"peak_ug\": {}, \"rms_ug\": 1, \"worst_band_margin_db\": {}, "
      "\"worst_band_hz\": {}, \"transient_margin_db\": {}, \"vibratory_compliant\": {}, "
      "\"transient_compliant\": {}, \"compliant\": {}, \"settle_time_s\": {}, \"bands\": [{}]}}",
      body, a.cwiseAbs().maxCoeff(), report.worst_band_margin_db, report.worst_band.center,
      report.transient.worst_margin_db, report.vibratory_compliant, report.transient.compliant,
      report.compliant, settle, bands);
}

// A station run directory: log.csv (t, other columns, the sites' µg columns; `drop` left out)
// and summary.json (with the station key unless `station` is false).
fs::path StationRun(const std::string& name, bool station = true, const std::string& drop = "") {
  fs::path dir = TempDir(name);
  std::vector<std::string> columns = {"t",           "fx",         "rack1_ax_ug", "rack1_ay_ug",
                                      "rack1_az_ug", "hull_ax_ug", "hull_ay_ug",  "hull_az_ug"};
  Eigen::MatrixX3d rack(kRows, 3), hull(kRows, 3);
  std::ofstream log(dir / "log.csv");
  for (size_t c = 0, n = 0; c < columns.size(); ++c) {
    if (columns[c] != drop) log << (n++ ? "," : "") << columns[c];
  }
  log << '\n';
  for (int k = 0; k < kRows; ++k) {
    const Eigen::Matrix<double, 2, 3> a = Accelerations(k);
    rack.row(k) = a.row(0);
    hull.row(k) = a.row(1);
    const std::vector<double> row = {k * kDt, 0.5,     a(0, 0), a(0, 1),
                                     a(0, 2), a(1, 0), a(1, 1), a(1, 2)};
    for (size_t c = 0, n = 0; c < columns.size(); ++c) {
      if (columns[c] != drop) log << (n++ ? "," : "") << fmt::format("{}", row[c]);
    }
    log << '\n';
  }
  // hull: the envelope falls below the settle level ln(150 / 1) * 2 s = 10.02 s after the end
  const std::string settle =
      fmt::format("{}", std::log(kHullAmplitude / kSettleLevel) * kHullDecayS);
  std::ofstream summary(dir / "summary.json");
  summary << "{\"scenario\": \"synthetic\", \"planner\": \"none\", \"base\": \"station\"";
  if (station) {
    summary << fmt::format(
        ", \"station\": {{\"interval_s\": 100, \"maneuver_end_s\": {}, \"settle_level_ug\": {}, "
        "\"sites\": {{\"rack1\": {}, \"hull\": {}}}}}",
        kManeuverEnd, kSettleLevel, SiteJson(rack, "rack", "null"),
        SiteJson(hull, "station", settle));
  }
  summary << "}\n";
  return dir;
}

// The data rows of block `index` of a figure's .dat file: (x, y) pairs.
std::vector<std::pair<double, double>> Block(const std::string& dat, int index) {
  std::istringstream in(dat);
  std::string line;
  int block = -1;
  std::vector<std::pair<double, double>> rows;
  while (std::getline(in, line)) {
    if (line.rfind("# index ", 0) == 0) block = std::stoi(line.substr(8));
    if (line.empty() || line[0] == '#' || block != index) continue;
    double x = 0, y = 0;
    std::istringstream(line) >> x >> y;
    rows.emplace_back(x, y);
  }
  return rows;
}

// The value of the step of `block` over frequency f (Hz), or -1.
double StepAt(const std::vector<std::pair<double, double>>& block, double f) {
  for (size_t k = 0; k + 1 < block.size(); k += 2) {
    if (block[k].first <= f && f < block[k + 1].first) return block[k].second;
  }
  return -1;
}

class StationPlotTest : public ::testing::Test {};

// Every figure of both sites, in the documented order; the pictures are drawn, the data holds the
// limit curve, the summary's bands and the per-axis bands computed from the log.
TEST_F(StationPlotTest, WritesEveryFigureOfEverySite) {
  const fs::path run = StationRun("every figure/run");
  PlotOptions options;
  options.out = TempDir("every figure/out");
  const std::vector<fs::path> written = WriteStationPlots(run, options);
  std::vector<fs::path> expected;
  for (const char* site : {"hull", "rack1"}) {  // the summary's key order: alphabetical
    for (const std::string& figure : StationPlotFigures(site)) {
      for (const char* ext : {".dat", ".gp", ".png", ".svg"}) {
        expected.push_back(options.out / (figure + ext));
      }
    }
  }
  ASSERT_EQ(written, expected);
  for (const fs::path& f : written) {
    ASSERT_TRUE(fs::is_regular_file(f)) << f;
    if (f.extension() == ".png") {
      const Image image = ReadPng(f);
      EXPECT_EQ(image.width, options.width) << f;
      EXPECT_EQ(image.height, options.height) << f;
    }
  }
  // titles: the site, its body and the verdicts
  EXPECT_TRUE(Contains(ReadText(options.out / "spectrum_rack1.svg"), "rack1 (rack)"));
  EXPECT_TRUE(Contains(ReadText(options.out / "spectrum_rack1.svg"), "exceeds"));
  EXPECT_TRUE(Contains(ReadText(options.out / "spectrum_hull.gp"), "complies"));
  EXPECT_TRUE(Contains(ReadText(options.out / "settling_rack1.svg"), "not settled"));
  EXPECT_TRUE(Contains(ReadText(options.out / "settling_hull.svg"), "settled after 10 s"));
  // the transient limit only near the data: hull peaks at 150 µg (>= 100), rack1 at 40 µg
  EXPECT_TRUE(Contains(ReadText(options.out / "accel_hull.gp"), "transient peak limit"));
  EXPECT_FALSE(Contains(ReadText(options.out / "accel_rack1.gp"), "transient peak limit"));

  const std::string dat = ReadText(options.out / "spectrum_rack1.dat");
  const auto limit = Block(dat, 0);
  ASSERT_EQ(limit.size(), 4u);
  EXPECT_EQ(limit.front(), std::make_pair(0.01, 1.6));
  EXPECT_EQ(limit.back(), std::make_pair(300.0, 1600.0));
  // 100 whole cycles, rectangular window: A / sqrt(2) in the 1 Hz band exactly (Parseval); the
  // tolerance is the .dat's 7 significant digits
  const double rms = kRackAmplitude / std::sqrt(2.0);
  EXPECT_NEAR(StepAt(Block(dat, 1), 1.0), rms, 1e-6 * rms) << "vector sum (summary)";
  EXPECT_NEAR(StepAt(Block(dat, 2), 1.0), rms, 1e-6 * rms) << "x axis (log)";
  EXPECT_NEAR(StepAt(Block(dat, 3), 10.0), 0.1 * rms, 1e-6 * rms) << "y axis (log)";
  EXPECT_LT(StepAt(Block(dat, 4), 1.0), 1e-9) << "z axis is zero";
  // the log's Nyquist (50 Hz) bounds the per-axis bands: the last resolved has centre 39.8 Hz
  EXPECT_EQ(StepAt(Block(dat, 2), 60.0), -1);
  EXPECT_TRUE(Contains(ReadText(options.out / "spectrum_rack1.gp"), "worst band 1 Hz: -4.9 dB"));

  // settling: the time axis starts at the maneuver's end and runs to the log's end
  const auto settling = Block(ReadText(options.out / "settling_hull.dat"), 0);
  ASSERT_FALSE(settling.empty());
  EXPECT_NEAR(settling.front().first, 0.0, kDt);
  EXPECT_NEAR(settling.back().first, kRows * kDt - kDt - kManeuverEnd, 1e-9);
}

// The same inputs give byte-identical files, PDF included.
TEST_F(StationPlotTest, IdenticalCallsGiveIdenticalFiles) {
  const fs::path run = StationRun("determinism/run");
  PlotOptions options;
  options.out = TempDir("determinism/out");
  options.formats = {"png", "svg", "pdf"};
  const std::vector<fs::path> first = WriteStationPlots(run, options);
  EXPECT_EQ(first.size(), 2u * 3u * 5u);
  std::map<fs::path, std::string> bytes;
  for (const fs::path& f : first) bytes[f] = ReadText(f);
  const std::vector<fs::path> second = WriteStationPlots(run, options);
  ASSERT_EQ(second, first);
  for (const fs::path& f : second) {
    EXPECT_FALSE(bytes[f].empty()) << f;
    EXPECT_TRUE(ReadText(f) == bytes[f]) << f << " differs between two identical calls";
  }
}

// A run without a station: InputError naming summary.json and saying so; nothing written.
TEST_F(StationPlotTest, MissingStationIsInputError) {
  const fs::path run = StationRun("no station/run", /*station=*/false);
  PlotOptions options;
  options.out = TempDir("no station out") / "out";
  try {
    WriteStationPlots(run, options);
    ADD_FAILURE() << "no InputError without a station";
  } catch (const InputError& e) {
    EXPECT_TRUE(Contains(e.what(), (run / "summary.json").string())) << e.what();
    EXPECT_TRUE(Contains(e.what(), "no \"station\" key")) << e.what();
  }
  EXPECT_FALSE(fs::exists(options.out));
  EXPECT_THROW(WriteStationPlots(TempDir("no station/empty"), options), InputError);
}

// A log without a site's column: InputError naming the log and the column; nothing written.
TEST_F(StationPlotTest, MissingColumnIsInputError) {
  const fs::path run = StationRun("no column/run", true, "rack1_az_ug");
  PlotOptions options;
  options.out = TempDir("no column out") / "out";
  try {
    WriteStationPlots(run, options);
    ADD_FAILURE() << "no InputError for a missing column";
  } catch (const InputError& e) {
    EXPECT_TRUE(Contains(e.what(), (run / "log.csv").string())) << e.what();
    EXPECT_TRUE(Contains(e.what(), "missing column rack1_az_ug")) << e.what();
  }
  EXPECT_FALSE(fs::exists(options.out));
}

// A station key not in the contract's shape: InputError naming the key.
TEST_F(StationPlotTest, MalformedStationKeyIsInputError) {
  const fs::path run = StationRun("malformed/run");
  std::string summary = ReadText(run / "summary.json");
  const size_t at = summary.find("\"settle_time_s\": null");
  ASSERT_NE(at, std::string::npos);
  summary.replace(at, std::string("\"settle_time_s\": null").size(), "\"settle_time\": null");
  std::ofstream(run / "summary.json") << summary;
  PlotOptions options;
  options.out = TempDir("malformed out") / "out";
  try {
    WriteStationPlots(run, options);
    ADD_FAILURE() << "no InputError for a missing key";
  } catch (const InputError& e) {
    EXPECT_TRUE(Contains(e.what(), "station.sites.rack1 has no key \"settle_time_s\"")) << e.what();
  }
}

}  // namespace
}  // namespace basereact
