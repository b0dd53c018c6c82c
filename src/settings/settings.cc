#include "settings/settings.h"

#include <cmath>

#include "sys/errors.h"

namespace basereact {

void SettingsSource::Fail(const std::string& key, const std::string& problem) const {
  throw InputError(context() + ": key '" + key + "': " + problem);
}

void NoSettings::Absent(const std::string& key) const { Fail(key, "absent"); }

bool Range::Contains(double v) const {
  if (std::isnan(v)) return false;
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Range::Text() const {
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi) {
    return fmt::format("{}{:g}, {:g}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  }
  if (has_lo) return fmt::format("{} {:g}", lo_open ? ">" : ">=", lo);
  if (has_hi) return fmt::format("{} {:g}", hi_open ? "<" : "<=", hi);
  return "any";
}

std::string RangeProblem(const Range& range, double value, bool integer) {
  if (range.Contains(value)) return "";
  const bool interval = std::isfinite(range.lo) && std::isfinite(range.hi);
  return std::string("must be ") + (integer && interval ? "an integer " : "") +
         (interval ? "in " : "") + range.Text();
}

std::any SettingsSchema::Defaults() const {
  NoSettings empty(name() + " defaults");
  return Parse(empty);
}

namespace {

// Markdown table cells: pipes escaped, '<' written as an entity (no HTML tags).
std::string Cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|')
      out += "\\|";
    else if (c == '<')
      out += "&lt;";
    else
      out += c;
  }
  return out;
}

}  // namespace

std::string SettingsTable(const SettingsSchema& schema, bool markdown) {
  return SettingsTable(schema.Info(), markdown);
}

std::string SettingsTable(const std::vector<SettingInfo>& info, bool markdown) {
  std::string out;
  if (markdown) {
    out += "| key | type | default | range | unit | description |\n";
    out += "|---|---|---|---|---|---|\n";
    for (const SettingInfo& s : info) {
      const std::string value =
          s.default_is_note ? Cell(s.default_value) : "`" + Cell(s.default_value) + "`";
      out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", s.key, s.type, value, Cell(s.range),
                         Cell(s.unit), Cell(s.doc));
    }
    return out;
  }
  for (const SettingInfo& s : info) {
    out += fmt::format("  {:<18} {:<16} default {}\n", s.key, s.type, s.default_value);
    if (!s.range.empty()) out += fmt::format("  {:<18} range {}\n", "", s.range);
    if (!s.unit.empty()) out += fmt::format("  {:<18} unit {}\n", "", s.unit);
    out += fmt::format("  {:<18} {}\n", "", s.doc);
  }
  return out;
}

}  // namespace basereact
