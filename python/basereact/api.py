"""run, bench and the registry's lists: the command line's ``run``, ``bench`` and ``list`` as
functions (docs/python.md). They run in this process through basereact._core, which runs what
the command line runs, so results, files and errors are the command line's."""

import json
import math
import os
import shutil
import tempfile
from pathlib import Path

from . import _core
from .results import load_bench, load_run


class RunFailed(_core.RunError):
    """A run that started and failed (the command line's exit status 1); ``result`` holds its
    summary (status "failed", reason) and its log up to there."""

    def __init__(self, message, result):
        super().__init__(message)
        self.result = result


def toml_value(value):
    """A Python value as the TOML text a ``--set KEY=VALUE`` takes."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{k} = {toml_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(f"cannot write {value!r} ({type(value).__name__}) as a TOML value")


def overrides(set):
    """``set`` (a dict {key: value}, or "KEY=VALUE" strings) as the command line's --set list."""
    if set is None:
        return []
    if isinstance(set, dict):
        return [f"{k}={toml_value(v)}" for k, v in set.items()]
    if isinstance(set, str):
        return [set]
    return list(set)


def _names(value):
    if value is None:
        return ""
    return value if isinstance(value, str) else ",".join(value)


def run(scenario, planner="", base="", set=None, out=None, robot=None, max_log_mb=1024,
        quiet=True, check=True):
    """One run, as ``basereact run SCENARIO --planner P --base B --robot FILE --set K=V ...
    --out DIR``.

    scenario: a built-in name (example1 ...) or a scenario file. robot: your own arm's MJCF (or
    URDF) for the scenario's [robot] table (docs/robot.md). set: {key: value} overrides
    (values as Python numbers, bools, strings, lists). out: the run directory (kept); None runs
    in a temporary directory, read into memory and removed. Returns a RunResult (summary, log).
    Bad input raises basereact.InputError with the command line's message, before anything is
    written; a run that fails raises RunFailed (its result attached) unless check=False; Ctrl-C
    stops the run and raises KeyboardInterrupt.
    """
    tmp = None if out is not None else Path(tempfile.mkdtemp(prefix="basereact-run-"))
    dir = Path(out) if out is not None else tmp / "run"
    try:
        r = _core.run(str(scenario), planner or "", base or "", str(robot or ""),
                      overrides(set), str(dir), float(max_log_mb), bool(quiet))
        result = load_run(r["dir"])
        result.line = r["line"]
        if tmp is not None:
            result.dir = None
    finally:
        if tmp is not None:
            shutil.rmtree(tmp, ignore_errors=True)
    if check and not result.ok:
        raise RunFailed(f"run failed: {result.reason}", result)
    return result


def bench(scenarios=None, planners=None, bases="mounted,floating", out="runs/bench", jobs=0,
          sweep=None, set=None, seeds=1, figures=True, timeout=600, resume=False,
          full_logs=False, quiet=False, max_log_mb=1024, shard="", merge=None, fastest=False):
    """A bench, as ``basereact bench`` with the same options (planners, bases: lists or
    comma-separated; sweep: {key: [values]} or "KEY=[...]" strings; set: as for run).

    Runs of built-in planners are ``basereact`` child processes, as on the command line; runs of a
    Python planner run in this process, one at a time (no timeout). Returns a BenchResult (the
    results.csv rows, ``to_pandas()``, the directory). Bad input raises basereact.InputError;
    Ctrl-C stops it (the tables are written with what finished) and raises KeyboardInterrupt.
    """
    if os.path.realpath(_core.child_program()) == os.path.realpath("/proc/self/exe"):
        raise _core.RunError(
            "bench: no basereact executable found for its runs (neither the build tree's nor "
            "an installed PREFIX/bin/basereact): set BASEREACT_CLI to one")
    args = _core.BenchArgs()
    args.scenarios = [scenarios] if isinstance(scenarios, str) else list(scenarios or [])
    args.planners = _names(planners)
    args.bases = _names(bases)
    args.out = str(out)
    args.jobs = int(jobs)
    if isinstance(sweep, dict):
        args.sweeps = [f"{k}={toml_value(list(v))}" for k, v in sweep.items()]
    else:
        args.sweeps = overrides(sweep)
    args.sets = overrides(set)
    args.seeds = int(seeds)
    args.figures = bool(figures)
    args.timeout = float(timeout)
    args.resume = bool(resume)
    args.full_logs = bool(full_logs)
    args.quiet = bool(quiet)
    args.max_log_mb = float(max_log_mb)
    args.shard = shard
    args.merge = [str(m) for m in (merge or [])]
    args.fastest = bool(fastest)
    status = _core.bench(args)
    if fastest:
        return status
    return load_bench(out, status)


def list_planners():
    """Every registered strategy: [{"name", "summary", "compensated", "python"}]."""
    return _core.list_planners()


def list_scenarios():
    """The built-in scenarios: [{"name", "description"}]."""
    return _core.list_scenarios()


def settings(name):
    """The settings of strategy ``name`` (or "realism"): [{"key", "type", "default", "range",
    "unit", "doc"}], as ``basereact list --settings NAME``."""
    return _core.settings(name)
