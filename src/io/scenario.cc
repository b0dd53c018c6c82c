#include "io/scenario.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sstream>

#include "core/build_info.h"
#include "core/errors.h"
#include "core/rotation.h"
#include "io/params.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

fs::path DataDir() { return fs::path(DataDirectory()); }

std::optional<Eigen::Vector3d> Vector3(Params& p, const std::string& key) {
  if (!p.Has(key)) {
    p.Numbers(key, {});  // marks the key as known
    return std::nullopt;
  }
  std::vector<double> v = p.Numbers(key, {});
  if (v.size() == 2) v.push_back(0.0);  // planar shorthand
  if (v.size() != 3) p.Fail(key, "expected 2 or 3 numbers");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

// Applies "a.b.c=value" to the table, creating tables on the way.
void ApplyOverride(toml::table* root, const std::string& assignment) {
  size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set '" + assignment + "': expected KEY=VALUE");
  }
  std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);

  // the value: TOML if it parses, a plain string otherwise
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text);
  } catch (const toml::parse_error&) {
    parsed = toml::table{{"v", text}};
  }

  // walk the dotted key
  toml::table* table = root;
  std::stringstream parts(key);
  std::string part, next;
  std::getline(parts, part, '.');
  while (std::getline(parts, next, '.')) {
    toml::node* child = table->get(part);
    if (!child) {
      table->insert(part, toml::table{});
      child = table->get(part);
    }
    if (!child->is_table()) throw InputError("--set '" + key + "': '" + part + "' is not a table");
    table = child->as_table();
    part = next;
  }
  table->insert_or_assign(part, *parsed.get("v"));
}

void ParseInitial(Params& p, Scenario* s) {
  s->q_deg = p.Numbers("q_deg", {});
  s->ik_seed_deg = p.Numbers("ik_seed_deg", {});
  for (long j : p.Integers("locked", {})) s->locked.push_back(static_cast<int>(j));
  if (s->q_deg.empty() == s->ik_seed_deg.empty()) {
    p.Fail("q_deg", "give exactly one of q_deg (angles) and ik_seed_deg (IK to the start pose)");
  }
  p.Finish();
}

void ParseTask(Params& p, Scenario* s) {
  std::string space = p.String("space", "position2d");
  auto parsed = ParseTaskSpace(space);
  if (!parsed) p.Fail("space", "unknown task space '" + space + "' (position2d, pose2d, position3d, pose3d)");
  s->space = *parsed;
  s->start = Vector3(p, "start");
  s->end = Vector3(p, "end");
  s->displacement = Vector3(p, "displacement");
  s->start_rpy = Vector3(p, "start_rpy");
  s->end_rpy = Vector3(p, "end_rpy");
  if (s->end.has_value() == s->displacement.has_value()) {
    p.Fail("end", "give exactly one of end and displacement");
  }
  s->limits.linear_accel = p.Number("linear_accel", 0);
  s->limits.angular_accel = p.Number("angular_accel", 0);
  s->limits.duration = p.Number("duration", 0);
  for (const auto& [key, value] : {std::pair<const char*, double>{"linear_accel", s->limits.linear_accel},
                                    {"angular_accel", s->limits.angular_accel},
                                    {"duration", s->limits.duration}}) {
    if (value < 0) p.Fail(key, "must be >= 0");
  }
  p.Finish();
}

void ParseSim(Params& p, Scenario* s) {
  s->dt = p.Number("dt", s->dt);
  s->integrator = p.String("integrator", s->integrator);
  s->hold = p.Number("hold", s->hold);
  s->log_every = static_cast<int>(p.Integer("log_every", s->log_every));
  if (!(s->dt > 0 && s->dt <= 0.01)) p.Fail("dt", "must be in (0, 0.01] s");
  if (s->integrator != "RK4" && s->integrator != "Euler") p.Fail("integrator", "RK4 or Euler");
  if (s->hold < 0) p.Fail("hold", "must be >= 0");
  if (s->log_every < 1) p.Fail("log_every", "must be >= 1");
  p.Finish();
}

void ParsePlan(Params& p, Scenario* s) {
  s->plan_steps = static_cast<int>(p.Integer("steps", s->plan_steps));
  s->w_force = p.Number("w_force", s->w_force);
  s->w_moment = p.Number("w_moment", s->w_moment);
  s->path_gains.kp = p.Number("path_kp", s->path_gains.kp);
  s->path_gains.kd = p.Number("path_kd", s->path_gains.kd);
  if (s->plan_steps < 1) p.Fail("steps", "must be >= 1");
  if (s->w_force < 0) p.Fail("w_force", "must be >= 0");
  if (s->w_moment < 0) p.Fail("w_moment", "must be >= 0");
  if (s->w_force == 0 && s->w_moment == 0)
    p.Fail("w_force", "w_force and w_moment are both 0: G would be 0 whatever the arm does");
  p.Finish();
}

void ParseControl(Params& p, Scenario* s) {
  s->tracking.kp = p.Number("kp", s->tracking.kp);
  s->tracking.kd = p.Number("kd", s->tracking.kd);
  p.Finish();
}

void ParseFloating(Params& p, Scenario* s) {
  if (p.Has("base_mass")) s->base_mass = p.Number("base_mass", 0);
  else p.Number("base_mass", 0);
  s->base_inertia = Vector3(p, "base_inertia");
  if (s->base_mass && !(*s->base_mass > 0)) p.Fail("base_mass", "must be > 0");
  if (s->base_inertia && !(s->base_inertia->minCoeff() > 0)) p.Fail("base_inertia", "must be > 0");
  p.Finish();
}

// A sweep axis from `key = [values]` (context names the source in messages).
SweepAxis SweepFromNode(const std::string& key, const toml::node& node, const std::string& context) {
  const toml::array* values = node.as_array();
  if (!values || values->empty()) {
    throw InputError(context + ": '" + key + "' must be a non-empty array of the values to sweep");
  }
  if (key.empty() || key == "sweep" || key.rfind("sweep.", 0) == 0) {
    throw InputError(context + ": '" + key + "' cannot be swept");
  }
  SweepAxis axis{key, {}};
  for (const toml::node& v : *values) {
    std::ostringstream text;
    if (const toml::array* a = v.as_array()) {
      text << *a;
    } else if (const toml::table* t = v.as_table()) {
      text << *t;
    } else {
      v.visit([&text](const auto& value) { text << value; });
    }
    axis.values.push_back(text.str());
  }
  return axis;
}

}  // namespace

std::vector<std::string> BuiltinScenarios() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(DataDir() / "scenarios")) {
    if (entry.path().extension() == ".toml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

fs::path ResolveScenario(const std::string& name_or_path) {
  if (fs::is_regular_file(name_or_path)) return name_or_path;
  fs::path builtin = DataDir() / "scenarios" / (name_or_path + ".toml");
  if (name_or_path.find('/') == std::string::npos && fs::is_regular_file(builtin)) return builtin;
  std::string known;
  for (const std::string& n : BuiltinScenarios()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown scenario '" + name_or_path + "': not a file nor a built-in (" + known + ")");
}

Scenario LoadScenario(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  Scenario s;
  s.file = ResolveScenario(name_or_path);
  s.name = s.file.stem().string();
  const std::string file = s.file.string();
  try {
    s.table = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << file << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
        << e.description();
    throw InputError(msg.str());
  }
  for (const std::string& o : overrides) ApplyOverride(&s.table, o);

  // top level
  Params top(&s.table, file);
  s.description = top.String("description", "");
  s.arm = top.String("arm", "");
  s.base = top.String("base", "mounted");
  s.planner = top.String("planner", "pseudoinverse");
  std::string model = top.String("model", "");
  std::string plan_model = top.String("plan_model", "");
  if (s.base != "mounted" && s.base != "floating") top.Fail("base", "mounted or floating");
  // [planners.*] and the strategy-dependent defaults (compensated, arm_planner, variant, the
  // default model and plan_model) are the assembly layer's (assembly/strategy.h)
  if (const toml::table* planners = top.Table("planners")) {
    for (const auto& [name, node] : *planners) {
      if (!node.is_table()) throw InputError(file + ": [planners." + std::string(name.str()) + "] must be a table");
    }
  }
  s.arm_planner = s.planner;
  auto resolve = [&](const std::string& path) {
    return fs::path(path).is_absolute() ? fs::path(path) : s.file.parent_path() / path;
  };
  if (!model.empty()) s.model = resolve(model);
  if (!plan_model.empty()) s.plan_model = resolve(plan_model);
  if (model.empty() && s.arm.empty()) top.Fail("arm", "give arm (model family) or model (an MJCF path)");

  // tables
  auto table = [&](const char* key, void (*parse)(Params&, Scenario*), bool required) {
    const toml::table* t = top.Table(key);
    if (!t && required) top.Fail(key, "missing table");
    Params p(t, file + ": [" + key + "]");
    parse(p, &s);
  };
  table("initial", ParseInitial, true);
  table("task", ParseTask, true);
  table("sim", ParseSim, false);
  table("plan", ParsePlan, false);
  table("control", ParseControl, false);
  table("floating", ParseFloating, false);
  if (const toml::table* sweep = top.Table("sweep")) {
    for (const auto& [key, node] : *sweep) {
      s.sweep.push_back(SweepFromNode(std::string(key.str()), node, file + ": [sweep]"));
    }
  }
  top.Finish();
  return s;
}

SweepAxis ParseSweepAxis(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError("--sweep '" + text + "': expected KEY=[v1, v2, ...]");
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text.substr(eq + 1));
  } catch (const toml::parse_error& e) {
    throw InputError("--sweep '" + text + "': the values must be a TOML array, e.g. [10, 20, 40]");
  }
  return SweepFromNode(text.substr(0, eq), *parsed.get("v"), "--sweep");
}

}  // namespace basereact
