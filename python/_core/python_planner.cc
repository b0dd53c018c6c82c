#include "python/python_planner.h"

#include <fmt/format.h>
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <mutex>

#include "model/redundancy.h"
#include "planners/planners.h"
#include "settings/registry.h"
#include "sys/errors.h"

namespace basereact::python {
namespace {

using Value = std::variant<double, long, bool, std::string>;

// ---- the settings of a Python planner ----------------------------------------------------------

const char* TypeName(const Value& v) {
  switch (v.index()) {
    case 0:
      return "number";
    case 1:
      return "integer";
    case 2:
      return "bool";
    default:
      return "string";
  }
}

std::string TomlText(const Value& v) {
  switch (v.index()) {
    case 0:
      return fmt::format("{:g}", std::get<double>(v));
    case 1:
      return std::to_string(std::get<long>(v));
    case 2:
      return std::get<bool>(v) ? "true" : "false";
    default:
      return "\"" + std::get<std::string>(v) + "\"";
  }
}

// The declaration of a Python planner's settings, made at run time from what it declares.
class PythonSchema : public SettingsSchema {
 public:
  PythonSchema(std::string name, std::vector<PythonSetting> settings)
      : name_(std::move(name)), settings_(std::move(settings)) {}

  const std::string& name() const override { return name_; }

  std::vector<SettingInfo> Info() const override {
    std::vector<SettingInfo> out;
    for (const PythonSetting& s : settings_) {
      SettingInfo info;
      info.key = s.key;
      info.type = TypeName(s.default_value);
      info.default_value = TomlText(s.default_value);
      info.range = s.default_value.index() <= 1 ? s.range.Text() : "";
      info.unit = s.unit;
      info.doc = s.doc;
      out.push_back(info);
    }
    return out;
  }

  std::any Parse(SettingsSource& source) const override {
    PythonSettingValues values;
    for (const PythonSetting& s : settings_) {
      values.emplace_back(s.key, source.Has(s.key) ? Read(s, source) : s.default_value);
    }
    source.Finish();
    return values;
  }

 private:
  static Value Read(const PythonSetting& s, SettingsSource& source) {
    Value v;
    switch (s.default_value.index()) {
      case 0:
        v = source.Number(s.key);
        break;
      case 1:
        v = source.Integer(s.key);
        break;
      case 2:
        v = source.Bool(s.key);
        break;
      default:
        v = source.String(s.key);
    }
    if (v.index() <= 1) {
      const double x = v.index() == 0 ? std::get<double>(v) : std::get<long>(v);
      const std::string problem = RangeProblem(s.range, x, v.index() == 1);
      if (!problem.empty()) source.Fail(s.key, problem);
    }
    return v;
  }

  std::string name_;
  std::vector<PythonSetting> settings_;
};

// ---- the planner
// ---------------------------------------------------------------------------------

std::mutex& ErrorMutex() {
  static std::mutex mutex;
  return mutex;
}

// Never destroyed: a Python object must not outlive the interpreter in static storage.
std::unique_ptr<py::error_already_set>& PendingError() {
  static auto* error = new std::unique_ptr<py::error_already_set>();
  return *error;
}

// Keeps the first Python exception of a planner for the caller (TakePlannerError) and turns it
// into the RunError that ends the run with the exception's text as its reason.
// A basereact.InputError (bad settings for the model or task) becomes an InputError, as a C++
// planner's would.
[[noreturn]] void FailWith(const std::string& name, const char* step, py::error_already_set& e) {
  const std::string message = fmt::format("planner '{}': {} raised {}", name, step, e.what());
  const bool input = e.matches(py::module_::import("basereact._core").attr("InputError"));
  {
    std::lock_guard<std::mutex> lock(ErrorMutex());
    if (!PendingError()) PendingError() = std::make_unique<py::error_already_set>(std::move(e));
  }
  if (input) throw InputError(message);
  throw RunError(message);
}

// The plan Python returned: a basereact.JointPlan, or (q, qd, qdd), each (knots x n).
void CopyPlan(const py::object& result, const PlannerState& state, const PlannerSetup& setup,
              JointPlan* plan) {
  if (py::isinstance<PlanHandle>(result)) {
    *plan = result.cast<const PlanHandle&>().plan;
    return;
  }
  if (!py::isinstance<py::tuple>(result) || py::len(result) != 3) {
    throw py::type_error(
        "plan() must return a basereact.JointPlan or a tuple (q, qd, qdd) of arrays "
        "(knots x joints)");
  }
  const auto q = result[py::int_(0)].cast<Eigen::MatrixXd>();
  const auto qd = result[py::int_(1)].cast<Eigen::MatrixXd>();
  const auto qdd = result[py::int_(2)].cast<Eigen::MatrixXd>();
  const int n = setup.arm->n();
  if (q.cols() != n || qd.rows() != q.rows() || qdd.rows() != q.rows() || qd.cols() != n ||
      qdd.cols() != n || q.rows() == 0) {
    throw py::value_error(fmt::format(
        "plan(): q, qd, qdd must have the same number (> 0) of knots and {} columns (got {}x{}, "
        "{}x{}, {}x{})",
        n, q.rows(), q.cols(), qd.rows(), qd.cols(), qdd.rows(), qdd.cols()));
  }
  plan->Reset(state.time, setup.sim_dt, n);
  for (int k = 0; k < q.rows(); ++k) {
    plan->Append(q.row(k).transpose(), qd.row(k).transpose(), qdd.row(k).transpose());
  }
}

// A Planner whose Reset and Plan call the Python object's reset(setup) and plan(state).
class PythonPlanner : public Planner {
 public:
  PythonPlanner(std::string name, py::object instance)
      : name_(std::move(name)), instance_(std::move(instance)) {}

  ~PythonPlanner() override {
    py::gil_scoped_acquire gil;
    if (setup_) setup_->valid = false;
    setup_.reset();
    instance_ = py::object();
  }

  void Reset(const PlannerSetup& setup) override {
    py::gil_scoped_acquire gil;
    if (setup_) setup_->valid = false;
    setup_ = std::make_shared<SetupHandle>();
    setup_->setup = setup;
    setup_->rollout = std::make_unique<KinematicRollout>(setup_->setup);
    try {
      instance_.attr("setup") = setup_;
      instance_.attr("reset")(setup_);
    } catch (py::error_already_set& e) {
      FailWith(name_, "reset()", e);
    }
  }

  void Plan(const PlannerState& state, JointPlan* plan) override {
    py::gil_scoped_acquire gil;
    try {
      auto handle = std::make_shared<StateHandle>();
      handle->state = state;
      CopyPlan(instance_.attr("plan")(handle), state, setup_->setup, plan);
    } catch (py::error_already_set& e) {
      FailWith(name_, "plan()", e);
    } catch (py::builtin_exception& e) {  // CopyPlan's TypeError, ValueError
      e.set_error();
      py::error_already_set raised;
      FailWith(name_, "plan()", raised);
    }
    if (plan->size() == 0 || plan->end_time() <= state.time) {
      throw RunError(
          fmt::format("planner '{}': plan() returned no knot after t = {} s", name_, state.time));
    }
  }

 private:
  std::string name_;
  py::object instance_;
  std::shared_ptr<SetupHandle> setup_;
};

// The parsed settings of a Python planner, bound to it: makes the planner through
// basereact.planner._make(name, settings).
class PythonConfig : public StrategyConfig {
 public:
  PythonConfig(std::string name, PythonSettingValues values)
      : name_(std::move(name)), values_(std::move(values)) {}

  std::unique_ptr<Planner> MakePlanner() const override {
    py::gil_scoped_acquire gil;
    py::dict settings;
    for (const auto& [key, value] : values_) {
      settings[py::str(key)] = std::visit([](const auto& v) { return py::cast(v); }, value);
    }
    try {
      py::object instance = py::module_::import("basereact.planner").attr("_make")(name_, settings);
      return std::make_unique<PythonPlanner>(name_, std::move(instance));
    } catch (py::error_already_set& e) {
      FailWith(name_, "its constructor", e);
    }
  }

 private:
  std::string name_;
  PythonSettingValues values_;
};

}  // namespace

void SetupHandle::Check() const {
  if (!valid) throw RunError("this PlannerSetup belongs to a run that is over");
}

void RegisterPythonPlanner(const std::string& name, const std::string& summary,
                           std::vector<PythonSetting> settings) {
  auto schema = std::make_shared<PythonSchema>(name, std::move(settings));
  PlannerEntry entry;
  entry.name = name;
  entry.summary = summary;
  entry.declaration = [schema]() -> const SettingsSchema& { return *schema; };
  entry.bind = [name](const std::any& parsed) -> std::shared_ptr<const StrategyConfig> {
    return std::make_shared<PythonConfig>(name, std::any_cast<const PythonSettingValues&>(parsed));
  };
  entry.kind = StrategyKind::kArmPlanner;
  entry.process_local = true;
  RegisterPlanner(std::move(entry));
}

std::unique_ptr<py::error_already_set> TakePlannerError() {
  std::lock_guard<std::mutex> lock(ErrorMutex());
  return std::move(PendingError());
}

}  // namespace basereact::python
