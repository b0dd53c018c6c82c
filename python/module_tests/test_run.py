"""basereact.run and the registry's lists against the command line of the same build."""

import json

import numpy as np
import pytest

import basereact

# summary.json keys that are wall-clock measurements (io/results.h: the timing columns' sources)
TIMING = {"wall_s", "plan_reset_ms", "plan_time_per_step_us", "sim_steps_per_s", "mj_step_us",
          "plan_cost_steps_per_tick", "loop_cost_steps", "loop_steps_per_s", "plan_wall_s"}


def untimed(summary):
    return {k: v for k, v in summary.items() if k not in TIMING}


def test_run_prints_the_clis_cost_integral(cli, tmp_path):
    r = basereact.run("example1", planner="horizon")
    cli("run", "example1", "--planner", "horizon", "--out", str(tmp_path / "cli"), "--quiet")
    expected = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert r.summary["cost_integral"] == expected["cost_integral"]
    assert untimed(r.summary) == untimed(expected)
    assert r.dir is None  # out=None: a temporary directory, removed


def test_run_log_is_the_log_csv(tmp_path):
    r = basereact.run("example2", planner="pseudoinverse", base="floating", out=tmp_path / "r")
    header = (tmp_path / "r" / "log.csv").read_text().splitlines()[0].split(",")
    assert r.log.columns == header
    assert r.log.rows == r.summary["sim_steps"] + 1 or r.log.rows > 100
    assert np.all(np.diff(r.log["t"]) > 0)
    frame = r.log.to_pandas()
    assert list(frame.columns) == header and len(frame) == r.log.rows
    assert r.summary["base"] == "floating" and r.summary["planner"] == "pseudoinverse"
    again = basereact.load_run(tmp_path / "r")
    assert again.summary == r.summary
    assert np.array_equal(again.log.to_numpy(), r.log.to_numpy())


def test_set_takes_python_values(tmp_path):
    r = basereact.run("example1", planner="pseudoinverse",
                      set={"plan.steps": 10, "planners.pseudoinverse.null_damping": 5.0},
                      out=tmp_path / "r")
    scenario = (tmp_path / "r" / "scenario.toml").read_text()
    assert "steps = 10" in scenario and "null_damping = 5" in scenario
    assert r.summary["plan_calls"] == 10


@pytest.mark.parametrize("kwargs, cli_args", [
    ({"planner": "nope"}, ["--planner", "nope"]),
    ({"set": {"plan.stepz": 3}}, ["--set", "plan.stepz=3"]),
    ({"set": {"plan.steps": -1}}, ["--set", "plan.steps=-1"]),
    ({"base": "moon"}, ["--base", "moon"]),
])
def test_bad_input_raises_the_clis_message_and_writes_nothing(cli, tmp_path, kwargs, cli_args):
    out = tmp_path / "r"
    with pytest.raises(basereact.InputError) as raised:
        basereact.run("example1", out=out, **kwargs)
    assert not out.exists()
    done = cli("run", "example1", "--out", str(tmp_path / "cli"), *cli_args, check=False)
    assert done.returncode == 2
    # the same message; the list of known planners also names the Python ones registered here
    python = [p["name"] for p in basereact.list_planners() if p["python"]]
    expected = str(raised.value)
    for name in python:
        expected = expected.replace(f", {name}", "")
    assert done.stderr.strip().splitlines()[-1] == f"basereact: error: {expected}"
    assert isinstance(raised.value, ValueError)


def test_unknown_scenario_raises():
    with pytest.raises(basereact.InputError, match="example99"):
        basereact.run("example99")


def test_lists_are_the_registrys(cli):
    listed = json.loads(cli("list", "--json").stdout)
    builtin = [p for p in basereact.list_planners() if not p["python"]]
    assert [p["name"] for p in builtin] == [p["name"] for p in listed["planners"]]
    assert [s["name"] for s in basereact.list_scenarios()] == \
        [s["name"] for s in listed["scenarios"]]
    rows = {s["key"]: s for s in basereact.settings("pseudoinverse")}
    assert rows["null_damping"]["default"] == "20" and rows["null_damping"]["unit"] == "1/s"
    assert any(s["key"] == "preset" for s in basereact.settings("realism"))
    with pytest.raises(basereact.InputError, match="unknown planner"):
        basereact.settings("nope")


ROOT = __import__("pathlib").Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("base", ["mounted", "floating"])
def test_a_urdf_arm_runs_as_on_the_command_line(cli, tmp_path, base):
    scenario = ROOT / "examples" / "acme_r4.toml"
    r = basereact.run(scenario, base=base, planner="horizon")
    cli("run", str(scenario), "--base", base, "--planner", "horizon", "--out",
        str(tmp_path / "cli"), "--quiet")
    expected = json.loads((tmp_path / "cli" / "summary.json").read_text())
    assert untimed(r.summary) == untimed(expected)
    assert r.summary["robot"]["urdf"].endswith("acme_r4.urdf")


def test_robot_takes_a_urdf_and_a_bad_one_names_it(tmp_path):
    bad = tmp_path / "bad.urdf"
    bad.write_text('<robot name="r"><link name="a"/><joint name="j" type="revolute">'
                   '<parent link="a"/><child link="nowhere"/></joint></robot>')
    with pytest.raises(basereact.InputError, match="bad.urdf.*nowhere"):
        basereact.run(ROOT / "examples" / "acme_r4.toml", robot=bad, out=tmp_path / "r")
    assert not (tmp_path / "r").exists()


def test_a_failed_run_raises_run_failed_with_the_clis_reason(cli, tmp_path):
    unstable = {"control.kd": 3000, "control.kp": 0}
    with pytest.raises(basereact.RunFailed) as raised:
        basereact.run("example1", set=unstable, out=tmp_path / "r")
    result = raised.value.result
    done = cli("run", "example1", "--set", "control.kd=3000", "--set", "control.kp=0", "--out",
               str(tmp_path / "cli"), check=False)
    assert done.returncode == 1
    assert done.stderr.strip().splitlines()[-1] == f"basereact: {raised.value}"
    assert result.summary["status"] == "failed" and 1 < result.log.rows < 700
    assert isinstance(raised.value, basereact.RunError) and isinstance(raised.value, RuntimeError)
    kept = basereact.run("example1", set=unstable, check=False)
    assert not kept.ok and kept.reason == result.reason


def test_a_bench_without_a_basereact_executable_says_so(tmp_path):
    basereact._core.set_child_program("")  # as if neither built nor installed
    try:
        with pytest.raises(basereact.RunError, match="BASEREACT_CLI"):
            basereact.bench(["example1"], planners=["unoptimized"], out=tmp_path / "b")
    finally:
        basereact._core.set_child_program(basereact._cli())
    assert not (tmp_path / "b").exists()
