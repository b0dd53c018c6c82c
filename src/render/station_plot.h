// Figures of what the laboratory feels (docs/microgravity.md): per accelerometer site of a run with
// base = "station", the one-third-octave band RMS against the ISS vibratory limit, the
// acceleration time history and the residual vibration after the maneuver. Drawn by gnuplot as
// render/plot.h's figures are, each with its .dat and .gp beside it.
#ifndef BASEREACT_RENDER_STATION_PLOT_H_
#define BASEREACT_RENDER_STATION_PLOT_H_

#include <filesystem>
#include <string>
#include <vector>

#include "render/plot.h"

namespace basereact {

// The figures WriteStationPlots draws for the site `site`, in the order it draws them:
// "spectrum_<site>", "accel_<site>", "settling_<site>".
std::vector<std::string> StationPlotFigures(const std::string& site);

// Draws the station figures of the run directory `run_dir` into options.out, for every site of
// summary.json's "station" key (sites in the key's order, which is alphabetical):
//   "spectrum_<site>"  one-third-octave band RMS (µg, vector sum of the axes, the summary's
//                      "bands") as steps from each band's lower to its upper edge, against the
//                      ISS vibratory limit curve (VibratoryLimitUg over 0.01-300 Hz), log-log;
//                      thin lines: the per-axis band RMS, the summary's ("axis_rms_ug": the
//                      full-rate record), else computed from log.csv (its own dt, the
//                      first interval_s seconds) with ThirdOctaveBandRms3, when the log's time
//                      steps are uniform; the worst band marked with its margin (dB); the title
//                      says "complies" or "exceeds" (vibratory_compliant);
//   "accel_<site>"     the site's acceleration x, y, z (µg, site frame) against t (s), the
//                      maneuver's end (maneuver_end_s) marked, the transient peak limit
//                      (±1000 µg) drawn when the data's peak is at least a tenth of it;
//   "settling_<site>"  |a| (µg, log axis) against t - maneuver_end_s (s) from the maneuver's end,
//                      the settle level (settle_level_ug) as a horizontal line, the settle time
//                      marked, or "not settled" when it is null.
// settle_time_s is read as seconds after maneuver_end_s (the time the site took to settle).
// log.csv needs t and NAME_ax_ug, NAME_ay_ug, NAME_az_ug per site NAME. Writes
// OUT/<figure>.dat, .gp and .<format> per format as WritePlots does (deterministic, atomic) and
// returns them in that order, site after site. Everything is read before anything is written.
// Throws InputError naming the file for a summary.json that is missing, unreadable or has no
// "station" key (not a station run), a station key not in the contract's shape (naming the
// key), a site name unfit for a file name, a missing log or column (naming it) and bad options;
// std::runtime_error when gnuplot is missing or fails.
std::vector<std::filesystem::path> WriteStationPlots(const std::filesystem::path& run_dir,
                                                     const PlotOptions& options);

}  // namespace basereact

#endif  // BASEREACT_RENDER_STATION_PLOT_H_
