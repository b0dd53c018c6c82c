// The fastest compliant maneuver: the shortest duration of the scenario's path, time-scaled
// (the minimum-time cycloid shape stretched or compressed: CartesianPath::Limits::time_scaled),
// that keeps the laboratory's accelerometer sites within a limit. Each probe is a full simulated
// run judged from its summary's station report (station/station_monitor.h); the search here is
// independent of how a probe runs, so that it can be tested against a known answer.
//
// The search (FindFastest), on durations T (s):
//   1. probe T_ref (the scenario's own duration: the minimum time its acceleration limits allow,
//      or its duration);
//   2. bracket: halve T while the probe complies (down to min_duration), or double it while it
//      does not (up to max_duration);
//   3. bisect the bracket [lo non-compliant, hi compliant] at its geometric mean until
//      hi - lo <= tol hi; the answer is hi, the shortest compliant duration probed.
// It gives up at max_duration (no compliant probe: `fastest` is empty, the last non-compliant
// duration is reported) and stops at min_duration when even that complies (`at_min`).
// Bisection assumes compliance is monotone in the duration (every probe it makes agrees with
// that by construction); `checks` extra probes inside the probed range, each at the geometric
// midpoint of the widest gap between the durations probed so far, test the assumption:
// `monotone` says whether every probe, checks included, does.
#ifndef BASEREACT_ASSEMBLY_FASTEST_H_
#define BASEREACT_ASSEMBLY_FASTEST_H_

#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace basereact {

// What a probe must meet, at every site or the named one.
struct ComplianceLimit {
  // true: the ISS requirements (the vibratory one-third-octave limit over the 100-s interval
  // and the transient limit: the site's `compliant`); false: peak |a| <= peak_ug
  bool iss = true;
  double peak_ug = 0;  // µg, > 0 when !iss
  std::string site;    // a site name; empty: every site

  // "iss" or "peak_ug=X" (X > 0, µg); throws InputError otherwise.
  static ComplianceLimit Parse(const std::string& limit, const std::string& site);
  std::string ToString() const;  // "iss" or "peak_ug=X"
};

// A probe's verdict.
struct ProbeVerdict {
  bool compliant = false;
  // the binding margin (dB, >= 0 within the limit): iss the smallest of the sites' worst-band
  // and transient margins, peak_ug 20 log10(peak_ug / peak) at the worst site; NaN for a run
  // that did not finish
  double margin_db = 0;
  double peak_ug = 0;      // largest peak |a| over the judged sites (µg)
  std::string worst_site;  // the site with the smallest margin
  std::string status;      // the run's: ok, failed (a failed run does not comply), interrupted
  std::string reason;      // a failed run's reason
};

// The verdict of a run from its summary.json: its "station" report, else its "station_estimate"
// (the mounted base's rigid-station estimate). Throws InputError when the summary of a finished
// run has neither (the base gives no accelerations) or the named site is not in it (the message
// lists the sites).
ProbeVerdict JudgeRun(const nlohmann::json& summary, const ComplianceLimit& limit);

struct SearchOptions {
  double t_ref = 0;         // first probe (s), > 0
  double tol = 0.02;        // relative width of the final bracket, in (0, 1)
  double min_duration = 0;  // shortest probe (s), > 0
  double max_duration = 0;  // longest probe (s), >= t_ref
  int checks = 0;           // monotonicity checks after the search, >= 0
};

struct Probe {
  double duration = 0;  // s
  ProbeVerdict verdict;
  bool check = false;  // a monotonicity check, not part of the search
};

struct SearchResult {
  std::vector<Probe> probes;                // in the order probed
  std::optional<double> fastest;            // the shortest compliant duration probed (s)
  std::optional<double> last_noncompliant;  // the longest non-compliant duration below it (s)
  bool at_min = false;       // the shortest allowed duration complies: faster was not probed
  bool gave_up = false;      // no compliant duration up to max_duration
  bool interrupted = false;  // a probe was interrupted (stop request): the search ended there
  // with checks: every non-compliant probe is shorter than every compliant one (false: the
  // answer is the bisection's, and the probes say where compliance is not monotone); without:
  // unknown
  std::optional<bool> monotone;

  nlohmann::json ToJson() const;
};

// Runs the search with `probe(T, check)` the verdict of a run of duration T (check: a
// monotonicity check). Throws InputError on bad
// options (non-positive durations, tol outside (0, 1), t_ref outside [min, max]).
SearchResult FindFastest(const SearchOptions& options,
                         const std::function<ProbeVerdict(double, bool)>& probe);

}  // namespace basereact

#endif  // BASEREACT_ASSEMBLY_FASTEST_H_
