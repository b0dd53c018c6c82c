#include "io/scenario.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sstream>

#include "core/errors.h"
#include "core/rotation.h"
#include "io/params.h"
#include "planners/planners.h"

namespace basereact {
namespace {

namespace fs = std::filesystem;

constexpr double kDeg = M_PI / 180.0;

fs::path DataDir() { return fs::path(BASEREACT_DATA_DIR); }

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
  if (s->limits.linear_accel < 0 || s->limits.angular_accel < 0 || s->limits.duration < 0) {
    p.Fail("linear_accel", "limits and duration must be >= 0");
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
  if (s->w_force < 0 || s->w_moment < 0) p.Fail("w_force", "weights must be >= 0");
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

// Each [planners.<name>] table must name a planner and hold only its settings.
void CheckPlannerTables(const toml::table* planners, const std::string& file) {
  if (!planners) return;
  for (const auto& [name, node] : *planners) {
    std::string n(name.str());
    const PlannerEntry& entry = FindPlanner(n);
    if (!node.is_table()) throw InputError(file + ": [planners." + n + "] must be a table");
    Params settings(node.as_table(), file + ": [planners." + n + "]");
    entry.make(settings);
  }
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
  if (s.base != "mounted" && s.base != "floating") top.Fail("base", "mounted or floating");
  if (model.empty()) {
    if (s.arm.empty()) top.Fail("arm", "give arm (model family) or model (an MJCF path)");
    s.model = DataDir() / "models" / (s.arm + "_" + s.base + ".xml");
  } else {
    s.model = fs::path(model).is_absolute() ? fs::path(model) : s.file.parent_path() / model;
  }
  FindPlanner(s.planner);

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
  CheckPlannerTables(top.Table("planners"), file);
  top.Finish();
  return s;
}

std::unique_ptr<PreparedRun> PrepareRun(const Scenario& scenario) {
  auto run = std::make_unique<PreparedRun>();
  run->scenario = scenario;
  const Scenario& s = run->scenario;
  const std::string file = s.file.string();

  // model and its options
  run->model = LoadModel(s.model);
  mjModel* m = run->model.get();
  run->arm = IndexArm(m);
  const ArmIndex& arm = run->arm;
  if (arm.floating != (s.base == "floating")) {
    throw InputError(s.model.string() + ": model base does not match base = '" + s.base + "'");
  }
  m->opt.timestep = s.dt;
  m->opt.integrator = s.integrator == "RK4" ? mjINT_RK4 : mjINT_EULER;
  if (arm.floating) {
    if (s.base_mass) m->body_mass[arm.base_body] = *s.base_mass;
    if (s.base_inertia) mju_copy(m->body_inertia + 3 * arm.base_body, s.base_inertia->data(), 3);
  }

  // initial configuration: given angles, or IK to the task's start pose from a seed
  const std::vector<double>& angles = s.q_deg.empty() ? s.ik_seed_deg : s.q_deg;
  if (static_cast<int>(angles.size()) != arm.n()) {
    throw InputError(fmt::format("{}: [initial] needs {} joint angles for {}, got {}", file,
                                 arm.n(), s.model.filename().string(), angles.size()));
  }
  Eigen::VectorXd qpos = Eigen::Map<const Eigen::VectorXd>(m->qpos0, m->nq);
  for (int i = 0; i < arm.n(); ++i) qpos(arm.qpos[i]) = angles[i] * kDeg;
  DataPtr scratch = MakeData(m);
  if (!s.ik_seed_deg.empty()) {
    if (!s.start || !s.start_rpy) {
      throw InputError(file + ": [initial] ik_seed_deg needs [task] start and start_rpy");
    }
    run->ik_error = SolveInverseKinematics(m, scratch.get(), arm, s.space, *s.start,
                                           RpyToMatrix(*s.start_rpy), &qpos);
    if (run->ik_error > 1e-9) {
      throw InputError(fmt::format("{}: inverse kinematics to the start pose did not converge "
                                   "(error {:.3g}); try another ik_seed_deg", file, run->ik_error));
    }
    // same pose, angles in (-180, 180] deg (the hinges are unlimited)
    for (int i = 0; i < arm.n(); ++i) {
      if (m->jnt_type[arm.joints[i]] == mjJNT_HINGE) {
        qpos(arm.qpos[i]) = std::remainder(qpos(arm.qpos[i]), 2 * M_PI);
      }
    }
  }
  run->q0.resize(arm.n());
  for (int i = 0; i < arm.n(); ++i) run->q0(i) = qpos(arm.qpos[i]);
  for (int j : s.locked) {
    if (j < 1 || j > arm.n()) throw InputError(fmt::format("{}: locked joint {} out of range", file, j));
  }

  // path: from the tip at the initial configuration unless a start pose is given
  mju_copy(scratch->qpos, qpos.data(), m->nq);
  mj_kinematics(m, scratch.get());
  Eigen::Vector3d tip;
  Eigen::Matrix3d tip_R;
  EndEffectorPose(scratch.get(), arm, &tip, &tip_R);
  Eigen::Vector3d p0 = s.start.value_or(tip);
  Eigen::Matrix3d R0 = s.start_rpy ? RpyToMatrix(*s.start_rpy) : tip_R;
  Eigen::Vector3d p1 = s.end ? *s.end : p0 + *s.displacement;
  Eigen::Matrix3d R1 = s.end_rpy ? RpyToMatrix(*s.end_rpy) : R0;
  try {
    run->path = std::make_unique<CartesianPath>(p0, R0, p1, R1, s.limits);
  } catch (const std::invalid_argument& e) {
    throw InputError(file + ": [task]: " + e.what());
  }

  // planner and run setup
  const toml::table* planners = s.table["planners"].as_table();
  const toml::table* settings = planners ? (*planners)[s.planner].as_table() : nullptr;
  Params params(settings, file + ": [planners." + s.planner + "]");
  run->planner = FindPlanner(s.planner).make(params);

  PlannerSetup& ps = run->setup.planner;
  ps.model = m;
  ps.arm = &run->arm;
  ps.path = run->path.get();
  ps.task = s.space;
  ps.locked.assign(arm.n(), false);
  for (int j : s.locked) ps.locked[j - 1] = true;
  ps.sim_dt = s.dt;
  ps.plan_steps = s.plan_steps;
  ps.w_force = s.w_force;
  ps.w_moment = s.w_moment;
  ps.gains = s.path_gains;
  ps.qpos0 = qpos;
  ps.qvel0 = Eigen::VectorXd::Zero(m->nv);
  run->setup.model = m;
  run->setup.duration = run->path->duration() + s.hold;
  run->setup.tracking = s.tracking;
  return run;
}

}  // namespace basereact
