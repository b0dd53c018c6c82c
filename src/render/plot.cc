#include "render/plot.h"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "io/log_reader.h"
#include "render/plot_internal.h"
#include "sys/errors.h"
#include "sys/files.h"
#include "sys/interrupt.h"
#include "sys/process.h"

namespace basereact {

namespace fs = std::filesystem;

namespace plot_internal {

// Replaces line breaks (which would end a gnuplot command or comment) with spaces.
std::string OneLine(std::string s) {
  for (char& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return s;
}

// `s` as a gnuplot single-quoted string: no escapes are processed inside, a quote is doubled.
std::string Quote(const std::string& s) {
  std::string out = "'";
  for (char c : OneLine(s)) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

// `s` quoted for a POSIX shell (for the re-run command in a script's comment).
std::string ShellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : OneLine(s)) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// Reads the columns `names` of a log.csv (io/log_reader.h). Throws InputError naming the file
// for a missing or malformed file, or listing every missing column.
std::vector<std::vector<double>> ReadColumns(const fs::path& file,
                                             const std::vector<std::string>& names) {
  RunLog log = ReadRunLog(file);
  std::vector<std::string> missing;
  for (const std::string& n : names) {
    if (log.Find(n) < 0) missing.push_back(n);
  }
  if (!missing.empty()) {
    throw InputError(fmt::format("{}: missing column{} {} (needed for the plots)", file.string(),
                                 missing.size() > 1 ? "s" : "", fmt::join(missing, ", ")));
  }
  if (log.rows.empty()) throw InputError(file.string() + ": no data rows");
  std::vector<std::vector<double>> columns;
  for (const std::string& n : names) columns.push_back(log.Column(n));
  return columns;
}

// The curve (t[k], y[k]) with non-finite samples dropped and, when longer than kMaxPoints,
// decimated for plotting speed: the samples are split into (kMaxPoints - 2) / 2 buckets of
// consecutive rows and each bucket keeps its minimum and its maximum, in time order, so every
// peak survives and the curve's envelope is exact; the first and last samples are always kept.
Curve Decimate(const std::vector<double>& t, const std::vector<double>& y) {
  Curve all;
  all.reserve(t.size());
  for (size_t k = 0; k < t.size(); ++k) {
    if (std::isfinite(t[k]) && std::isfinite(y[k])) all.emplace_back(t[k], y[k]);
  }
  if (all.size() <= kMaxPoints) return all;
  const size_t n = all.size(), buckets = (kMaxPoints - 2) / 2;
  Curve out;
  out.reserve(kMaxPoints);
  out.push_back(all.front());
  for (size_t b = 0; b < buckets; ++b) {
    size_t begin = b * n / buckets, end = (b + 1) * n / buckets;
    if (b == 0) begin = 1;
    if (b + 1 == buckets) end = n - 1;
    if (begin >= end) continue;
    size_t lo = begin, hi = begin;
    for (size_t k = begin; k < end; ++k) {
      if (all[k].second < all[lo].second) lo = k;
      if (all[k].second > all[hi].second) hi = k;
    }
    out.push_back(all[std::min(lo, hi)]);
    if (lo != hi) out.push_back(all[std::max(lo, hi)]);
  }
  out.push_back(all.back());
  return out;
}

DataFile::DataFile(const std::string& figure, const std::string& what, const std::string& columns) {
  text_ = fmt::format(
      "# basereact figure \"{}\": {}.\n"
      "# One block per curve (gnuplot: index N), columns {}.\n"
      "# Curves longer than {} samples are decimated for plotting speed: each of {} buckets of\n"
      "# consecutive samples keeps its minimum and maximum (peaks are kept), plus the first and\n"
      "# last sample. Non-finite samples are left out.\n",
      figure, what, columns, kMaxPoints, (kMaxPoints - 2) / 2);
}

int DataFile::Add(const std::string& comment, const std::vector<double>& t,
                  const std::vector<double>& y) {
  Curve curve = Decimate(t, y);
  if (curve.empty()) throw InputError("plot: " + OneLine(comment) + ": no finite samples");
  if (blocks_ > 0) text_ += "\n\n";
  text_ += fmt::format("# index {}: {} ({} of {} samples)\n", blocks_, OneLine(comment),
                       curve.size(), t.size());
  for (const auto& [x, v] : curve) text_ += fmt::format("{:.9g} {:.7g}\n", x, v);
  return blocks_++;
}

ScriptWriter::ScriptWriter(const std::string& figure, const std::string& what,
                           const std::vector<ScriptSource>& sources, const PlotOptions& options,
                           const fs::path& out, const std::string& writer) {
  const double scale =
      std::clamp(std::min(options.width / 900.0, options.height / 600.0), 0.67, 2.5);
  font_ = std::max(8, static_cast<int>(std::lround(12 * scale)));
  lw_ = scale;  // the terminals' linewidth factor (curves use lw 2)
  std::string formats;
  for (const auto& f : options.formats) formats += (formats.empty() ? "" : " ") + f;
  fs::path base = out / figure;
  s_ = fmt::format(
      "# basereact figure \"{0}\": {1}.\n"
      "# Written by {2} from the runs\n",
      figure, what, writer);
  for (size_t k = 0; k < sources.size(); ++k) {
    s_ +=
        fmt::format("#   {}: {} ({})\n", k + 1, OneLine(sources[k].log.string()), sources[k].label);
  }
  s_ += fmt::format(
      "# Restyle freely and re-run: gnuplot {0}\n"
      "# It writes outbase.'.'.FORMAT for each FORMAT in `formats` (png, svg, pdf); to choose:\n"
      "#   gnuplot -e \"formats = 'pdf'\" {0}\n"
      "if (!exists(\"outbase\")) outbase = {1}\n"
      "if (!exists(\"formats\")) formats = {2}\n"
      "datafile = {3}\n"
      "\n"
      "set encoding utf8\n"
      "# one colour per run, the same in every figure: solid (ls 1..) measured, dashed (ls 101..)"
      " desired\n",
      ShellQuote(base.string() + ".gp"), Quote(base.string()), Quote(formats),
      Quote(base.string() + ".dat"));
  for (size_t k = 0; k < kPalette.size(); ++k) {
    s_ += fmt::format("set style line {} lc rgb '{}' lw 2 dt solid\n", k + 1, kPalette[k]);
  }
  for (size_t k = 0; k < kPalette.size(); ++k) {
    s_ += fmt::format("set style line {} lc rgb '{}' lw 2 dt (7,4)\n", k + 101, kPalette[k]);
  }
  s_ += fmt::format(
      "set border 3 front lc rgb '#333333' lw 1\n"
      "set tics nomirror out scale 0.6 textcolor rgb '#222222'\n"
      "set mxtics 2\n"
      "set grid xtics ytics back lt 1 lc rgb '#e4e4e4' lw 1\n"
      "set key bmargin center horizontal Left reverse samplen 2.5 spacing 1.15 width 0 "
      "textcolor rgb '#222222'\n"
      "set title font ',{0}' textcolor rgb '#111111'\n"
      "set xlabel textcolor rgb '#111111'\n"
      "set ylabel textcolor rgb '#111111'\n"
      "set xrange [0:*]\n"
      "set autoscale xfixmax\n"
      "\n"
      "do for [fmt in formats] {{\n"
      "  if (fmt eq 'png') {{\n"
      "    set terminal pngcairo size {1},{2} enhanced font 'DejaVu Sans,{3}' background rgb "
      "'white' linewidth {4} rounded\n"
      "  }}\n"
      "  if (fmt eq 'svg') {{\n"
      "    set terminal svg size {1},{2} enhanced font 'DejaVu Sans,{3}' background rgb 'white' "
      "linewidth {4} rounded\n"
      "  }}\n"
      "  # pdf: the png's size at 72 dpi (cairo's point): text and lines keep their proportions\n"
      "  if (fmt eq 'pdf') {{\n"
      "    set terminal pdfcairo size {5:.4f}in,{6:.4f}in enhanced font 'DejaVu Sans,{3}' "
      "fontscale 1 background rgb 'white' linewidth {4} rounded\n"
      "  }}\n"
      "  if (fmt ne 'png' && fmt ne 'svg' && fmt ne 'pdf') {{\n"
      "    exit error 'unknown format '.fmt.' (png, svg, pdf)'\n"
      "  }}\n"
      "  set output outbase.'.'.fmt\n",
      title_font(), options.width, options.height, font_, Num(lw_), options.width / 72.0,
      options.height / 72.0);
}

std::string ScriptWriter::Num(double x) { return fmt::format("{:g}", x); }

// `prefix: title`, or `title` when there is no prefix.
std::string FigureTitle(const PlotOptions& options, const std::string& title) {
  return options.title.empty() ? title : OneLine(options.title) + ": " + title;
}

// A plot element, as text: `datafile index N using 1:2 with lines ls S title '...' noenhanced`.
std::string Element(int index, int style, const std::optional<std::string>& title, bool enhanced) {
  return fmt::format(
      "datafile index {} using 1:2 with lines ls {} {}", index, style,
      title ? "title " + Quote(*title) + (enhanced ? "" : " noenhanced") : std::string("notitle"));
}

// A `plot` command of `elements`, one per continued line.
std::string PlotCommand(const std::vector<std::string>& elements) {
  std::string s = "  plot ";
  for (size_t k = 0; k < elements.size(); ++k) {
    s += elements[k] + (k + 1 < elements.size() ? ", \\\n       " : "\n");
  }
  return s;
}

}  // namespace plot_internal

namespace {

using plot_internal::DataFile;
using plot_internal::Element;
using plot_internal::Figure;
using plot_internal::FigureTitle;
using plot_internal::kPalette;
using plot_internal::OneLine;
using plot_internal::PlotCommand;
using plot_internal::Quote;
using plot_internal::ReadColumns;
using plot_internal::ScriptSource;
using plot_internal::ScriptWriter;

// What the figures need of one run: time (s), cost G (dimensionless), reaction (N, N m) and
// end-effector acceleration magnitudes (m/s^2), one entry per log row.
struct RunData {
  std::string label;
  fs::path log;
  std::optional<double> w_force, w_moment;  // eq. 4 weights, from summary.json
  std::vector<double> t, cost;
  std::array<std::vector<double>, 3> force, moment;  // components x, y, z
  std::vector<double> force_norm, moment_norm, accel, accel_ref;
};

// Loads what the figures need of one run directory.
RunData LoadRun(const PlotRun& run) {
  RunData data;
  data.log = run.dir / "log.csv";
  static const std::vector<std::string> kColumns = {
      "t",  "cost",  "fx",    "fy",    "fz",        "mx",        "my",
      "mz", "ee_ax", "ee_ay", "ee_az", "ee_ref_ax", "ee_ref_ay", "ee_ref_az"};
  std::vector<std::vector<double>> c = ReadColumns(data.log, kColumns);
  data.t = std::move(c[0]);
  data.cost = std::move(c[1]);
  const size_t n = data.t.size();
  for (int i = 0; i < 3; ++i) {
    data.force[i] = std::move(c[2 + i]);
    data.moment[i] = std::move(c[5 + i]);
  }
  auto norm = [n](const std::vector<double>& x, const std::vector<double>& y,
                  const std::vector<double>& z) {
    std::vector<double> out(n);
    for (size_t k = 0; k < n; ++k) out[k] = std::sqrt(x[k] * x[k] + y[k] * y[k] + z[k] * z[k]);
    return out;
  };
  data.force_norm = norm(data.force[0], data.force[1], data.force[2]);
  data.moment_norm = norm(data.moment[0], data.moment[1], data.moment[2]);
  data.accel = norm(c[8], c[9], c[10]);
  data.accel_ref = norm(c[11], c[12], c[13]);

  // summary.json: the label and the cost weights (optional when a label is given)
  fs::path summary_file = run.dir / "summary.json";
  nlohmann::json summary;
  std::ifstream in(summary_file);
  if (in) {
    try {
      summary = nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {
      throw InputError(summary_file.string() + ": " + e.what());
    }
  }
  auto number = [&summary](const char* key) -> std::optional<double> {
    if (summary.is_object() && summary.contains(key) && summary[key].is_number()) {
      return summary[key].get<double>();
    }
    return std::nullopt;
  };
  data.w_force = number("w_force");
  data.w_moment = number("w_moment");
  data.label = OneLine(run.label);
  if (data.label.empty()) {
    for (const char* key : {"scenario", "planner", "base"}) {
      if (summary.is_object() && summary.contains(key) && summary[key].is_string()) {
        std::string value = summary[key].get<std::string>();
        if (!value.empty()) data.label += (data.label.empty() ? "" : " ") + value;
      }
    }
    if (data.label.empty()) {  // the directory's name
      fs::path dir = fs::absolute(run.dir).lexically_normal();
      data.label = (dir.has_filename() ? dir : dir.parent_path()).filename().string();
    }
    if (summary.is_object() && summary.contains("status") && summary["status"].is_string() &&
        summary["status"] != "ok") {
      data.label += " (" + summary["status"].get<std::string>() + ")";
    }
    data.label = OneLine(data.label);
  }
  return data;
}

// The cost's formula with its weights, e.g. "|F|² + |M|²" or "2|F|² + 0.5|M|²".
std::string CostFormula(double w_force, double w_moment) {
  auto term = [](double w, const char* v) {
    return (w == 1 ? std::string() : fmt::format("{:g}", w)) + v;
  };
  return term(w_force, "|F|²") + " + " + term(w_moment, "|M|²");
}

// The runs as a script's header names them.
std::vector<ScriptSource> Sources(const std::vector<RunData>& runs) {
  std::vector<ScriptSource> sources;
  for (const RunData& r : runs) sources.push_back({r.log, r.label});
  return sources;
}

int RunStyle(size_t run) { return static_cast<int>(run % kPalette.size()) + 1; }

Figure CostFigure(const std::vector<RunData>& runs, const PlotOptions& options,
                  const fs::path& out) {
  const std::string what = "cost G = W_F |F|^2 + W_M |M|^2 (dimensionless) against time t (s)";
  DataFile data("cost", what);
  ScriptWriter script("cost", what, Sources(runs), options, out);
  // one formula in the title when every run has the same known weights, else one per label
  bool same = std::all_of(runs.begin(), runs.end(), [&runs](const RunData& r) {
    return r.w_force && r.w_moment && *r.w_force == *runs[0].w_force &&
           *r.w_moment == *runs[0].w_moment;
  });
  std::string title = "Base reaction cost G";
  if (same) title += " = " + CostFormula(*runs[0].w_force, *runs[0].w_moment);
  std::vector<std::string> elements;
  for (size_t k = 0; k < runs.size(); ++k) {
    const RunData& r = runs[k];
    std::string label = r.label;
    if (!same && r.w_force && r.w_moment) {
      label += " (G = " + CostFormula(*r.w_force, *r.w_moment) + ")";
    }
    int index = data.Add(r.label + ", cost G", r.t, r.cost);
    elements.push_back(Element(index, RunStyle(k), label));
  }
  script.Add(fmt::format(
      "  set title {} noenhanced\n"
      "  set xlabel 'time t (s)'\n"
      "  set ylabel 'cost G{}'\n"
      "{}",
      Quote(FigureTitle(options, title)), options.log_cost ? " (log scale)" : "",
      // a log axis shows runs whose costs differ by orders of magnitude; G = 0 is left out
      options.log_cost ? "  set logscale y\n  set format y '10^{%L}'\n" : "  set yrange [0:*]\n"));
  script.Add(PlotCommand(elements));
  return {"cost", data.text(), script.Finish()};
}

// The reaction figure's two panels (force, moment): y labels and plot elements.
struct ReactionPanels {
  std::array<std::string, 2> ylabels = {"base force (N)", "base moment (N m)"};
  std::array<std::vector<std::string>, 2> elements;
};

// One run: its force (panel 0) and moment (panel 1) components. A planar arm's out-of-plane
// components, zero throughout, are named in the key with the zero line's style instead of drawn
// over it.
ReactionPanels SingleRunReactionPanels(const RunData& r, DataFile* data) {
  ReactionPanels panels;
  const char* axes = "xyz";
  for (int panel = 0; panel < 2; ++panel) {
    const auto& components = panel == 0 ? r.force : r.moment;
    const char symbol = panel == 0 ? 'F' : 'M';
    const char* name = panel == 0 ? "f" : "m";
    std::array<bool, 3> zero;
    for (int i = 0; i < 3; ++i) {
      zero[i] =
          std::all_of(components[i].begin(), components[i].end(), [](double v) { return v == 0; });
    }
    const bool all_zero = zero[0] && zero[1] && zero[2];
    for (int i = 0; i < 3; ++i) {
      int index = data->Add(fmt::format("{}, {}{}", r.label, name, axes[i]), r.t, components[i]);
      if (zero[i] && !all_zero) {
        panels.elements[panel].push_back(
            fmt::format("keyentry with lines lc rgb '#999999' lw 1 dt solid title '{}_{} ≡ 0'",
                        symbol, axes[i]));
        continue;
      }
      panels.elements[panel].push_back(
          Element(index, i + 1, fmt::format("{}_{}", symbol, axes[i]), /*enhanced=*/true));
    }
  }
  return panels;
}

// Several runs: |F| (panel 0) and |M| (panel 1) of each; the key is the bottom panel's.
ReactionPanels MultiRunReactionPanels(const std::vector<RunData>& runs, DataFile* data) {
  ReactionPanels panels;
  for (size_t k = 0; k < runs.size(); ++k) {
    const RunData& r = runs[k];
    int f = data->Add(r.label + ", |F|", r.t, r.force_norm);
    int m = data->Add(r.label + ", |M|", r.t, r.moment_norm);
    panels.elements[0].push_back(Element(f, RunStyle(k), std::nullopt));
    panels.elements[1].push_back(Element(m, RunStyle(k), r.label));
  }
  panels.ylabels = {"base force |F| (N)", "base moment |M| (N m)"};
  return panels;
}

// Where the reaction figure's panels and keys go (screen fractions, from the bottom).
struct ReactionLayout {
  double line = 0;                    // a line of text
  int key_cols = 1;                   // columns of the key, several runs
  double height = 0;                  // of each panel
  std::array<double, 2> panel_top{};  // top panel, bottom panel
};

// Explicit geometry, so that keys never overlap a panel, an axis label or each other: the title,
// then for a single run each panel with its key above it; for several runs one key (by run) under
// the bottom panel.
ReactionLayout LayOutReactionFigure(const std::vector<RunData>& runs, const PlotOptions& options,
                                    int font) {
  const bool single = runs.size() == 1;
  ReactionLayout layout;
  const double line = 1.25 * font / options.height;
  layout.line = line;
  auto key_height = [line](int rows) { return rows * 1.6 * line + 0.8 * line; };
  int key_rows = 1;
  if (!single) {
    size_t longest = 0;
    for (const auto& r : runs) longest = std::max(longest, r.label.size());
    const double char_px = 0.62 * font;  // generous DejaVu Sans average
    const double entry = (static_cast<double>(longest) + 6) * char_px;
    layout.key_cols =
        std::clamp(static_cast<int>(0.9 * options.width / entry), 1, static_cast<int>(runs.size()));
    key_rows = static_cast<int>((runs.size() + layout.key_cols - 1) / layout.key_cols);
  }
  const double title_h = 2.0 * line + 0.01, axis_h = 4.6 * line, gap = (single ? 1.0 : 1.8) * line;
  const double top = 1 - title_h - (single ? key_height(1) : 0);
  const double bottom = axis_h + (single ? 0 : key_height(key_rows));
  layout.height = (top - bottom - gap - (single ? key_height(1) : 0)) / 2;
  layout.panel_top = {top, bottom + layout.height};
  return layout;
}

// The script of both panels, each with its margins, labels, key and plot command.
void AddReactionPanels(const ReactionPanels& panels, const ReactionLayout& layout, bool single,
                       ScriptWriter* script) {
  for (int panel = 0; panel < 2; ++panel) {
    const bool upper = panel == 0;
    script->Add(fmt::format(
        "  # {} panel\n"
        "  set tmargin at screen {:.4f}\n"
        "  set bmargin at screen {:.4f}\n"
        "  set ylabel {}\n"
        "  set xlabel {}\n"
        "  set format x {}\n",
        upper ? "top" : "bottom", layout.panel_top[panel], layout.panel_top[panel] - layout.height,
        Quote(panels.ylabels[panel]), Quote(upper ? "" : "time t (s)"), Quote(upper ? "" : "% h")));
    if (single) {
      script->Add(fmt::format("  set key at screen 0.5, screen {:.4f} center bottom maxcols 3\n",
                              layout.panel_top[panel] + 0.2 * layout.line));
    } else if (upper) {
      script->Add("  unset key\n");
    } else {
      script->Add(fmt::format("  set key at screen 0.5, screen {:.4f} center bottom maxcols {}\n",
                              0.3 * layout.line, layout.key_cols));
    }
    script->Add(PlotCommand(panels.elements[panel]));
  }
}

Figure ReactionFigure(const std::vector<RunData>& runs, const PlotOptions& options,
                      const fs::path& out) {
  const bool single = runs.size() == 1;
  const std::string what =
      single ? "base reaction force components fx, fy, fz (N) and moment components mx, my, mz "
               "(N m) against time t (s)"
             : "base reaction force |F| (N) and moment |M| (N m) of each run against time t (s)";
  DataFile data("reaction", what);
  ScriptWriter script("reaction", what, Sources(runs), options, out);
  std::string title = "Base reaction";
  if (single) title += " — " + runs[0].label;
  script.Add(
      fmt::format("  set multiplot title {} noenhanced font ',{}'\n"
                  "  # the same left and right margins in both panels, so the time axes line up\n"
                  "  set lmargin 11\n"
                  "  set rmargin 4\n"
                  "  set xzeroaxis lt 1 lc rgb '#999999' lw 1\n"
                  "  set yrange [{}:*]\n"
                  "  unset title\n",
                  Quote(FigureTitle(options, title)), script.title_font(), single ? "*" : "0"));
  const ReactionPanels panels =
      single ? SingleRunReactionPanels(runs[0], &data) : MultiRunReactionPanels(runs, &data);
  AddReactionPanels(panels, LayOutReactionFigure(runs, options, script.font()), single, &script);
  script.Add("  unset multiplot\n");
  return {"reaction", data.text(), script.Finish()};
}

Figure EeAccelFigure(const std::vector<RunData>& runs, const PlotOptions& options,
                     const fs::path& out) {
  const std::string what =
      "end-effector acceleration magnitude |a| (m/s^2, world frame) against time t (s), measured "
      "and desired";
  DataFile data("ee_accel", what);
  ScriptWriter script("ee_accel", what, Sources(runs), options, out);
  std::vector<std::string> elements;
  for (size_t k = 0; k < runs.size(); ++k) {
    const RunData& r = runs[k];
    int measured = data.Add(r.label + ", measured |a|", r.t, r.accel);
    int desired = data.Add(r.label + ", desired |a|", r.t, r.accel_ref);
    elements.push_back(Element(measured, RunStyle(k), r.label));
    elements.push_back(Element(desired, RunStyle(k) + 100, std::nullopt));
  }
  // the line styles' meaning, in neutral grey
  elements.push_back("keyentry with lines lc rgb '#555555' lw 2 dt solid title 'measured'");
  elements.push_back("keyentry with lines lc rgb '#555555' lw 2 dt (7,4) title 'desired'");
  script.Add(
      fmt::format("  set title {} noenhanced\n"
                  "  set xlabel 'time t (s)'\n"
                  "  set ylabel 'end-effector acceleration |a| (m/s²)'\n"
                  "  set yrange [0:*]\n",
                  Quote(FigureTitle(options, "End-effector acceleration"))));
  script.Add(PlotCommand(elements));
  return {"ee_accel", data.text(), script.Finish()};
}

// Runs `gnuplot -d -e "outbase = '...'" script` (sys/process.h: no shell; -d: ignore the
// user's init file). Throws std::runtime_error when gnuplot is missing or fails (with its output).
void RunGnuplot(const std::string& gnuplot, const fs::path& script, const fs::path& outbase) {
  ProgramResult run =
      RunProgram({gnuplot, "-d", "-e", "outbase = " + Quote(outbase.string()), script.string()}, 0,
                 [] { return StopSignal() != 0; });
  ThrowIfStopped();  // stopped: gnuplot was asked to end
  if (!run.found) {
    throw std::runtime_error("gnuplot is missing: '" + gnuplot +
                             "' not found (install it: apt-get install gnuplot-nox)");
  }
  if (run.ok()) return;
  std::string output = run.output;
  while (!output.empty() && (output.back() == '\n' || output.back() == ' ')) output.pop_back();
  std::string how =
      run.exit_code >= 0 ? fmt::format("exit status {}", run.exit_code) : "killed by a signal";
  throw std::runtime_error("gnuplot failed on " + script.string() + " (" + how + "):\n" + output);
}

// cairo (1.16) stamps PDFs with the time of writing: replaces it with a fixed one of the same
// length (the cross-reference offsets stay valid), so PDFs are deterministic too.
void FixPdfDate(const fs::path& pdf) {
  std::string bytes;
  {
    std::ifstream in(pdf, std::ios::binary);
    if (!in) throw std::runtime_error(pdf.string() + ": gnuplot wrote no PDF");
    std::ostringstream s;
    s << in.rdbuf();
    bytes = s.str();
  }
  const std::string key = "/CreationDate (D:";
  size_t pos = bytes.find(key);
  if (pos == std::string::npos) return;
  pos += key.size();
  size_t end = bytes.find(')', pos);
  const std::string fixed = "19700101000000Z";
  if (end == std::string::npos || end - pos != fixed.size()) return;  // not D:YYYYMMDDHHmmSSZ
  bytes.replace(pos, fixed.size(), fixed);
  std::ofstream out(pdf, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw std::runtime_error(pdf.string() + ": cannot write");
}

}  // namespace

const std::vector<std::string>& PlotFigures() {
  static const auto* figures = new std::vector<std::string>{"cost", "reaction", "ee_accel"};
  return *figures;
}

namespace plot_internal {

PlotOptions CheckedOptions(const PlotOptions& options) {
  if (options.out.empty()) throw InputError("plot: no output directory");
  if (options.width < 100 || options.height < 100 || options.width > 10000 ||
      options.height > 10000) {
    throw InputError(fmt::format("plot: size {}x{} pixels out of range (100..10000)", options.width,
                                 options.height));
  }
  PlotOptions opts = options;
  opts.formats.clear();
  for (const auto& f : options.formats) {
    if (f != "png" && f != "svg" && f != "pdf") {
      throw InputError("plot: unknown format '" + f + "' (png, svg, pdf)");
    }
    if (std::find(opts.formats.begin(), opts.formats.end(), f) == opts.formats.end()) {
      opts.formats.push_back(f);
    }
  }
  if (opts.formats.empty()) throw InputError("plot: no output format");
  opts.out = fs::absolute(options.out).lexically_normal();
  if (opts.out.string().find_first_of("\n\r") != std::string::npos) {
    throw InputError("plot: output directory contains a line break: " + opts.out.string());
  }
  return opts;
}

void CreateOutputDirectory(const fs::path& out) {
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) {
    throw std::runtime_error(out.string() + ": cannot create the output directory" +
                             (ec ? " (" + ec.message() + ")" : ""));
  }
}

// Writes OUT/<name>.dat, OUT/<name>.gp and OUT/<name>.<format> per format (gnuplot writes
// temporary files, renamed once it has succeeded); appends them to `written`.
void WriteFigure(const Figure& figure, const PlotOptions& opts, std::vector<fs::path>* written) {
  const fs::path base = opts.out / figure.name;
  fs::path dat = base, gp = base;
  dat += ".dat";
  gp += ".gp";
  WriteFileAtomically(dat, figure.data);
  written->push_back(dat);
  WriteFileAtomically(gp, figure.script);
  written->push_back(gp);
  const fs::path tmp = opts.out / fmt::format(".{}.tmp{}", figure.name, getpid());
  auto tmp_file = [&tmp](const std::string& format) {
    fs::path p = tmp;
    p += "." + format;
    return p;
  };
  std::error_code ec;
  try {
    RunGnuplot(opts.gnuplot, gp, tmp);
    for (const auto& format : opts.formats) {
      if (format == "pdf") FixPdfDate(tmp_file(format));
      fs::path final = base;
      final += "." + format;
      fs::rename(tmp_file(format), final);
      written->push_back(final);
    }
  } catch (...) {
    for (const auto& format : opts.formats) fs::remove(tmp_file(format), ec);
    throw;
  }
}

}  // namespace plot_internal

namespace {

using plot_internal::CheckedOptions;
using plot_internal::CreateOutputDirectory;
using plot_internal::WriteFigure;

// The box-plot figure of `series` (DistributionPlot).
Figure DistributionFigure(const std::vector<DistributionSeries>& series, const std::string& name,
                          const std::string& what, const std::string& axis,
                          const PlotOptions& opts) {
  std::string data = fmt::format(
      "# {}: one block per series (gnuplot: index N), column 2 the value; only values > 0 "
      "(log axis)\n",
      OneLine(what));
  std::string xtics;
  for (size_t k = 0; k < series.size(); ++k) {
    const std::vector<double>& v = series[k].values;
    const long dropped = std::count_if(v.begin(), v.end(), [](double x) { return !(x > 0); });
    std::string label = OneLine(series[k].label);
    if (dropped > 0) label += fmt::format(" ({} ≤ 0)", dropped);
    data += fmt::format("# {}\n", label);
    int drawn = 0;
    for (size_t i = 0; i < v.size(); ++i) {
      if (!(v[i] > 0)) continue;
      data += fmt::format("{} {}\n", k + 1, v[i]);  // gnuplot needs a point per block
      ++drawn;
    }
    if (drawn == 0) data += fmt::format("{} NaN\n", k + 1);
    data += "\n\n";
    xtics += fmt::format("{}{} {}", xtics.empty() ? "" : ", ", Quote(label), k + 1);
  }
  ScriptWriter script(name, what, {}, opts, opts.out);
  script.Add(fmt::format(
      "  unset key\n"
      "  set title {}\n"
      "  set ylabel {}\n"
      "  set logscale y\n"
      "  set format y '10^{{%L}}'\n"
      "  set xrange [0.4:{}]\n"
      "  set xtics ({}) rotate by -30 nomirror\n"
      "  set style fill solid 0.25 border -1\n"
      "  set style boxplot outliers pointtype 6\n"
      "  set boxwidth 0.5\n",
      Quote(FigureTitle(opts, what)), Quote(OneLine(axis)), series.size() + 0.6, xtics));
  std::vector<std::string> elements;
  for (size_t k = 0; k < series.size(); ++k) {
    elements.push_back(
        fmt::format("datafile index {0} using 1:2 with boxplot ls {1}, datafile index {0} using "
                    "($1 + 0.3):2 with points pt 7 ps 0.4 lc rgb '{2}'",
                    k, k % kPalette.size() + 1, kPalette[k % kPalette.size()]));
  }
  script.Add(PlotCommand(elements));
  return {name, data, script.Finish()};
}

}  // namespace

std::vector<fs::path> WriteDistributionPlot(const std::vector<DistributionSeries>& series,
                                            const std::string& name, const std::string& what,
                                            const std::string& axis, const PlotOptions& options) {
  if (series.empty()) throw InputError("plot: no series to draw");
  const PlotOptions opts = CheckedOptions(options);
  CreateOutputDirectory(opts.out);
  std::vector<fs::path> written;
  WriteFigure(DistributionFigure(series, name, what, axis, opts), opts, &written);
  return written;
}

std::vector<fs::path> WritePlots(const std::vector<PlotRun>& runs, const PlotOptions& options) {
  if (runs.empty()) throw InputError("plot: no runs to plot");
  const PlotOptions opts = CheckedOptions(options);
  const fs::path& out = opts.out;

  // every log is read before anything is written
  std::vector<RunData> data;
  for (const auto& run : runs) data.push_back(LoadRun(run));
  for (size_t k = 0; k < data.size(); ++k) {  // distinct legend entries
    for (size_t j = 0; j < k; ++j) {
      if (data[j].label == data[k].label) {
        data[k].label += fmt::format(" #{}", k + 1);
        break;
      }
    }
  }
  CreateOutputDirectory(out);
  std::vector<fs::path> written;
  for (const Figure& figure : {CostFigure(data, opts, out), ReactionFigure(data, opts, out),
                               EeAccelFigure(data, opts, out)}) {
    WriteFigure(figure, opts, &written);
  }
  return written;
}

}  // namespace basereact
