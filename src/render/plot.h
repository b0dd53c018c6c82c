// Paper-style figures of run directories (log.csv, summary.json), drawn by gnuplot (run as a
// separate program; Debian package gnuplot-nox). Every figure keeps the gnuplot script and the
// data file that made it next to it, so a user can restyle it and re-run `gnuplot OUT/cost.gp`.
#ifndef BASEREACT_RENDER_PLOT_H_
#define BASEREACT_RENDER_PLOT_H_

#include <filesystem>
#include <string>
#include <vector>

namespace basereact {

// One run to plot.
struct PlotRun {
  std::filesystem::path dir;  // a run directory (log.csv, summary.json)
  std::string label;          // legend entry; empty: "<scenario> <planner> <base>" (summary.json)
};

// Where and how the figures are written.
struct PlotOptions {
  std::filesystem::path out;                          // output directory (created)
  std::vector<std::string> formats = {"png", "svg"};  // any of png, svg, pdf
  int width = 900, height = 600;                      // pixels (png); svg/pdf scaled to match
  std::string title;                                  // prefix of every figure's title, or empty
  std::string gnuplot = "gnuplot";                    // the gnuplot executable (PATH lookup)
  bool log_cost = false;                              // the cost figure on a logarithmic y axis
};

// The figures WritePlots draws, in the order it draws them: "cost", "reaction", "ee_accel".
const std::vector<std::string>& PlotFigures();

// Draws every figure of `runs` (one colour per run, the same in every figure) into options.out:
//   "cost"      the cost G = W_F |F|^2 + W_M |M|^2 (eq. 4; log.csv column `cost`, dimensionless)
//               against time t (s), one curve per run (paper Figs 4, 8, 9, 11);
//   "reaction"  the base reaction against t, two stacked panels: for a single run the force
//               components fx, fy, fz (N) and the moment components mx, my, mz (N m) (components
//               that are zero throughout, e.g. a planar arm's fz, mx, my, are not drawn but named
//               "≡ 0" in the panel's key); for several runs |F| (N) and |M| (N m) of each run;
//   "ee_accel"  the magnitude |a| (m/s^2) of the end effector's linear acceleration (world frame)
//               against t, measured (ee_ax..ee_az) solid and desired (ee_ref_ax..ee_ref_az) dashed
//               per run (paper Fig 5).
// For each figure it writes OUT/<figure>.dat (the curves, computed from the logs; curves longer
// than 4000 samples are decimated keeping each bucket's minimum and maximum), OUT/<figure>.gp
// (the gnuplot script; it refers to OUT by absolute path) and OUT/<figure>.<format> per format,
// each atomically (a temporary file, then renamed). Output is deterministic: the same inputs give
// byte-identical files (PDF included). Returns the files written, in that order. An empty label
// from a summary.json whose status is not "ok" gets " (<status>)" appended; repeated labels get
// " #<k>". A last log line cut short (no newline; a run killed while logging) is dropped.
// Throws InputError (sys/errors.h) naming the file for a missing or unreadable log, a missing
// column or bad options, and std::runtime_error when gnuplot is missing (the message says
// apt-get install gnuplot-nox) or fails (with gnuplot's stderr).
std::vector<std::filesystem::path> WritePlots(const std::vector<PlotRun>& runs,
                                              const PlotOptions& options);

// One box of a distribution figure: a label and its values.
struct DistributionSeries {
  std::string label;
  std::vector<double> values;
};

// A box plot per series on a logarithmic value axis (Monte Carlo distributions of `bench
// --seeds`): the box from the first to the third quartile with the median, whiskers to the
// furthest value within 1.5 interquartile ranges (gnuplot's boxplot), the values beyond as open
// circles, and every value as a dot beside its box. `what`: the figure's title; `axis`: the
// value axis's label (with its unit). Values <= 0 cannot be drawn on the log axis: they are left
// out and counted in the series' label. Writes OUT/<name>.dat, .gp and .<format> as WritePlots
// does; returns them. Throws as WritePlots.
std::vector<std::filesystem::path> WriteDistributionPlot(
    const std::vector<DistributionSeries>& series, const std::string& name, const std::string& what,
    const std::string& axis, const PlotOptions& options);

}  // namespace basereact

#endif  // BASEREACT_RENDER_PLOT_H_
