#include "io/results.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace basereact {

Effort DeviceEffort(const nlohmann::json& j) {
  Effort e;
  if (!j.contains("added_mass")) return e;
  e.added_mass = j["added_mass"];
  for (const auto& [name, v] : j["compensator_diagnostics"].items()) {
    if (name.rfind("h_rw_", 0) == 0)
      e.wheel_momentum = std::max(e.wheel_momentum, v["peak_abs"].get<double>());
  }
  for (const auto& [name, v] : j["device_joints"].items()) {
    if (name.rfind("pm_", 0) == 0) e.stroke = std::max(e.stroke, v["peak_abs_q"].get<double>());
    if (name.rfind("arm2_", 0) == 0)
      e.arm2_speed = std::max(e.arm2_speed, v["peak_abs_qd"].get<double>());
  }
  if (j.contains("thruster_impulse")) e.impulse = j["thruster_impulse"];
  e.saturated_ticks = j["saturation"]["ticks"];
  if (j.contains("thruster_impulse")) {
    e.text = fmt::format("{:.3g} kg; impulse {:.3g} N s", e.added_mass, e.impulse);
  } else if (e.arm2_speed > 0) {
    e.text = fmt::format("{:.3g} kg; arm 2 up to {:.3g} rad/s", e.added_mass, e.arm2_speed);
  } else {
    e.text = fmt::format("{:.3g} kg; wheel {:.3g} N m s, stroke {:.3g} m", e.added_mass,
                         e.wheel_momentum, e.stroke);
  }
  if (e.saturated_ticks > 0) e.text += fmt::format("; saturated {} ticks", e.saturated_ticks);
  return e;
}

const std::vector<std::string>& ResultColumns() {
  static const std::vector<std::string> kColumns = {
      "peak_force", "peak_moment", "rms_force", "rms_moment", "peak_cost", "t_peak_cost",
      "cost_integral", "cost_step_sum", "max_path_err", "max_ori_err", "final_path_err",
      "final_joint_speed", "maneuver_time", "base_max_displacement", "base_max_rotation",
      "added_mass", "wheel_momentum", "stroke", "thruster_impulse", "arm2_peak_speed",
      "saturated_ticks", "plan_calls", "sim_steps", "path_c", "final_ori_err", "peak_step_cost",
      "t_peak_cost_first_half", "t_peak_cost_second_half",
      // station base: over its accelerometer sites, the largest peak (µg), the smallest
      // worst-band and transient margins (dB), 1 when every site complies
      "station_peak_ug", "station_band_margin_db", "station_transient_margin_db",
      "station_compliant",
      // planning work counted (rollout ticks per maneuver tick), not timed: no timing column
      "plan_rollout_ticks_per_tick",
      // timings (kTimingColumns)
      "wall_s", "plan_reset_ms", "plan_time_per_step_us", "sim_steps_per_s",
      // the same in mj_steps of the machine (planning-cost.md)
      "mj_step_us", "plan_cost_steps_per_tick", "loop_cost_steps"};
  return kColumns;
}

namespace {

// The station columns from a summary's "station" (none without one). A margin the summary
// holds as null (+inf: no energy) counts as +inf.
std::map<std::string, double> StationValues(const nlohmann::json& j) {
  std::map<std::string, double> v;
  if (!j.contains("station") || !j["station"].contains("sites")) return v;
  auto margin = [](const nlohmann::json& x) { return x.is_number() ? x.get<double>() : INFINITY; };
  double peak = 0, band = INFINITY, transient = INFINITY;
  bool compliant = true;
  for (const auto& [name, site] : j["station"]["sites"].items()) {
    peak = std::max(peak, site.value("peak_ug", 0.0));
    band = std::min(band, margin(site["worst_band_margin_db"]));
    transient = std::min(transient, margin(site["transient_margin_db"]));
    compliant = compliant && site.value("compliant", false);
  }
  v["station_peak_ug"] = peak;
  v["station_band_margin_db"] = band;
  v["station_transient_margin_db"] = transient;
  v["station_compliant"] = compliant ? 1 : 0;
  return v;
}

}  // namespace

void FillFromSummary(const nlohmann::json& j, ResultRow* row) {
  row->values.assign(ResultColumns().size(), std::nullopt);
  row->planner_info.clear();
  if (j.contains("planner_info") && j["planner_info"].is_object()) {
    for (const auto& [key, value] : j["planner_info"].items()) {
      if (value.is_string()) row->planner_info[key] = value.get<std::string>();
    }
  }
  row->arm_cost_integral.reset();
  if (j.contains("arm_cost_integral") && j["arm_cost_integral"].is_number()) {
    row->arm_cost_integral = j["arm_cost_integral"].get<double>();
  }
  const bool effort = j.contains("added_mass");
  Effort e = DeviceEffort(j);
  const std::map<std::string, double> station = StationValues(j);
  for (size_t i = 0; i < ResultColumns().size(); ++i) {
    const std::string& c = ResultColumns()[i];
    if (c == "added_mass" || c == "wheel_momentum" || c == "stroke" || c == "thruster_impulse" ||
        c == "arm2_peak_speed" || c == "saturated_ticks") {
      if (!effort) continue;
      row->values[i] = c == "added_mass"         ? e.added_mass
                       : c == "wheel_momentum"   ? e.wheel_momentum
                       : c == "stroke"           ? e.stroke
                       : c == "thruster_impulse" ? e.impulse
                       : c == "arm2_peak_speed"  ? e.arm2_speed
                                                 : static_cast<double>(e.saturated_ticks);
    } else if (c.rfind("station_", 0) == 0) {
      if (station.count(c)) row->values[i] = station.at(c);
    } else if (j.contains(c) && j[c].is_number()) {
      row->values[i] = j[c].get<double>();
    }
  }
}

std::optional<double> ResultRow::Value(const std::string& column) const {
  const auto& c = ResultColumns();
  const size_t i = std::find(c.begin(), c.end(), column) - c.begin();
  return i < values.size() ? values[i] : std::nullopt;
}

nlohmann::json ResultRow::ToJson() const {
  nlohmann::json j = {
      {"id", id},         {"name", name},       {"scenario", scenario},        {"sweep", sweep},
      {"point", point},   {"planner", planner}, {"strategy", strategy},        {"base", base},
      {"status", status}, {"reason", reason},   {"planner_info", planner_info}};
  nlohmann::json v = nlohmann::json::object();
  for (size_t i = 0; i < values.size(); ++i) {
    if (values[i]) v[ResultColumns()[i]] = *values[i];
  }
  j["values"] = v;
  if (seed) j["seed"] = *seed;
  if (arm_cost_integral) j["arm_cost_integral"] = *arm_cost_integral;
  return j;
}

ResultRow ResultRow::FromJson(const nlohmann::json& j) {
  ResultRow r;
  r.id = j.at("id");
  r.name = j.at("name");
  r.scenario = j.at("scenario");
  r.sweep = j.at("sweep");
  r.point = j.at("point");
  r.planner = j.at("planner");
  r.strategy = j.value("strategy", r.planner);
  r.base = j.at("base");
  r.planner_info = j.value("planner_info", std::map<std::string, std::string>{});
  r.status = j.at("status");
  r.reason = j.at("reason");
  if (j.contains("seed")) r.seed = j["seed"].get<long>();
  if (j.contains("arm_cost_integral")) r.arm_cost_integral = j["arm_cost_integral"].get<double>();
  r.values.assign(ResultColumns().size(), std::nullopt);
  const nlohmann::json& v = j.at("values");
  for (size_t i = 0; i < ResultColumns().size(); ++i) {
    if (v.contains(ResultColumns()[i])) r.values[i] = v[ResultColumns()[i]].get<double>();
  }
  return r;
}

namespace {

std::string Number(std::optional<double> v, const char* format = "{:.4g}") {
  return v ? fmt::format(fmt::runtime(format), *v) : "-";
}

}  // namespace

std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c == '\n' ? ' ' : c;
  }
  return out + "\"";
}

std::string MarkdownCell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') {
      out += "\\|";
    } else {
      out += c == '\n' ? ' ' : c;
    }
  }
  return out;
}

std::string ResultsCsv(const std::vector<ResultRow>& rows) {
  std::string out = "id,name,scenario,point,sweep,planner,strategy,base,status,reason";
  for (const std::string& c : ResultColumns()) out += "," + c;
  out += "\n";
  for (const ResultRow& r : rows) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{}", r.id, CsvField(r.name),
                       CsvField(r.scenario), r.point, CsvField(r.sweep), r.planner,
                       CsvField(r.strategy), r.base, r.status, CsvField(r.reason));
    for (const std::optional<double>& v : r.values) out += v ? fmt::format(",{}", *v) : ",";
    out += "\n";
  }
  return out;
}

std::string ResultsMarkdown(const std::vector<ResultRow>& rows) {
  // groups in the order of their first run: (scenario, point) then base
  std::vector<std::pair<std::string, std::vector<const ResultRow*>>> groups;
  std::map<std::string, size_t> index;
  for (const ResultRow& r : rows) {
    std::string key = fmt::format("{}|{}|{}", r.scenario, r.point, r.base);
    if (!index.count(key)) {
      index[key] = groups.size();
      std::string title =
          r.scenario + (r.sweep.empty() ? "" : " (" + r.sweep + ")") + ", " + r.base;
      groups.push_back({title, {}});
    }
    groups[index[key]].second.push_back(&r);
  }
  std::string md;
  for (auto& [title, runs] : groups) {
    // ok runs by cost integral (ties by planner name), then the others
    std::stable_sort(runs.begin(), runs.end(), [](const ResultRow* a, const ResultRow* b) {
      const bool oa = a->status == "ok", ob = b->status == "ok";
      if (oa != ob) return oa;
      if (!oa) return a->id < b->id;
      double ga = a->Value("cost_integral").value_or(INFINITY),
             gb = b->Value("cost_integral").value_or(INFINITY);
      return ga != gb ? ga < gb : a->planner < b->planner;
    });
    std::optional<double> reference;
    for (const ResultRow* r : runs) {
      if (r->planner == "unoptimized" && r->status == "ok") reference = r->Value("cost_integral");
    }
    const bool station = std::any_of(runs.begin(), runs.end(), [](const ResultRow* r) {
      return r->Value("station_peak_ug").has_value();
    });
    md += "### " + title +
          "\n\n"
          "| rank | planner | status | ∫G dt | unoptimized / this | peak F (N) | peak M (N m) | "
          "max path err (m) | device effort |" +
          std::string(station ? " peak µg | band margin (dB) | transient margin (dB) | complies |"
                              : "") +
          "\n|---|---|---|---|---|---|---|---|---|" + (station ? "---|---|---|---|" : "") + "\n";
    int rank = 0;
    for (const ResultRow* r : runs) {
      const bool ok = r->status == "ok";
      std::optional<double> g = r->Value("cost_integral");
      std::string ratio = "-";
      if (ok && reference && g && *g > 0) ratio = fmt::format("{:.3g}", *reference / *g);
      if (ok && reference && g && *g == 0) ratio = "inf";
      std::string effort = "-";
      if (r->Value("added_mass")) {
        effort = fmt::format("{:.3g} kg", *r->Value("added_mass"));
        if (r->Value("saturated_ticks").value_or(0) > 0) {
          effort += fmt::format(", saturated {:.0f} ticks", *r->Value("saturated_ticks"));
        }
      }
      md += fmt::format(
          "| {} | {} | {} | {} | {} | {} | {} | {} | {} |", ok ? std::to_string(++rank) : "-",
          r->planner,
          ok ? "ok" : r->status + (r->reason.empty() ? "" : ": " + MarkdownCell(r->reason)),
          Number(g), ratio, Number(r->Value("peak_force")), Number(r->Value("peak_moment")),
          Number(r->Value("max_path_err"), "{:.2g}"), effort);
      if (station) {
        const std::optional<double> complies = r->Value("station_compliant");
        md += fmt::format(" {} | {} | {} | {} |", Number(r->Value("station_peak_ug"), "{:.3g}"),
                          Number(r->Value("station_band_margin_db"), "{:.1f}"),
                          Number(r->Value("station_transient_margin_db"), "{:.1f}"),
                          complies ? (*complies > 0 ? "yes" : "**no**") : "-");
      }
      md += "\n";
    }
    md += "\n";
  }
  return md + CostMarkdown(rows);
}

std::string CostMarkdown(const std::vector<ResultRow>& rows) {
  std::string md =
      std::string(kCostHeading) +
      "\n\nTimings (they vary from run to run): per run, one bare mj_step of its model (µs), "
      "the planning time per maneuver tick and the loop time per tick in mj_steps "
      "(docs/planning-cost.md).\n\n| run | mj_step (µs) | plan cost (mj_steps/tick) | loop cost "
      "(mj_steps/tick) |\n|---|---|---|---|\n";
  for (const ResultRow& r : rows) {
    if (r.status != "ok") continue;
    md += fmt::format("| {} | {} | {} | {} |\n", r.name, Number(r.Value("mj_step_us"), "{:.3g}"),
                      Number(r.Value("plan_cost_steps_per_tick"), "{:.3g}"),
                      Number(r.Value("loop_cost_steps"), "{:.3g}"));
  }
  return md + "\n";
}

}  // namespace basereact
