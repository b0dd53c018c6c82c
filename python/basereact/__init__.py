"""basereact in Python: runs, benches and planners of the testbed (docs/python.md).

    import basereact
    r = basereact.run("example1", planner="horizon")
    r.summary["cost_integral"], r.log["cost"]

The report generators (basereact.reports, docs/reports.md) are pure Python and need nothing
compiled; everything else needs the compiled module basereact._core (built by the project's CMake
into BUILD/python, installed with the package).
"""

import os
from pathlib import Path

from .results import BenchResult, Log, RunResult, load_bench, load_run

try:
    from . import _core
except ImportError as error:  # the source tree's python/ (the reports), or not built
    _core = None
    _core_error = error


def _installed_prefix():
    """PREFIX when this package is PREFIX/lib/python3/dist-packages/basereact, else None."""
    here = Path(__file__).parent
    if here.parent.name in ("dist-packages", "site-packages"):
        prefix = here.parents[3]
        if (prefix / "share" / "basereact" / "scenarios").is_dir():
            return prefix
    return None


def _cli():
    """The basereact executable a bench's children run: $BASEREACT_CLI, the installed
    PREFIX/bin/basereact, or the build tree's."""
    if os.environ.get("BASEREACT_CLI"):
        return os.environ["BASEREACT_CLI"]
    prefix = _installed_prefix()
    if prefix is not None and (prefix / "bin" / "basereact").exists():
        return str(prefix / "bin" / "basereact")
    try:
        from ._build import cli
    except ImportError:
        return ""
    return cli


if _core is not None:
    if _installed_prefix() is not None:
        _core.set_default_data_directory(str(_installed_prefix() / "share" / "basereact"))
    _core.set_child_program(_cli())
    from ._core import InputError, JointPlan, PlannerSetup, PlannerState, RolloutPoint, RunError
    from .api import RunFailed, bench, list_planners, list_scenarios, run, settings
    from .planner import Planner, Setting, register_planner
else:

    def __getattr__(name):
        raise ImportError(
            f"basereact.{name} needs the compiled module basereact._core, which is not "
            f"importable here ({_core_error}). Build the project (bash scripts/build.sh) and use "
            "PYTHONPATH=build/python, or install it (docs/python.md).")


__all__ = [
    "BenchResult", "InputError", "JointPlan", "Log", "Planner", "PlannerSetup", "PlannerState",
    "RolloutPoint", "RunError", "RunFailed", "RunResult", "Setting", "bench", "list_planners",
    "list_scenarios", "load_bench", "load_run", "register_planner", "run", "settings",
]
