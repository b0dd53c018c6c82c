#include "io/scenario.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sstream>

#include "core/build_info.h"
#include "core/errors.h"
#include "core/rotation.h"
#include "core/strategies.h"
#include "io/params.h"
#include "planners/planners.h"  // PrepareRun only (run assembly): the parser uses core/strategies.h

namespace basereact {
namespace {

namespace fs = std::filesystem;

constexpr double kDeg = M_PI / 180.0;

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

// Settings table of strategy `name` (may be null).
const toml::table* StrategyTable(const Scenario& s, const std::string& name) {
  const toml::table* planners = s.table["planners"].as_table();
  return planners ? (*planners)[name].as_table() : nullptr;
}

// The settings of strategy `name` parsed against its declaration from [planners.<name>] (every
// key absent when there is no such table).
std::any ParseStrategySettings(const Scenario& s, const std::string& name) {
  return ParseSettings(*FindStrategySettings(name).schema, StrategyTable(s, name),
                       s.file.string() + ": [planners." + name + "]");
}

// Each [planners.<name>] table must name a strategy and parse against its declaration.
void CheckPlannerTables(const toml::table* planners, const Scenario& s) {
  if (!planners) return;
  for (const auto& [name, node] : *planners) {
    std::string n(name.str());
    FindStrategySettings(n);
    if (!node.is_table()) {
      throw InputError(s.file.string() + ": [planners." + n + "] must be a table");
    }
    ParseStrategySettings(s, n);
  }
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
  if (s->base != "mounted" && s->base != "floating") top.Fail("base", "mounted or floating");
}

// The strategy, every [planners.*] table parsed, and for a compensated strategy its arm planner
// and model variant.
void ParseStrategy(Params& top, Scenario* s) {
  const StrategySettings& strategy = FindStrategySettings(s->planner);
  s->compensated = strategy.compensated;
  CheckPlannerTables(top.TomlTable("planners"), *s);
  s->strategy_settings = ParseStrategySettings(*s, s->planner);
  s->arm_planner = s->planner;
  if (s->compensated) {
    s->arm_planner = strategy.arm_planner(s->strategy_settings);
    s->variant = strategy.variant(s->strategy_settings);
    if (s->variant == "thrusters" && s->base != "floating") {
      throw InputError(s->file.string() +
                       ": thrusters are modelled on floating bases only (MuJoCo applies no "
                       "force from a site actuator on a welded base); use base = \"floating\"");
    }
    s->arm_planner_settings = ParseStrategySettings(*s, s->arm_planner);
  } else {
    s->arm_planner_settings = s->strategy_settings;
  }
}

// The MJCF run and, for compensated strategies, the planner's model of the arm alone.
void ResolveModels(Params& top, const std::string& model, const std::string& plan_model,
                   Scenario* s) {
  auto resolve = [&](const std::string& path) {
    return fs::path(path).is_absolute() ? fs::path(path) : s->file.parent_path() / path;
  };
  if (model.empty()) {
    if (s->arm.empty()) top.Fail("arm", "give arm (model family) or model (an MJCF path)");
    std::string suffix = s->compensated ? "_" + s->variant : "";
    s->model = DataDir() / "models" / (s->arm + "_" + s->base + suffix + ".xml");
  } else {
    s->model = resolve(model);
  }
  if (s->compensated) {
    if (!plan_model.empty()) {
      s->plan_model = resolve(plan_model);
    } else if (!s->arm.empty()) {
      s->plan_model = DataDir() / "models" / (s->arm + "_mounted.xml");
    } else {
      top.Fail("plan_model", "a compensated strategy with an explicit model needs plan_model "
                             "(the arm alone) or arm");
    }
  } else if (!plan_model.empty()) {
    top.Fail("plan_model", "only compensated strategies (base-actuators, balancing-arm) use it");
  }
}

// [initial], [task] (required), [sim], [plan], [control], [floating].
void ParseSections(Params& top, Scenario* s) {
  const std::string file = s->file.string();
  auto section = [&](const char* key, void (*parse)(Params&, Scenario*), bool required) {
    const toml::table* t = top.TomlTable(key);
    if (!t && required) top.Fail(key, "missing table");
    Params p(t, file + ": [" + key + "]");
    parse(p, s);
  };
  section("initial", ParseInitial, true);
  section("task", ParseTask, true);
  section("sim", ParseSim, false);
  section("plan", ParsePlan, false);
  section("control", ParseControl, false);
  section("floating", ParseFloating, false);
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
  if (eq == std::string::npos || eq == 0) throw InputError("--sweep '" + text + "': expected KEY=[v1, v2, ...]");
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + text.substr(eq + 1));
  } catch (const toml::parse_error& e) {
    throw InputError("--sweep '" + text + "': the values must be a TOML array, e.g. [10, 20, 40]");
  }
  return SweepFromNode(text.substr(0, eq), *parsed.get("v"), "--sweep");
}

// ---- run assembly (moves with PrepareRun to the layer above io and planners) -------------------
namespace {

// Parsed at load; parsed here for a scenario assembled by hand.
const std::any& SettingsOf(const Scenario& s, const std::string& name, const std::any& parsed,
                           std::any* scratch) {
  if (parsed.has_value()) return parsed;
  *scratch = ParseStrategySettings(s, name);
  return *scratch;
}

CompensatedStrategy MakeCompensated(const Scenario& s) {
  std::any scratch;
  return FindPlanner(s.planner).make_compensated(
      SettingsOf(s, s.planner, s.strategy_settings, &scratch));
}

std::unique_ptr<Planner> MakeArmPlanner(const Scenario& s) {
  std::any scratch;
  return FindPlanner(s.arm_planner).make(
      SettingsOf(s, s.arm_planner, s.arm_planner_settings, &scratch));
}

}  // namespace

std::unique_ptr<PreparedRun> PrepareRun(const Scenario& scenario) {
  auto run = std::make_unique<PreparedRun>();
  run->scenario = scenario;
  const Scenario& s = run->scenario;
  const std::string file = s.file.string();

  // the simulated model and its options
  run->model = LoadModel(s.model);
  mjModel* m = run->model.get();
  run->arm = IndexArm(m);
  const ArmIndex& arm = run->arm;
  if (arm.floating != (s.base == "floating")) {
    throw InputError(s.model.string() + ": model base does not match base = '" + s.base + "'");
  }
  if (arm.compensated() != s.compensated) {
    throw InputError(s.model.string() + (s.compensated
        ? ": strategy '" + s.planner + "' needs a model with its devices or second arm"
        : ": this model has devices, thrusters or a second arm; run it with base-actuators or "
          "balancing-arm"));
  }
  auto apply_options = [&](mjModel* model, const ArmIndex& index) {
    model->opt.timestep = s.dt;
    model->opt.integrator = s.integrator == "RK4" ? mjINT_RK4 : mjINT_EULER;
    if (index.floating) {
      if (s.base_mass) model->body_mass[index.base_body] = *s.base_mass;
      if (s.base_inertia) mju_copy(model->body_inertia + 3 * index.base_body, s.base_inertia->data(), 3);
    }
  };
  apply_options(m, arm);

  // the planner's model: the arm alone (compensated strategies), else the simulated model
  const mjModel* pm = m;
  const ArmIndex* plan_arm = &run->arm;
  if (s.compensated) {
    run->plan_model = LoadModel(s.plan_model);
    run->plan_arm = IndexArm(run->plan_model.get());
    if (run->plan_arm.compensated() || run->plan_arm.names != arm.names) {
      throw InputError(s.plan_model.string() + ": plan_model must be the arm of " +
                       s.model.filename().string() + " alone (same joints, no devices)");
    }
    apply_options(run->plan_model.get(), run->plan_arm);
    pm = run->plan_model.get();
    plan_arm = &run->plan_arm;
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
  std::vector<bool> locked(arm.n(), false);  // per arm joint
  for (int j : s.locked) {
    if (j < 1 || j > arm.n()) throw InputError(fmt::format("{}: locked joint {} out of range", file, j));
    locked[j - 1] = true;
  }

  // path: from the tip at the initial configuration unless a start pose is given
  mju_copy(scratch->qpos, qpos.data(), m->nq);
  MujocoGuarded("mj_kinematics", [&] { mj_kinematics(m, scratch.get()); });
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

  // the path must be within reach and away from singularities, from a regular start
  {
    PathKinematics k = CheckPathKinematics(m, scratch.get(), arm, s.space, *run->path, locked, qpos,
                                           kReachTolerance);
    run->path_min_sigma = k.min_sigma;
    if (!(k.start_sigma >= kSingularSigma)) {
      throw InputError(fmt::format(
          "{}: the initial configuration is singular for the task (smallest singular value of "
          "the task Jacobian {:.3g} < {}): choose another initial.q_deg", file, k.start_sigma,
          kSingularSigma));
    }
    if (k.t_first_miss >= 0) {
      throw InputError(fmt::format(
          "{}: the path leaves the arm's reach (the target is unreachable): from t = {:.3f} s of "
          "{:.3f} s the pose is missed by {:.3g} m or rad (inverse kinematics, base held); "
          "shorten the displacement or move the start",
          file, k.t_first_miss, run->path->duration(), k.first_miss));
    }
    if (!(k.min_sigma >= kSingularSigma)) {
      throw InputError(fmt::format(
          "{}: the path passes through a singularity: at t = {:.3f} s the smallest singular "
          "value of the task Jacobian is {:.3g} (< {})", file, k.t_min_sigma, k.min_sigma,
          kSingularSigma));
    }
  }

  // the arm planner (the strategy itself, or the one a compensated strategy runs)
  run->planner = MakeArmPlanner(s);

  // compensator: its auxiliary joints start where it wants them
  if (s.compensated) {
    CompensatedStrategy c = MakeCompensated(s);
    run->compensator = std::move(c.compensator);
    run->setup.compensator = run->compensator.get();
    run->setup.stop_on_saturation = c.common.stop_on_saturation;
    CompensatorSetup cs;
    cs.model = m;
    cs.arm = &run->arm;
    cs.w_force = s.w_force;
    cs.w_moment = s.w_moment;
    cs.dt = s.dt;
    run->compensator->Reset(cs);
    Eigen::VectorXd aux = run->compensator->InitialAux();
    for (int i = 0; i < arm.n_aux(); ++i) qpos(arm.aux_qpos[i]) = aux(i);
  }

  // run setup; the planner sees its model's coordinates
  const Eigen::VectorXd qvel = Eigen::VectorXd::Zero(m->nv);
  PlannerSetup& ps = run->setup.planner;
  ToPlannerCoordinates(m, arm, qpos.data(), qvel.data(), pm, *plan_arm, &ps.qpos0, &ps.qvel0);
  ps.model = pm;
  ps.arm = plan_arm;
  ps.path = run->path.get();
  ps.task = s.space;
  ps.locked = locked;
  ps.sim_dt = s.dt;
  ps.plan_steps = s.plan_steps;
  ps.w_force = s.w_force;
  ps.w_moment = s.w_moment;
  ps.gains = s.path_gains;
  run->setup.model = m;
  run->setup.arm = &run->arm;
  run->setup.qpos0 = qpos;
  run->setup.qvel0 = qvel;
  run->setup.duration = run->path->duration() + s.hold;
  run->setup.tracking = s.tracking;
  return run;
}

}  // namespace basereact
