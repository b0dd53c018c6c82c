#include "assembly/fastest.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sys/errors.h"

namespace basereact {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A site's margin (dB) and whether it complies, under the limit.
std::pair<double, bool> SiteMargin(const nlohmann::json& site, const ComplianceLimit& limit) {
  const double peak = site.value("peak_ug", kNaN);
  if (!limit.iss) {
    const double margin = 20 * std::log10(limit.peak_ug / peak);
    return {margin, peak <= limit.peak_ug};
  }
  const double band = site.value("worst_band_margin_db", kNaN);
  const double transient = site.value("transient_margin_db", kNaN);
  return {std::min(band, transient), site.value("compliant", false)};
}

const nlohmann::json* StationReport(const nlohmann::json& summary) {
  for (const char* key : {"station", "station_estimate"}) {
    auto it = summary.find(key);
    if (it != summary.end() && it->is_object() && it->contains("sites")) return &*it;
  }
  return nullptr;
}

std::string SiteNames(const nlohmann::json& sites) {
  std::string names;
  for (const auto& [name, site] : sites.items()) names += (names.empty() ? "" : ", ") + name;
  return names;
}

}  // namespace

ComplianceLimit ComplianceLimit::Parse(const std::string& text, const std::string& site) {
  ComplianceLimit limit;
  limit.site = site;
  if (text == "iss") return limit;
  const std::string prefix = "peak_ug=";
  if (text.rfind(prefix, 0) == 0) {
    try {
      size_t used = 0;
      const std::string value = text.substr(prefix.size());
      limit.peak_ug = std::stod(value, &used);
      if (used == value.size() && std::isfinite(limit.peak_ug) && limit.peak_ug > 0) {
        limit.iss = false;
        return limit;
      }
    } catch (const std::exception&) {
    }
  }
  throw InputError("--limit '" + text + "': give iss or peak_ug=X (X > 0, µg)");
}

std::string ComplianceLimit::ToString() const {
  return iss ? "iss" : fmt::format("peak_ug={:g}", peak_ug);
}

ProbeVerdict JudgeRun(const nlohmann::json& summary, const ComplianceLimit& limit) {
  ProbeVerdict v;
  v.status = summary.value("status", "failed");
  v.reason = summary.value("reason", "");
  v.margin_db = kNaN;
  if (v.status != "ok") return v;  // a run that failed or was stopped does not comply
  const nlohmann::json* report = StationReport(summary);
  if (!report) {
    throw InputError(
        "the run reports no station accelerations: use base = \"station\" (--base station), or "
        "[station] estimate = true on the mounted base");
  }
  const nlohmann::json& sites = (*report)["sites"];
  if (!limit.site.empty() && !sites.contains(limit.site)) {
    throw InputError("--site '" + limit.site + "': no such accelerometer site (the run has " +
                     SiteNames(sites) + ")");
  }
  v.compliant = true;
  v.margin_db = HUGE_VAL;
  for (const auto& [name, site] : sites.items()) {
    if (!limit.site.empty() && name != limit.site) continue;
    const auto [margin, ok] = SiteMargin(site, limit);
    v.compliant = v.compliant && ok;
    v.peak_ug = std::max(v.peak_ug, site.value("peak_ug", 0.0));
    if (!(margin >= v.margin_db)) {  // NaN margins bind
      v.margin_db = margin;
      v.worst_site = name;
    }
  }
  return v;
}

nlohmann::json SearchResult::ToJson() const {
  nlohmann::json j;
  j["fastest_s"] = fastest ? nlohmann::json(*fastest) : nlohmann::json();
  j["last_noncompliant_s"] =
      last_noncompliant ? nlohmann::json(*last_noncompliant) : nlohmann::json();
  j["at_min"] = at_min;
  j["gave_up"] = gave_up;
  j["interrupted"] = interrupted;
  j["monotone"] = monotone ? nlohmann::json(*monotone) : nlohmann::json();
  nlohmann::json list = nlohmann::json::array();
  for (const Probe& p : probes) {
    const ProbeVerdict& v = p.verdict;
    list.push_back(
        {{"duration_s", p.duration},
         {"status", v.status},
         {"reason", v.reason},
         {"compliant", v.compliant},
         {"margin_db", std::isfinite(v.margin_db) ? nlohmann::json(v.margin_db) : nlohmann::json()},
         {"peak_ug", v.peak_ug},
         {"worst_site", v.worst_site},
         {"check", p.check}});
  }
  j["probes"] = list;
  return j;
}

namespace {

void CheckOptions(const SearchOptions& o) {
  if (!(o.tol > 0 && o.tol < 1))
    throw InputError(fmt::format("--tol {}: must be in (0, 1)", o.tol));
  if (o.checks < 0) throw InputError(fmt::format("--check {}: must be >= 0", o.checks));
  if (!(o.min_duration > 0) || !(o.max_duration >= o.min_duration)) {
    throw InputError(
        fmt::format("durations: need 0 < min ({}) <= max ({}) s", o.min_duration, o.max_duration));
  }
  if (!(o.t_ref >= o.min_duration && o.t_ref <= o.max_duration)) {
    throw InputError(fmt::format("the scenario's duration {:.4g} s is outside [{:.4g}, {:.4g}] s",
                                 o.t_ref, o.min_duration, o.max_duration));
  }
}

// Monotone: no non-compliant probe longer than a compliant one.
bool Monotone(const std::vector<Probe>& probes) {
  double shortest_ok = HUGE_VAL, longest_bad = 0;
  for (const Probe& p : probes) {
    if (p.verdict.compliant) {
      shortest_ok = std::min(shortest_ok, p.duration);
    } else {
      longest_bad = std::max(longest_bad, p.duration);
    }
  }
  return longest_bad < shortest_ok;
}

// The geometric midpoint of the widest gap (by ratio) between consecutive probed durations.
double WidestGapMidpoint(const std::vector<Probe>& probes) {
  std::vector<double> t;
  for (const Probe& p : probes) t.push_back(p.duration);
  std::sort(t.begin(), t.end());
  double best = t.front(), ratio = 1;
  for (size_t i = 1; i < t.size(); ++i) {
    if (t[i] / t[i - 1] > ratio) {
      ratio = t[i] / t[i - 1];
      best = std::sqrt(t[i] * t[i - 1]);
    }
  }
  return best;
}

// Brackets and bisects (the header's steps 1-3) into r; false when interrupted.
bool Bisect(const SearchOptions& o, const std::function<bool(double)>& run,
            const std::function<bool()>& ok, SearchResult* r) {
  double lo = 0, hi = 0;  // non-compliant, compliant
  if (!run(o.t_ref)) return false;
  if (ok()) {
    hi = o.t_ref;
    while (lo == 0 && !r->at_min) {
      r->at_min = hi <= o.min_duration;
      if (r->at_min) break;
      const double t = std::max(o.min_duration, hi / 2);
      if (!run(t)) return false;
      (ok() ? hi : lo) = t;
    }
  } else {
    lo = o.t_ref;
    while (hi == 0) {
      if (lo >= o.max_duration) {
        r->gave_up = true;
        r->last_noncompliant = lo;
        return true;
      }
      const double t = std::min(o.max_duration, lo * 2);
      if (!run(t)) return false;
      (ok() ? hi : lo) = t;
    }
  }
  while (lo > 0 && hi - lo > o.tol * hi) {
    const double t = std::sqrt(lo * hi);
    if (!run(t)) return false;
    (ok() ? hi : lo) = t;
  }
  r->fastest = hi;
  if (lo > 0) r->last_noncompliant = lo;
  return true;
}

}  // namespace

SearchResult FindFastest(const SearchOptions& o,
                         const std::function<ProbeVerdict(double, bool)>& probe) {
  CheckOptions(o);
  SearchResult r;
  bool checking = false;
  // probes T; false when the search must end (interrupted)
  auto run = [&](double t) {
    r.probes.push_back({t, probe(t, checking), checking});
    if (r.probes.back().verdict.status == "interrupted") r.interrupted = true;
    return !r.interrupted;
  };
  auto ok = [&] { return r.probes.back().verdict.compliant; };
  if (!Bisect(o, run, ok, &r) || o.checks == 0) return r;
  checking = true;
  for (int i = 0; i < o.checks; ++i) {
    if (!run(WidestGapMidpoint(r.probes))) return r;
  }
  r.monotone = Monotone(r.probes);
  return r;
}

}  // namespace basereact
