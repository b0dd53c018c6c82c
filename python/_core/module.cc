// basereact._core: the compiled half of the Python package basereact (python/basereact; docs
// python.md). It runs what the command line runs, in this process: a run through the same
// RunToDirectory as `basereact run` (app/run_command.h), a bench through the same Bench as
// `basereact bench` (app/bench.h; its runs are `basereact` children, a Python planner's in this
// process), the registry's lists, and the Python planners (python_planner.h). The Python layer
// (basereact/__init__.py) gives these their keyword arguments and reads what they wrote.
//
// Every call that runs something releases the GIL and installs the command line's stop handlers
// for its duration (sys/interrupt.h: ScopedStopHandlers), so Ctrl-C stops it as SIGINT stops the
// command line; KeyboardInterrupt is raised once it has stopped.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <csignal>
#include <exception>

#include "app/bench.h"
#include "app/run_command.h"
#include "app/run_matrix.h"
#include "io/scenario.h"
#include "planners/planners.h"
#include "python/python_planner.h"
#include "settings/registry.h"
#include "sys/build_info.h"
#include "sys/errors.h"
#include "sys/interrupt.h"

namespace basereact::python {
namespace {

// Runs `work` without the GIL under the stop handlers; then raises, in this order: the Python
// exception a Python planner raised (when `planner_errors`), the C++ exception `work` threw
// (pybind11 translates it), KeyboardInterrupt when SIGINT stopped it.
template <class Work>
auto Released(Work work, bool planner_errors) {
  using Result = decltype(work());
  Result result{};
  std::exception_ptr error;
  int stop = 0;
  {
    py::gil_scoped_release release;
    ScopedStopHandlers handlers;
    try {
      result = work();
    } catch (...) {
      error = std::current_exception();
    }
    stop = StopSignal();
  }
  std::unique_ptr<py::error_already_set> raised = TakePlannerError();
  if (raised && planner_errors) throw std::move(*raised);
  raised.reset();
  if (error) std::rethrow_exception(error);
  if (stop == SIGINT) {
    PyErr_SetNone(PyExc_KeyboardInterrupt);
    throw py::error_already_set();
  }
  return result;
}

py::dict RunOne(const std::string& scenario, const std::string& planner, const std::string& base,
                const std::string& robot, const std::vector<std::string>& sets,
                const std::string& out, double max_log_mb, bool quiet) {
  RunRequest request;
  request.scenario = scenario;
  request.planner = planner;
  request.base = base;
  request.robot = robot;
  request.sets = sets;
  request.out = out;
  request.max_log_mb = max_log_mb;
  request.quiet = quiet;
  const RunToDirectoryResult r = Released([&] { return RunToDirectory(request); }, true);
  py::dict result;
  result["ok"] = r.outcome.ok;
  result["interrupted"] = r.outcome.interrupted;
  result["reason"] = r.outcome.reason;
  result["line"] = r.outcome.line;
  result["dir"] = r.dir.string();
  return result;
}

int RunBench(const BenchArgs& args) {
  return Released([&] { return Bench(args); }, false);
}

py::list ListPlanners() {
  RegisterBuiltinPlanners();
  py::list out;
  for (const PlannerEntry& e : PlannerList()) {
    py::dict d;
    d["name"] = e.name;
    d["summary"] = e.summary;
    d["compensated"] = e.compensated();
    d["python"] = e.process_local;
    out.append(d);
  }
  return out;
}

py::list SettingRows(const std::string& name) {
  RegisterBuiltinPlanners();
  const std::vector<SettingInfo> rows =
      name == "realism" ? RealismSettingsInfo() : FindPlanner(name).settings().Info();
  py::list out;
  for (const SettingInfo& s : rows) {
    py::dict d;
    d["key"] = s.key;
    d["type"] = s.type;
    d["default"] = s.default_value;
    d["range"] = s.range;
    d["unit"] = s.unit;
    d["doc"] = s.doc;
    out.append(d);
  }
  return out;
}

py::list ListScenarios() {
  py::list out;
  for (const std::string& name : BuiltinScenarios()) {
    py::dict d;
    d["name"] = name;
    d["description"] = LoadScenario(name).description;
    out.append(d);
  }
  return out;
}

// register_planner(name, summary, settings): settings a list of (key, default, unit, doc, lo, hi)
void RegisterFromPython(const std::string& name, const std::string& summary,
                        const py::list& settings) {
  std::vector<PythonSetting> declared;
  for (const py::handle item : settings) {
    const auto t = item.cast<py::tuple>();
    PythonSetting s;
    s.key = t[0].cast<std::string>();
    const py::handle d = t[1];
    if (py::isinstance<py::bool_>(d)) {
      s.default_value = d.cast<bool>();
    } else if (py::isinstance<py::int_>(d)) {
      s.default_value = d.cast<long>();
    } else if (py::isinstance<py::float_>(d)) {
      s.default_value = d.cast<double>();
    } else if (py::isinstance<py::str>(d)) {
      s.default_value = d.cast<std::string>();
    } else {
      throw InputError("register_planner: setting '" + s.key +
                       "': the default must be a float, int, bool or str");
    }
    s.unit = t[2].cast<std::string>();
    s.doc = t[3].cast<std::string>();
    s.range.lo = t[4].cast<double>();
    s.range.hi = t[5].cast<double>();
    declared.push_back(std::move(s));
  }
  RegisterPythonPlanner(name, summary, std::move(declared));
}

void BindBenchArgs(py::module_& m) {
  py::class_<BenchArgs>(m, "BenchArgs", "the options of `basereact bench` (app/bench.h)")
      .def(py::init<>())
      .def_readwrite("scenarios", &BenchArgs::scenarios)
      .def_readwrite("planners", &BenchArgs::planners)
      .def_readwrite("bases", &BenchArgs::bases)
      .def_readwrite("out", &BenchArgs::out)
      .def_readwrite("jobs", &BenchArgs::jobs)
      .def_readwrite("shard", &BenchArgs::shard)
      .def_readwrite("sweeps", &BenchArgs::sweeps)
      .def_readwrite("sets", &BenchArgs::sets)
      .def_readwrite("figures", &BenchArgs::figures)
      .def_readwrite("timeout", &BenchArgs::timeout)
      .def_readwrite("merge", &BenchArgs::merge)
      .def_readwrite("resume", &BenchArgs::resume)
      .def_readwrite("seeds", &BenchArgs::seeds)
      .def_readwrite("full_logs", &BenchArgs::full_logs)
      .def_readwrite("quiet", &BenchArgs::quiet)
      .def_readwrite("max_log_mb", &BenchArgs::max_log_mb)
      .def_readwrite("fastest", &BenchArgs::fastest);
}

}  // namespace
}  // namespace basereact::python

PYBIND11_MODULE(_core, m) {
  using namespace basereact;
  using namespace basereact::python;
  m.doc() = "basereact's compiled core (use the package basereact; docs/python.md)";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<RunError>(m, "RunError", PyExc_RuntimeError);
  RegisterBuiltinPlanners();
  BindPlannerTypes(m);
  BindBenchArgs(m);
  m.def("run", &RunOne, py::arg("scenario"), py::arg("planner"), py::arg("base"), py::arg("robot"),
        py::arg("sets"), py::arg("out"), py::arg("max_log_mb"), py::arg("quiet"),
        "`basereact run`: returns {ok, interrupted, reason, line, dir}; bad input raises "
        "InputError before anything is written");
  m.def("bench", &RunBench, py::arg("args"), "`basereact bench`: its exit status");
  m.def("list_planners", &ListPlanners);
  m.def("list_scenarios", &ListScenarios);
  m.def("settings", &SettingRows, py::arg("name"));
  m.def("register_planner", &RegisterFromPython, py::arg("name"), py::arg("summary"),
        py::arg("settings"));
  m.def("set_child_program", &SetChildProgram, py::arg("program"),
        "the basereact executable a bench's children run");
  m.def("child_program", &ChildProgram);
  m.def(
      "set_default_data_directory",
      [](const std::string& dir) { SetDefaultDataDirectory(dir.c_str()); }, py::arg("dir"),
      "an installed package's share/basereact (before the first data_directory())");
  m.def("data_directory", [] { return std::string(DataDirectory()); });
  m.def("git_sha", [] { return std::string(GitSha()); });
}
