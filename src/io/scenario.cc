#include "io/scenario.h"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "model/rotation.h"
#include "settings/params.h"
#include "settings/registry.h"
#include "sys/build_info.h"
#include "sys/errors.h"
#include "sys/files.h"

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
  if (s->robot && !s->robot->home.empty()) {  // [robot] home: the keyframe's angles
    if (!s->q_deg.empty() || !s->ik_seed_deg.empty()) {
      p.Fail("q_deg", "give exactly one of [robot] home, [initial] q_deg and ik_seed_deg");
    }
    s->q_deg = s->composed.home_deg;
  } else if (s->q_deg.empty() == s->ik_seed_deg.empty()) {
    p.Fail("q_deg", "give exactly one of q_deg (angles) and ik_seed_deg (IK to the start pose)");
  }
  p.Finish();
}

void ParseTask(Params& p, Scenario* s) {
  std::string space = p.String("space", "position2d");
  auto parsed = ParseTaskSpace(space);
  if (!parsed)
    p.Fail("space", "unknown task space '" + space + "' (position2d, pose2d, position3d, pose3d)");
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
  const std::string profile = p.String("profile", "limits");
  if (profile != "limits" && profile != "time-scaled")
    p.Fail("profile", "'limits' or 'time-scaled', not '" + profile + "'");
  s->limits.time_scaled = profile == "time-scaled";
  if (s->limits.time_scaled && !(s->limits.duration > 0))
    p.Fail("profile", "'time-scaled' needs a duration > 0 (the minimum-time shape over it)");
  for (const auto& [key, value] :
       {std::pair<const char*, double>{"linear_accel", s->limits.linear_accel},
        {"angular_accel", s->limits.angular_accel},
        {"duration", s->limits.duration}}) {
    if (value < 0) p.Fail(key, "must be >= 0");
  }
  p.Finish();
}

void ParseSim(Params& p, Scenario* s) {
  s->dt = p.Number("dt", s->dt);
  s->integrator = p.String("integrator", s->integrator);
  s->hold_given = p.Has("hold");
  s->hold = p.Number("hold", s->hold);
  s->log_every = static_cast<int>(p.Integer("log_every", s->log_every));
  s->hold_log_every = static_cast<int>(p.Integer("hold_log_every", s->hold_log_every));
  if (!(s->dt > 0 && s->dt <= 0.01)) p.Fail("dt", "must be in (0, 0.01] s");
  if (s->integrator != "RK4" && s->integrator != "Euler") p.Fail("integrator", "RK4 or Euler");
  if (s->hold < 0) p.Fail("hold", "must be >= 0");
  if (s->log_every < 1) p.Fail("log_every", "must be >= 1");
  if (s->hold_log_every < 0) p.Fail("hold_log_every", "must be >= 0 (0: the base's default)");
  p.Finish();
}

void ParsePlan(Params& p, Scenario* s) {
  s->plan_steps = static_cast<int>(p.Integer("steps", s->plan_steps));
  s->w_force = p.Number("w_force", s->w_force);
  s->w_moment = p.Number("w_moment", s->w_moment);
  s->path_gains.kp = p.Number("path_kp", s->path_gains.kp);
  s->path_gains.kd = p.Number("path_kd", s->path_gains.kd);
  s->tuned_duration = p.Number("tuned_duration", s->tuned_duration);
  if (s->plan_steps < 1) p.Fail("steps", "must be >= 1");
  if (s->w_force < 0) p.Fail("w_force", "must be >= 0");
  if (!(s->tuned_duration > 0)) p.Fail("tuned_duration", "must be > 0 s");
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
  if (p.Has("base_mass"))
    s->base_mass = p.Number("base_mass", 0);
  else
    p.Number("base_mass", 0);
  s->base_inertia = Vector3(p, "base_inertia");
  if (s->base_mass && !(*s->base_mass > 0)) p.Fail("base_mass", "must be > 0");
  if (s->base_inertia && !(s->base_inertia->minCoeff() > 0)) p.Fail("base_inertia", "must be > 0");
  p.Finish();
}

// Settings table of strategy `name` (may be null).
const toml::table* StrategyTable(const Scenario& s, const std::string& name) {
  const toml::table* planners = s.table["planners"].as_table();
  return planners ? (*planners)[name].as_table() : nullptr;
}

}  // namespace

std::shared_ptr<const StrategyConfig> ParseStrategySettings(const Scenario& s,
                                                            const std::string& name) {
  const toml::table* table = StrategyTable(s, name);  // null: the defaults
  const PlannerEntry& entry = FindPlanner(name);
  return entry.bind(
      ParseSettings(entry.settings(), table, s.file.string() + ": [planners." + name + "]"));
}

namespace {

// Each [planners.<name>] table must name a strategy and parse against its declaration; the
// parsed settings by strategy name.
std::map<std::string, std::shared_ptr<const StrategyConfig>> ParsePlannerTables(
    const toml::table* planners, const Scenario& s) {
  std::map<std::string, std::shared_ptr<const StrategyConfig>> parsed;
  if (!planners) return parsed;
  for (const auto& [name, node] : *planners) {
    std::string n(name.str());
    FindPlanner(n);  // the error listing the known names
    if (!node.is_table()) {
      throw InputError(s.file.string() + ": [planners." + n + "] must be a table");
    }
    parsed[n] = ParseStrategySettings(s, n);
  }
  return parsed;
}

// Strategy `name`'s settings: parsed from its table, or its defaults when it has none.
std::shared_ptr<const StrategyConfig> SettingsFor(
    const std::map<std::string, std::shared_ptr<const StrategyConfig>>& parsed, const Scenario& s,
    const std::string& name) {
  auto it = parsed.find(name);
  return it != parsed.end() ? it->second : ParseStrategySettings(s, name);
}

// ---- LoadScenario's steps ---------------------------------------------------------------------

// The file's table with the overrides applied.
toml::table ReadScenarioTable(const fs::path& path, const std::vector<std::string>& overrides) {
  const std::string file = path.string();
  toml::table table;
  try {
    table = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << file << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
        << e.description();
    throw InputError(msg.str());
  }
  for (const std::string& o : overrides) ApplyOverride(&table, o);
  return table;
}

// The top-level keys of the scenario itself; model and plan_model as written.
void ParseTopLevel(Params& top, Scenario* s, std::string* model, std::string* plan_model) {
  s->description = top.String("description", "");
  s->arm = top.String("arm", "");
  s->base = top.String("base", "mounted");
  s->planner = top.String("planner", "pseudoinverse");
  *model = top.String("model", "");
  *plan_model = top.String("plan_model", "");
  if (s->base != "mounted" && s->base != "floating" && s->base != "station") {
    top.Fail("base", "mounted, floating or station");
  }
}

// The strategy, every [planners.*] table parsed, and for a compensated strategy its arm planner
// and model variant.
void ParseStrategy(Params& top, Scenario* s) {
  s->compensated = FindPlanner(s->planner).compensated();
  const std::map<std::string, std::shared_ptr<const StrategyConfig>> parsed =
      ParsePlannerTables(top.TomlTable("planners"), *s);
  s->strategy_settings = SettingsFor(parsed, *s, s->planner);
  s->arm_planner = s->planner;
  if (s->compensated) {
    s->arm_planner = s->strategy_settings->ArmPlanner();
    s->variant = s->strategy_settings->Variant();
    if (s->variant == "thrusters" && s->base != "floating") {
      throw InputError(s->file.string() +
                       ": thrusters are modelled on floating bases only (MuJoCo applies no "
                       "force from a site actuator on a welded base); use base = \"floating\"");
    }
    s->arm_planner_settings = SettingsFor(parsed, *s, s->arm_planner);
  } else {
    s->arm_planner_settings = s->strategy_settings;
  }
}

// [robot]: the spec, relative paths from the scenario's directory.
RobotSpec ParseRobotSpec(const toml::table* table, Scenario* s) {
  Params p(table, s->file.string() + ": [robot]");
  RobotSpec r;
  auto resolve = [&](const std::string& path) {
    return fs::absolute(fs::path(path).is_absolute() ? fs::path(path)
                                                     : s->file.parent_path() / path)
        .lexically_normal();
  };
  const std::string mjcf = p.String("mjcf", ""), urdf = p.String("urdf", "");
  if (mjcf.empty() == urdf.empty()) {
    p.Fail(mjcf.empty() ? "mjcf" : "urdf",
           "give exactly one of mjcf (the manipulator's MJCF file) and urdf (its URDF file), "
           "relative to the scenario");
  }
  (mjcf.empty() ? r.urdf : r.mjcf) = resolve(mjcf.empty() ? urdf : mjcf);
  if (const toml::table* packages = p.TomlTable("packages")) {
    if (r.urdf.empty()) p.Fail("packages", "package:// paths are URDF's: give urdf");
    for (const auto& [name, dir] : *packages) {
      if (!dir.is_string() || dir.as_string()->get().empty()) {
        p.Fail("packages", "a table of package name = \"its directory\"");
      }
      r.packages[std::string(name.str())] = resolve(dir.as_string()->get());
    }
  }
  r.balance_inertia = p.Bool("balanceinertia", false);
  if (r.balance_inertia && r.urdf.empty()) {
    p.Fail("balanceinertia", "for a URDF; an MJCF says so in its own <compiler>");
  }
  r.armature = p.Has("armature") && (*table)["armature"].is_number()
                   ? std::vector<double>{p.Number("armature", 0)}
                   : p.Numbers("armature", {});
  if (std::any_of(r.armature.begin(), r.armature.end(), [](double a) { return !(a >= 0); })) {
    p.Fail("armature", "kg m^2, >= 0: one number (every arm joint) or one per arm joint");
  }
  r.base = p.String("base", "");
  if (r.base.empty()) p.Fail("base", "the name of the body the arm is mounted on");
  r.tip_site = p.String("tip", "");
  r.tip_body = p.String("tip_body", "");
  const std::vector<double> offset = p.Numbers("tip_offset", {0, 0, 0});
  if (offset.size() != 3) p.Fail("tip_offset", "3 numbers (m, in the tip body's frame)");
  std::copy(offset.begin(), offset.end(), r.tip_offset.begin());
  if (r.tip_site.empty() == r.tip_body.empty()) {
    p.Fail("tip", "give exactly one of tip (a site) and tip_body (a body, with tip_offset)");
  }
  if (!r.urdf.empty() && !r.tip_site.empty()) {
    p.Fail("tip", "a URDF has no sites: give tip_body (a link) and tip_offset");
  }
  if (p.Has("joints")) {
    const toml::array* joints = (*table)["joints"].as_array();
    if (!joints) p.Fail("joints", "an array of joint names");
    for (const toml::node& j : *joints) {
      if (!j.is_string()) p.Fail("joints", "an array of joint names");
      r.joints.push_back(std::string(*j.value<std::string>()));
    }
  }
  p.Accept("joints");
  r.home = p.String("home", "");
  if (!r.urdf.empty() && !r.home.empty()) {
    p.Fail("home", "a URDF has no keyframes: give [initial] q_deg or ik_seed_deg");
  }
  r.contacts = p.Bool("contacts", false);
  r.floating = s->base == "floating";
  p.Finish();
  return r;
}

// [robot]: the composed model, written once per content under the temporary directory.
void ComposeRobot(Params& top, const toml::table* table, Scenario* s) {
  if (!s->arm.empty()) top.Fail("arm", "give exactly one of arm, model and [robot]");
  s->robot = ParseRobotSpec(table, s);
  // the run directory's scenario.toml then runs from anywhere
  toml::table* robot = s->table["robot"].as_table();
  const bool urdf = !s->robot->urdf.empty();
  robot->erase(urdf ? "mjcf" : "urdf");  // an empty one (run --robot)
  robot->insert_or_assign(urdf ? "urdf" : "mjcf",
                          (urdf ? s->robot->urdf : s->robot->mjcf).string());
  if (!s->robot->packages.empty()) {
    toml::table packages;
    for (const auto& [name, dir] : s->robot->packages) packages.insert(name, dir.string());
    robot->insert_or_assign("packages", std::move(packages));
  }
  std::string variant;
  try {
    s->composed = ComposeRobotModel(*s->robot);
    if (s->compensated) variant = RobotVariantXml(s->composed.xml, s->variant, s->robot->floating);
  } catch (const InputError& e) {
    throw InputError(s->file.string() + ": " + e.what());
  }
  const fs::path dir = fs::temp_directory_path() / "basereact-robot";
  fs::create_directories(dir);
  auto cached = [&](const std::string& xml) {
    const fs::path file = dir / fmt::format("{:016x}.xml", std::hash<std::string>{}(xml));
    if (!fs::is_regular_file(file)) WriteFileAtomically(file, xml);
    return file;
  };
  s->model = cached(s->composed.xml);
  if (s->compensated) {  // the planner's model is the arm alone
    s->plan_model = s->model;
    s->model = cached(variant);
  }
}

// The MJCF run and, for compensated strategies, the planner's model of the arm alone.
void ResolveModels(Params& top, const std::string& model, const std::string& plan_model,
                   Scenario* s) {
  auto resolve = [&](const std::string& path) {
    return fs::path(path).is_absolute() ? fs::path(path) : s->file.parent_path() / path;
  };
  if (const toml::table* robot = top.TomlTable("robot")) {
    if (!model.empty()) top.Fail("model", "give exactly one of arm, model and [robot]");
    ComposeRobot(top, robot, s);
  } else if (model.empty()) {
    if (s->arm.empty()) {
      top.Fail("arm", "give arm (model family), model (an MJCF path) or [robot] (docs/robot.md)");
    }
    std::string suffix = s->compensated ? "_" + s->variant : "";
    const std::string base = s->base == "station" ? "mounted" : s->base;  // composed from it
    s->model = DataDir() / "models" / (s->arm + "_" + base + suffix + ".xml");
  } else {
    s->model = resolve(model);
  }
  if (s->compensated && s->robot) {
    if (!plan_model.empty()) top.Fail("plan_model", "[robot] composes the arm alone itself");
  } else if (s->compensated) {
    if (!plan_model.empty()) {
      s->plan_model = resolve(plan_model);
    } else if (!s->arm.empty()) {
      s->plan_model = DataDir() / "models" / (s->arm + "_mounted.xml");
    } else {
      top.Fail("plan_model",
               "a compensated strategy with an explicit model needs plan_model "
               "(the arm alone) or arm");
    }
  } else if (!plan_model.empty()) {
    top.Fail("plan_model", "only compensated strategies (base-actuators, balancing-arm) use it");
  }
}

void ParseRealismTable(Params& p, Scenario* s) { s->realism = ParseRealism(p); }

// [station.sites]: a table per site, {body = "station" | "rack", pos = [x, y, z]}.
std::vector<StationSite> ParseStationSites(Params& p) {
  std::vector<StationSite> sites;
  const toml::table* t = p.TomlTable("sites");
  if (!t) return sites;
  for (const auto& [name, node] : *t) {
    const toml::table* site = node.as_table();
    if (!site) p.Fail("sites." + std::string(name.str()), "a table {body = ..., pos = [x, y, z]}");
    Params q(site, p.context() + " sites." + std::string(name.str()));
    StationSite s{std::string(name.str()), q.String("body", "station"), {0, 0, 0}};
    const std::vector<double> pos = q.Numbers("pos", {0, 0, 0});
    if (pos.size() != 3) q.Fail("pos", "3 numbers (m, from the arm's base)");
    std::copy(pos.begin(), pos.end(), s.pos.begin());
    q.Finish();
    sites.push_back(s);
  }
  return sites;
}

std::array<double, 3> Three(Params& p, const std::string& key, const std::array<double, 3>& v) {
  const std::vector<double> x = p.Numbers(key, {v.begin(), v.end()});
  if (x.size() != 3) p.Fail(key, "3 numbers");
  return {x[0], x[1], x[2]};
}

void ParseStation(Params& p, Scenario* s) {
  StationSettings& st = s->station;
  st.mass_kg = p.Number("mass_kg", st.mass_kg);
  st.inertia_kgm2 = Three(p, "inertia_kgm2", st.inertia_kgm2);
  st.com_m = Three(p, "com_m", st.com_m);
  st.rack = p.String("rack", st.rack);
  st.rack_mass_kg = p.Number("rack_mass_kg", st.rack_mass_kg);
  st.rack_frequency_hz = p.Number("rack_frequency_hz", st.rack_frequency_hz);
  st.rack_damping_ratio = p.Number("rack_damping_ratio", st.rack_damping_ratio);
  st.settle_ug = p.Number("settle_ug", st.settle_ug);
  st.estimate = p.Bool("estimate", st.estimate);
  st.hold = p.String("hold", st.hold);
  st.sites = ParseStationSites(p);
  p.Finish();
  CheckStationSettings(st, s->file.string());
}

// [initial], [task] (required), [sim], [plan], [control], [floating], [realism].
void ParseSections(Params& top, Scenario* s) {
  const std::string file = s->file.string();
  auto section = [&](const char* key, void (*parse)(Params&, Scenario*), bool required) {
    const toml::table* t = top.TomlTable(key);
    if (!t && required) top.Fail(key, "missing table");
    Params p(t, file + ": [" + key + "]");
    parse(p, s);
  };
  section("initial", ParseInitial, !(s->robot && !s->robot->home.empty()));
  section("task", ParseTask, true);
  section("sim", ParseSim, false);
  section("plan", ParsePlan, false);
  section("control", ParseControl, false);
  section("floating", ParseFloating, false);
  section("realism", ParseRealismTable, false);
  section("station", ParseStation, false);
}

// A sweep axis from `key = [values]` (context names the source in messages).
SweepAxis SweepFromNode(const std::string& key, const toml::node& node,
                        const std::string& context) {
  const toml::array* values = node.as_array();
  if (!values || values->empty()) {
    throw InputError(context + ": '" + key + "' must be a non-empty array of the values to sweep");
  }
  if (key.empty() || key == "sweep" || key.rfind("sweep.", 0) == 0) {
    throw InputError(context + ": '" + key + "' cannot be swept");
  }
  SweepAxis axis{key == "seed" ? "realism.seed" : key, {}};  // `seed`: the realism seed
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
  throw InputError("unknown scenario '" + name_or_path + "': not a file nor a built-in (" + known +
                   ")");
}

Scenario LoadScenario(const std::string& name_or_path, const std::vector<std::string>& overrides) {
  Scenario s;
  s.file = ResolveScenario(name_or_path);
  s.name = s.file.stem().string();
  s.table = ReadScenarioTable(s.file, overrides);
  Params top(&s.table, s.file.string());
  std::string model, plan_model;
  ParseTopLevel(top, &s, &model, &plan_model);
  ParseStrategy(top, &s);
  ResolveModels(top, model, plan_model, &s);
  ParseSections(top, &s);
  if (const toml::table* sweep = top.TomlTable("sweep")) {
    for (const auto& [key, node] : *sweep) {
      s.sweep.push_back(SweepFromNode(std::string(key.str()), node, s.file.string() + ": [sweep]"));
    }
  }
  top.Finish();
  return s;
}

SweepAxis ParseSweepAxis(const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--sweep '" + text + "': expected KEY=[v1, v2, ...]");
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text.substr(eq + 1));
  } catch (const toml::parse_error& e) {
    throw InputError("--sweep '" + text + "': the values must be a TOML array, e.g. [10, 20, 40]");
  }
  return SweepFromNode(text.substr(0, eq), *parsed.get("v"), "--sweep");
}

}  // namespace basereact
