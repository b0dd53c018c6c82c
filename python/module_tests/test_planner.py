"""Planners written in Python: registration, settings, errors, and the pseudo-inverse benched
beside the C++ one (the same results.csv rows to 1e-9, timing aside)."""

import math

import numpy as np
import pytest

import basereact
from basereact.reports.compare_results import timing
from basereact.results import is_close

NAMES = {"id", "name", "planner", "strategy"}


# Relative 1e-9, and an absolute 1e-12 for the residuals that are themselves at rounding level
# (final_ori_err of 2e-7 rad on example 5 floating differs by 3e-16 rad: 1.4e-9 relative).
RTOL, ATOL = 1e-9, 1e-12


def test_python_pseudoinverse_bench_matches_the_cpp_rows(py_pseudoinverse, tmp_path):
    examples = [f"example{i}" for i in range(1, 7)]
    b = basereact.bench(examples, planners=["pseudoinverse", "py-pseudoinverse"],
                        bases=["mounted", "floating"], out=tmp_path / "b", jobs=2,
                        figures=False, quiet=True)
    assert b.status == 0 and len(b) == 24
    compared = [c for c in b.columns if not timing(c)]  # compare-results' timing columns
    cpp = {(r["scenario"], r["base"]): r for r in b.rows if r["planner"] == "pseudoinverse"}
    py = {(r["scenario"], r["base"]): r for r in b.rows if r["planner"] == "py-pseudoinverse"}
    assert cpp.keys() == py.keys() and len(cpp) == 12
    for key in cpp:
        for c in compared:
            if c in NAMES:
                continue
            assert is_close(cpp[key][c], py[key][c], RTOL, ATOL), \
                (key, c, cpp[key][c], py[key][c])
    frame = b.to_pandas()
    assert set(frame["planner"]) == {"pseudoinverse", "py-pseudoinverse"}
    assert b.run(py[("example1", "mounted")]["name"]).ok


class Steps(basereact.Planner):
    """Holds the arm at its initial angles with a plan returned as (q, qd, qdd) arrays."""

    name = "py-hold"
    settings = {"knots": basereact.Setting(50, doc="knots per plan", min=1, max=1000),
                "label": "held", "boom": False}

    def reset(self, setup):
        self.q0 = setup.qpos0[-setup.n:].copy()
        self.calls = 0

    def plan(self, state):
        if self.settings["boom"]:
            raise ZeroDivisionError("boom at t = %g" % state.time)
        k = self.settings["knots"]
        q = np.tile(self.q0, (k, 1))
        return q, np.zeros_like(q), np.zeros_like(q)


def test_a_planner_returning_arrays_runs_with_its_settings(tmp_path):
    basereact.register_planner(Steps)
    r = basereact.run("example1", planner="py-hold", out=tmp_path / "r",
                      set={"planners.py-hold.knots": 200})
    assert r.ok
    assert r.summary["plan_calls"] == math.ceil(r.summary["sim_steps"] / 200) or \
        r.summary["plan_calls"] > 1
    assert np.max(np.abs(r.log["qd_j1"])) < 1e-6  # held still
    rows = {s["key"]: s for s in basereact.settings("py-hold")}
    assert rows["knots"]["type"] == "integer" and rows["knots"]["range"] == "[1, 1000]"
    assert rows["label"]["default"] == '"held"' and rows["boom"]["type"] == "bool"


def test_a_settings_range_and_an_unknown_key_are_input_errors():
    basereact.register_planner(Steps)
    with pytest.raises(basereact.InputError, match="knots.*must be an integer in \\[1, 1000\\]"):
        basereact.run("example1", planner="py-hold", set={"planners.py-hold.knots": 0})
    with pytest.raises(basereact.InputError, match="knotz"):
        basereact.run("example1", planner="py-hold", set={"planners.py-hold.knotz": 3})


def test_a_planners_exception_reaches_python_as_itself():
    basereact.register_planner(Steps)
    with pytest.raises(ZeroDivisionError, match="boom at t = 0"):
        basereact.run("example1", planner="py-hold", set={"planners.py-hold.boom": True})


def test_a_planners_exception_fails_its_bench_row_only(tmp_path):
    basereact.register_planner(Steps)
    b = basereact.bench(["example1"], planners=["py-hold", "unoptimized"], bases="mounted",
                        set={"planners.py-hold.boom": True}, out=tmp_path / "b",
                        figures=False, quiet=True)
    status = {r["planner"]: r for r in b.rows}
    assert b.status == 1
    assert status["unoptimized"]["status"] == "ok"
    assert status["py-hold"]["status"] == "failed"
    assert "ZeroDivisionError" in status["py-hold"]["reason"]


def test_a_bad_plan_is_a_clear_error():
    class Bad(basereact.Planner):
        name = "py-bad"

        def plan(self, state):
            return np.zeros(3)

    basereact.register_planner(Bad)
    with pytest.raises(TypeError, match="JointPlan or a tuple"):
        basereact.run("example1", planner="py-bad")


def test_reregistering_replaces_and_builtin_names_are_refused():
    class Again(Steps):
        summary = "again"

    basereact.register_planner(Again, name="py-hold")
    assert {p["name"]: p for p in basereact.list_planners()}["py-hold"]["summary"] == "again"
    with pytest.raises(basereact.InputError, match="exists already"):
        basereact.register_planner(Again, name="pseudoinverse")
    with pytest.raises(TypeError):
        basereact.register_planner(object)


def test_python_planner_input_error_is_an_input_error():
    class Picky(Steps):
        name = "py-picky"

        def reset(self, setup):
            raise basereact.InputError("py-picky: needs 7 joints")

    basereact.register_planner(Picky)
    with pytest.raises(basereact.InputError, match="needs 7 joints"):
        basereact.run("example1", planner="py-picky")


def test_bench_fastest_refuses_a_python_planner(py_pseudoinverse, tmp_path):
    with pytest.raises(basereact.InputError, match="this process only"):
        basereact.bench(["example1"], planners=["py-pseudoinverse"], bases="station",
                        fastest=True, out=tmp_path / "f", quiet=True)


def test_setup_of_a_finished_run_refuses_use():
    kept = {}

    class Keeper(Steps):
        name = "py-keeper"

        def reset(self, setup):
            super().reset(setup)
            kept["setup"] = setup

    basereact.register_planner(Keeper)
    basereact.run("example1", planner="py-keeper")
    with pytest.raises(basereact.RunError, match="run that is over"):
        kept["setup"].evaluate(0.0, np.zeros(3), np.zeros(3))
