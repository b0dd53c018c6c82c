#include "render/station_plot.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "render/plot_internal.h"
#include "station/microgravity_limits.h"
#include "station/spectrum.h"
#include "sys/errors.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using plot_internal::DataFile;
using plot_internal::Figure;
using plot_internal::FigureTitle;
using plot_internal::kPalette;
using plot_internal::OneLine;
using plot_internal::PlotCommand;
using plot_internal::Quote;
using plot_internal::ScriptWriter;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr const char* kWriter = "WriteStationPlots (src/render/station_plot.cc)";
// The lowest y shown on a log axis, relative to the highest data value: values further down
// (numerical noise of an FFT, a quiet axis) would stretch the axis over empty decades.
constexpr double kLogFloorRatio = 1e-6;

// One band of a site's vibratory check, as summary.json gives it.
struct SummaryBand {
  double center_hz = 0, rms_ug = 0, limit_ug = 0;
  double margin_db = kInf;                     // null in the summary (no energy): +inf
  std::optional<Eigen::Vector3d> axis_rms_ug;  // per axis, when the summary has them
};

// What the figures need of one site: its summary entry and its log columns.
struct SiteData {
  std::string name, body;
  double peak_ug = 0, transient_margin_db = kInf, worst_band_margin_db = kInf;
  std::optional<double> worst_band_hz, settle_time_s;
  bool vibratory_compliant = true, transient_compliant = true;
  std::vector<SummaryBand> bands;
  std::array<std::vector<double>, 3> a;  // x, y, z, µg, one entry per log row
  std::vector<double> norm;              // |a|, µg
};

// A station run: summary.json's "station" key and the log's time column.
struct StationData {
  fs::path log, summary;
  std::string label;  // for the scripts' headers
  double interval_s = kVibratoryIntervalS, maneuver_end_s = 0, settle_level_ug = 0;
  std::vector<double> t;  // s
  std::vector<SiteData> sites;
};

// Reads the keys of summary.json's station entry, with messages naming the file and the key.
class SummaryReader {
 public:
  explicit SummaryReader(fs::path file) : file_(std::move(file)) {}

  const json& Key(const json& object, const std::string& where, const std::string& key) const {
    if (!object.is_object()) Fail(where + " is not an object");
    auto it = object.find(key);
    if (it == object.end()) Fail(fmt::format("{} has no key \"{}\"", where, key));
    return *it;
  }
  double Number(const json& object, const std::string& where, const std::string& key) const {
    const json& v = Key(object, where, key);
    if (!v.is_number()) Fail(fmt::format("{}.{} is not a number", where, key));
    return v.get<double>();
  }
  // A number or null (nullopt).
  std::optional<double> NumberOrNull(const json& object, const std::string& where,
                                     const std::string& key) const {
    if (Key(object, where, key).is_null()) return std::nullopt;
    return Number(object, where, key);
  }
  bool Bool(const json& object, const std::string& where, const std::string& key) const {
    const json& v = Key(object, where, key);
    if (!v.is_boolean()) Fail(fmt::format("{}.{} is not true or false", where, key));
    return v.get<bool>();
  }
  [[noreturn]] void Fail(const std::string& what) const {
    throw InputError(file_.string() + ": " + what);
  }

 private:
  fs::path file_;
};

json ParseSummary(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read it (no summary.json in the run?)");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

// A site name fit for a file name and a log column: letters, digits, '_', '-', '.', not first.
bool GoodSiteName(const std::string& name) {
  if (name.empty() || name[0] == '.' || name[0] == '-') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  });
}

SiteData ReadSite(const SummaryReader& r, const std::string& name, const json& site) {
  const std::string where = "station.sites." + name;
  SiteData s;
  s.name = name;
  if (site.is_object() && site.contains("body") && site["body"].is_string()) {
    s.body = site["body"].get<std::string>();
  }
  s.peak_ug = r.Number(site, where, "peak_ug");
  s.transient_margin_db = r.NumberOrNull(site, where, "transient_margin_db").value_or(kInf);
  s.worst_band_margin_db = r.NumberOrNull(site, where, "worst_band_margin_db").value_or(kInf);
  s.worst_band_hz = r.NumberOrNull(site, where, "worst_band_hz");
  s.settle_time_s = r.NumberOrNull(site, where, "settle_time_s");
  s.vibratory_compliant = r.Bool(site, where, "vibratory_compliant");
  s.transient_compliant = r.Bool(site, where, "transient_compliant");
  const json& bands = r.Key(site, where, "bands");
  if (!bands.is_array()) r.Fail(where + ".bands is not an array");
  for (size_t k = 0; k < bands.size(); ++k) {
    const std::string at = fmt::format("{}.bands[{}]", where, k);
    SummaryBand b;
    b.center_hz = r.Number(bands[k], at, "center_hz");
    b.rms_ug = r.Number(bands[k], at, "rms_ug");
    b.limit_ug = r.Number(bands[k], at, "limit_ug");
    b.margin_db = r.NumberOrNull(bands[k], at, "margin_db").value_or(kInf);
    if (bands[k].contains("axis_rms_ug")) {
      const json& axes = bands[k]["axis_rms_ug"];
      if (!axes.is_array() || axes.size() != 3 || !axes[0].is_number() || !axes[1].is_number() ||
          !axes[2].is_number()) {
        r.Fail(at + ".axis_rms_ug is not 3 numbers");
      }
      b.axis_rms_ug =
          Eigen::Vector3d(axes[0].get<double>(), axes[1].get<double>(), axes[2].get<double>());
    }
    if (!(b.center_hz > 0)) r.Fail(at + ".center_hz is not positive");
    s.bands.push_back(b);
  }
  return s;
}

// Loads summary.json's station entry and the sites' log columns.
StationData LoadStation(const fs::path& run_dir) {
  StationData data;
  data.summary = run_dir / "summary.json";
  data.log = run_dir / "log.csv";
  const json summary = ParseSummary(data.summary);
  const SummaryReader r(data.summary);
  if (!summary.is_object() || !summary.contains("station") || summary["station"].is_null()) {
    r.Fail(
        "no \"station\" key: not a run with base = \"station\", nothing for the station figures");
  }
  const json& station = summary["station"];
  if (station.contains("interval_s")) data.interval_s = r.Number(station, "station", "interval_s");
  data.maneuver_end_s = r.Number(station, "station", "maneuver_end_s");
  data.settle_level_ug = r.Number(station, "station", "settle_level_ug");
  if (!(data.settle_level_ug > 0)) r.Fail("station.settle_level_ug is not positive");
  const json& sites = r.Key(station, "station", "sites");
  if (!sites.is_object() || sites.empty()) r.Fail("station.sites has no site");
  std::vector<std::string> columns = {"t"};
  for (const auto& [name, site] : sites.items()) {
    if (!GoodSiteName(name)) {
      r.Fail(fmt::format("site name '{}' is unfit for a file name (letters, digits, _ - .)",
                         OneLine(name)));
    }
    data.sites.push_back(ReadSite(r, name, site));
    for (const char* axis : {"ax", "ay", "az"})
      columns.push_back(fmt::format("{}_{}_ug", name, axis));
  }
  std::vector<std::vector<double>> c = plot_internal::ReadColumns(data.log, columns);
  data.t = std::move(c[0]);
  for (size_t k = 0; k < data.sites.size(); ++k) {
    SiteData& s = data.sites[k];
    for (int i = 0; i < 3; ++i) s.a[i] = std::move(c[1 + 3 * k + i]);
    s.norm.resize(data.t.size());
    for (size_t j = 0; j < data.t.size(); ++j) {
      s.norm[j] = std::hypot(s.a[0][j], s.a[1][j], s.a[2][j]);
    }
  }
  for (const char* key : {"scenario", "planner"}) {
    if (summary.contains(key) && summary[key].is_string()) {
      data.label += (data.label.empty() ? "" : " ") + summary[key].get<std::string>();
    }
  }
  data.label = OneLine(data.label.empty() ? "station run" : data.label + " station");
  return data;
}

// "+3.2 dB", "-1.5 dB", or "no energy" for +inf.
std::string Db(double margin) {
  return std::isfinite(margin) ? fmt::format("{:+.1f} dB", margin) : std::string("no energy");
}

// The site as titles name it: "rack1 (rack)".
std::string SiteTitle(const SiteData& s) {
  return s.body.empty() ? s.name : fmt::format("{} ({})", s.name, OneLine(s.body));
}

// The lowest decade a log axis shows: that of the smallest positive value of `v`, but at most
// kLogFloorRatio below the largest, and at or below `cap` (so a reference line at 2 cap shows).
double LogFloor(const std::vector<double>& v, double cap) {
  double hi = 0, lo = kInf;
  for (double x : v) {
    if (std::isfinite(x) && x > 0) hi = std::max(hi, x), lo = std::min(lo, x);
  }
  const double floor = hi > 0 ? std::min(cap, std::max(lo, hi * kLogFloorRatio)) : cap;
  return std::pow(10.0, std::floor(std::log10(floor)));
}

// Steps of band values: each band from its lower to its upper edge (Hz), the given value.
void AddSteps(const std::vector<ThirdOctaveBand>& bands, const std::vector<double>& values,
              std::vector<double>* f, std::vector<double>* y) {
  for (size_t k = 0; k < bands.size(); ++k) {
    f->push_back(bands[k].lower);
    y->push_back(values[k]);
    f->push_back(bands[k].upper);
    y->push_back(values[k]);
  }
}

// The band with nominal centre `center_hz` (Hz): the base-10 band whose centre is nearest.
ThirdOctaveBand BandAtCentre(double center_hz) {
  return ThirdOctaveBandAt(static_cast<int>(std::lround(10 * std::log10(center_hz))));
}

// Per-axis band RMS of a site from the log: the first interval_s seconds (or the whole log when
// shorter) at the log's own dt; nullopt when the log's time steps are not uniform or it resolves
// no requirement band. \param[out] dt the log's sample spacing, s.
std::optional<TriaxialBandRms> AxisBandRms(const StationData& d, const SiteData& s, double* dt) {
  const std::vector<double>& t = d.t;
  if (t.size() < 2) return std::nullopt;
  *dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  if (!(*dt > 0)) return std::nullopt;
  for (size_t k = 1; k < t.size(); ++k) {  // uniform within a thousandth of a step
    if (std::abs(t[k] - t[k - 1] - *dt) > 1e-3 * *dt) return std::nullopt;
  }
  const size_t n = std::min(t.size(), static_cast<size_t>(std::lround(d.interval_s / *dt)));
  if (n < 2) return std::nullopt;
  Eigen::MatrixX3d a(static_cast<Eigen::Index>(n), 3);
  for (size_t k = 0; k < n; ++k) {
    for (int i = 0; i < 3; ++i) a(static_cast<Eigen::Index>(k), i) = s.a[i][k];
  }
  TriaxialBandRms rms = ThirdOctaveBandRms3(a, *dt, VibratoryRequirementBands());
  if (rms.bands.empty()) return std::nullopt;
  return rms;
}

// The per-axis band RMS of the summary (the monitor's full-rate record over the worst interval),
// when every band has them; nullopt otherwise.
std::optional<TriaxialBandRms> SummaryAxisBandRms(const SiteData& s) {
  if (s.bands.empty()) return std::nullopt;
  TriaxialBandRms rms;
  for (const SummaryBand& b : s.bands) {
    if (!b.axis_rms_ug) return std::nullopt;
    rms.bands.push_back(BandAtCentre(b.center_hz));
    rms.axis_rms.push_back(*b.axis_rms_ug);
    rms.vector_sum.push_back(b.rms_ug);
  }
  return rms;
}

// The per-axis thin lines of the spectrum figure: the summary's (a run that records them), else
// from the log when it gives them; appends their elements and values.
void AddAxisSpectra(const StationData& d, const SiteData& s, DataFile* data,
                    std::vector<std::string>* elements, std::vector<double>* values) {
  double dt = 0;
  std::optional<TriaxialBandRms> axes = SummaryAxisBandRms(s);
  const bool from_summary = axes.has_value();
  if (!axes) axes = AxisBandRms(d, s, &dt);
  if (!axes) return;
  const std::string source =
      from_summary ? "summary.json" : fmt::format("log.csv at dt = {:g} s", dt);
  for (int i = 0; i < 3; ++i) {
    std::vector<double> rms, f, y;
    for (const Eigen::Vector3d& v : axes->axis_rms) rms.push_back(v[i]);
    AddSteps(axes->bands, rms, &f, &y);
    values->insert(values->end(), rms.begin(), rms.end());
    const int index = data->Add(
        fmt::format("{}, {} axis band RMS (µg), from {}", s.name, "xyz"[i], source), f, y);
    const std::string title =
        i != 0 ? std::string(1, "xyz"[i])
               : (from_summary ? std::string("x") : fmt::format("x (log.csv, dt {:g} s)", dt));
    elements->push_back(
        fmt::format("datafile index {} using 1:2 with lines lc rgb '{}' lw 1 title {}", index,
                    kPalette[1 + i], Quote(title)));
  }
}

// The worst band's mark: a point on its step and its margin (dB), or "" when no band has energy.
std::string WorstBandLabel(const SiteData& s) {
  if (!s.worst_band_hz || !std::isfinite(s.worst_band_margin_db)) return "";
  const int worst_index = BandAtCentre(*s.worst_band_hz).index;
  const auto worst =
      std::find_if(s.bands.begin(), s.bands.end(), [worst_index](const SummaryBand& b) {
        return BandAtCentre(b.center_hz).index == worst_index;
      });
  if (worst == s.bands.end()) return "";
  const std::string text =
      fmt::format("worst band {:.3g} Hz: {}", worst->center_hz, Db(s.worst_band_margin_db));
  return fmt::format(
      "  set label 1 {} at {:.9g},{:.7g} {} point pt 7 ps 1.2 lc rgb '#111111' noenhanced front\n",
      Quote(text), worst->center_hz, worst->rms_ug,
      // to the left of high bands, so that the label stays inside the plot
      worst->center_hz > 3 ? "right offset -0.8,0.8" : "left offset 0.8,0.8");
}

Figure SpectrumFigure(const StationData& d, const SiteData& s, const PlotOptions& options) {
  const std::string name = "spectrum_" + s.name;
  const std::string what = fmt::format(
      "one-third-octave band RMS (µg, vector sum) of site {} against the ISS vibratory limit",
      s.name);
  DataFile data(name, what, "frequency f (Hz) and band RMS or limit (µg RMS)");
  ScriptWriter script(name, what, {{d.log, d.label}, {d.summary, "station bands"}}, options,
                      options.out, kWriter);
  // the limit curve: straight on log-log axes between its corners
  const std::vector<double> corners = {kVibratoryMinHz, 0.1, 100, kVibratoryMaxHz};
  std::vector<double> limit;
  for (double f : corners) limit.push_back(VibratoryLimitUg(f));
  const int limit_index = data.Add("ISS vibratory limit (µg RMS per band)", corners, limit);
  std::vector<std::string> elements = {
      fmt::format("datafile index {} using 1:2 with lines lc rgb '#C00000' lw 2.5 dt (9,3) title "
                  "'ISS limit (SSP 41000, 100 s)'",
                  limit_index)};
  std::vector<ThirdOctaveBand> bands;
  std::vector<double> rms;
  for (const SummaryBand& b : s.bands) {
    bands.push_back(BandAtCentre(b.center_hz));
    rms.push_back(b.rms_ug);
  }
  std::vector<double> values = rms;
  // the vector sum: its key entry before the axes', its curve after them (drawn on top)
  std::optional<int> sum_index;
  if (!bands.empty()) {
    std::vector<double> f, y;
    AddSteps(bands, rms, &f, &y);
    sum_index = data.Add(s.name + ", vector sum band RMS (µg), summary.json", f, y);
    elements.push_back(fmt::format(
        "keyentry with lines lc rgb '{}' lw 2.5 title 'vector sum (summary)'", kPalette[0]));
  }
  AddAxisSpectra(d, s, &data, &elements, &values);
  if (sum_index) {
    elements.push_back(
        fmt::format("datafile index {} using 1:2 with lines lc rgb '{}' lw 2.5 notitle", *sum_index,
                    kPalette[0]));
  }
  const std::string labels = WorstBandLabel(s);
  script.Add(fmt::format(
      "  set title {} noenhanced\n"
      "  set xlabel 'frequency f (Hz)'\n"
      "  set ylabel 'band RMS acceleration (µg)'\n"
      "  set logscale xy\n"
      "  set xrange [{:g}:{:g}]\n"
      "  set yrange [{:g}:*]\n"
      "  set format x '%g'\n"
      "  set format y '10^{{%L}}'\n"
      "  set mxtics 10\n"
      "  set mytics 10\n"
      "  set key maxrows 3\n"
      "{}",
      Quote(
          FigureTitle(options, fmt::format("Site {}: one-third-octave band RMS — {}", SiteTitle(s),
                                           s.vibratory_compliant ? "complies" : "exceeds"))),
      kVibratoryMinHz, kVibratoryMaxHz, LogFloor(values, VibratoryLimitUg(kVibratoryMinHz) / 2),
      labels));
  script.Add(PlotCommand(elements));
  return {name, data.text(), script.Finish()};
}

// A dashed vertical line at x (first axis; the maneuver's end, the settle time), labelled at the
// top on an opaque box (readable over the curves).
std::string VerticalMark(double x, const std::string& text) {
  return fmt::format(
      "  set style textbox opaque noborder margins 1,1\n"
      "  set arrow 1 from first {0:.9g}, graph 0 to first {0:.9g}, graph 1 nohead lc rgb "
      "'#555555' lw 1.5 dt (5,4) front\n"
      "  set label 2 {1} at first {0:.9g}, graph 0.97 offset 0.6,0 left textcolor rgb '#333333' "
      "noenhanced boxed front\n",
      x, Quote(text));
}

Figure AccelFigure(const StationData& d, const SiteData& s, const PlotOptions& options) {
  const std::string name = "accel_" + s.name;
  const std::string what =
      fmt::format("acceleration x, y, z (µg, site frame) of site {} against time t (s)", s.name);
  DataFile data(name, what);
  ScriptWriter script(name, what, {{d.log, d.label}, {d.summary, "station"}}, options, options.out,
                      kWriter);
  std::vector<std::string> elements;
  double peak = 0;
  for (int i = 0; i < 3; ++i) {
    const int index = data.Add(fmt::format("{}, a{} (µg)", s.name, "xyz"[i]), d.t, s.a[i]);
    elements.push_back(fmt::format("datafile index {} using 1:2 with lines ls {} lw 1.2 title '{}'",
                                   index, i + 1, "xyz"[i]));
    for (double v : s.a[i]) {
      if (std::isfinite(v)) peak = std::max(peak, std::abs(v));
    }
  }
  // the transient peak limit only when it would not squash the data into a line
  if (10 * peak >= kTransientPeakUg) {
    elements.push_back(fmt::format(
        "{0:g} with lines lc rgb '#C00000' lw 2 dt (9,3) title 'transient peak limit ±{0:g} µg'",
        kTransientPeakUg));
    elements.push_back(
        fmt::format("-{:g} with lines lc rgb '#C00000' lw 2 dt (9,3) notitle", kTransientPeakUg));
  }
  elements.push_back("keyentry with lines lc rgb '#555555' lw 1.5 dt (5,4) title 'maneuver ends'");
  const std::string title = fmt::format(
      "Site {}: acceleration — peak {:.3g} µg, transient margin {} ({})", SiteTitle(s), s.peak_ug,
      Db(s.transient_margin_db), s.transient_compliant ? "complies" : "exceeds");
  script.Add(
      fmt::format("  set title {} noenhanced\n"
                  "  set xlabel 'time t (s)'\n"
                  "  set ylabel 'acceleration (µg, site frame)'\n"
                  "  set xzeroaxis lt 1 lc rgb '#999999' lw 1\n"
                  "  set key maxrows 2\n"
                  "  set samples 2\n"
                  "{}",
                  Quote(FigureTitle(options, title)),
                  VerticalMark(d.maneuver_end_s, fmt::format("t = {:g} s", d.maneuver_end_s))));
  script.Add(PlotCommand(elements));
  return {name, data.text(), script.Finish()};
}

Figure SettlingFigure(const StationData& d, const SiteData& s, const PlotOptions& options) {
  const std::string name = "settling_" + s.name;
  const std::string what = fmt::format(
      "residual acceleration |a| (µg) of site {} against the time since the maneuver ended (s)",
      s.name);
  DataFile data(name, what, "t - maneuver_end_s (s) and |a| (µg)");
  ScriptWriter script(name, what, {{d.log, d.label}, {d.summary, "station"}}, options, options.out,
                      kWriter);
  std::vector<double> tau, norm;
  for (size_t k = 0; k < d.t.size(); ++k) {
    if (d.t[k] < d.maneuver_end_s) continue;
    tau.push_back(d.t[k] - d.maneuver_end_s);
    norm.push_back(s.norm[k]);
  }
  if (tau.empty()) {
    throw InputError(
        fmt::format("{}: the log ends (t = {:g} s) before the maneuver does ({} = {:g} "
                    "s in {}): no residual vibration to draw",
                    d.log.string(), d.t.empty() ? 0.0 : d.t.back(), "station.maneuver_end_s",
                    d.maneuver_end_s, d.summary.string()));
  }
  // the envelope: the largest |a| from each instant on (it falls below a level where |a| does
  // for good)
  std::vector<double> envelope(norm.size());
  double peak = 0;
  for (size_t k = norm.size(); k-- > 0;) {
    if (std::isfinite(norm[k])) peak = std::max(peak, norm[k]);
    envelope[k] = peak;
  }
  const int index = data.Add(s.name + ", |a| (µg) after the maneuver", tau, norm);
  const int envelope_index =
      data.Add(s.name + ", largest |a| (µg) from then on (envelope)", tau, envelope);
  std::vector<std::string> elements = {
      fmt::format("datafile index {} using 1:2 with lines lc rgb '{}' lw 1 title '|a|'", index,
                  kPalette[5]),
      fmt::format("datafile index {} using 1:2 with lines lc rgb '{}' lw 2 title 'largest |a| from "
                  "then on'",
                  envelope_index, kPalette[0]),
      fmt::format("{0:.7g} with lines lc rgb '#C00000' lw 2 dt (9,3) title 'settle level {0:.3g} "
                  "µg'",
                  d.settle_level_ug)};
  std::string mark, verdict;
  if (s.settle_time_s) {
    verdict = fmt::format("settled after {:.3g} s", *s.settle_time_s);
    mark = VerticalMark(*s.settle_time_s, verdict);
    elements.push_back("keyentry with lines lc rgb '#555555' lw 1.5 dt (5,4) title " +
                       Quote(verdict));
  } else {
    verdict = "not settled";
    mark = fmt::format(
        "  set style textbox opaque noborder margins 1,1\n"
        "  set label 2 {} at graph 0.98, graph 0.05 right textcolor rgb '#C00000' noenhanced boxed "
        "front\n",
        Quote(fmt::format("not settled below {:.3g} µg by the end of the log", d.settle_level_ug)));
  }
  script.Add(fmt::format(
      "  set title {} noenhanced\n"
      "  set xlabel 'time since the maneuver ended, t - {:g} s (s)'\n"
      "  set ylabel 'residual acceleration |a| (µg)'\n"
      "  set logscale y\n"
      "  set format y '10^{{%L}}'\n"
      "  set mytics 10\n"
      "  set yrange [{:g}:{:g}]\n"
      "  set samples 2\n"
      "{}",
      Quote(FigureTitle(options,
                        fmt::format("Site {}: residual vibration — {}", SiteTitle(s), verdict))),
      d.maneuver_end_s, LogFloor(norm, d.settle_level_ug / 2),
      // the decade above both the data and the settle level, which is never on the top edge
      std::pow(10.0, std::ceil(std::log10(2 * std::max(peak, d.settle_level_ug)))), mark));
  script.Add(PlotCommand(elements));
  return {name, data.text(), script.Finish()};
}

}  // namespace

std::vector<std::string> StationPlotFigures(const std::string& site) {
  return {"spectrum_" + site, "accel_" + site, "settling_" + site};
}

std::vector<fs::path> WriteStationPlots(const fs::path& run_dir, const PlotOptions& options) {
  const PlotOptions opts = plot_internal::CheckedOptions(options);
  const StationData data = LoadStation(run_dir);  // everything is read before anything is written
  std::vector<Figure> figures;
  for (const SiteData& site : data.sites) {
    figures.push_back(SpectrumFigure(data, site, opts));
    figures.push_back(AccelFigure(data, site, opts));
    figures.push_back(SettlingFigure(data, site, opts));
  }
  plot_internal::CreateOutputDirectory(opts.out);
  std::vector<fs::path> written;
  for (const Figure& figure : figures) plot_internal::WriteFigure(figure, opts, &written);
  return written;
}

}  // namespace basereact
