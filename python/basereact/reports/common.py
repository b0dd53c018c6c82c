"""What every report shares: reading bench directories, the planner order, numbers, tables."""

import csv
import json
import os
import shutil
import statistics
import subprocess
import sys
from pathlib import Path

# The planner every gain and speed-up is measured against (the binary's gain_* columns too).
REFERENCE_PLANNER = "unoptimized"


class BadInput(Exception):
    """A report's input is missing or holds nothing to report (the entry point exits 2)."""


def bench_dir(path):
    """`path` as a Path; BadInput when it is not a directory."""
    p = Path(path)
    if not p.is_dir():
        raise BadInput(f"{path}: no such bench directory")
    return p


def read_csv(path):
    """The rows of a CSV file as dicts; BadInput when the file is missing or has no row."""
    p = Path(path)
    if not p.is_file():
        raise BadInput(f"{path}: no such file")
    with p.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise BadInput(f"{path}: no runs")
    return rows


def read_bench_csv(bench, name="results.csv"):
    """The rows of BENCH/name (a bench directory's results.csv, distributions.csv, ...)."""
    return read_csv(bench_dir(bench) / name)


def results_path(path):
    """A results.csv named directly, or the one inside a bench directory."""
    p = Path(path)
    return p / "results.csv" if p.is_dir() else p


def read_summaries(bench):
    """Every run's summary.json of a bench directory (runs/*/summary.json), by run name."""
    files = sorted(bench_dir(bench).glob("runs/*/summary.json"))
    if not files:
        raise BadInput(f"{bench}: no runs (runs/*/summary.json)")
    return [json.loads(f.read_text()) for f in files]


def first_seen(rows, key="planner"):
    """The distinct values of `key` over `rows`, in the order they first appear."""
    return list(dict.fromkeys(r[key] for r in rows))


def bench_planners(bench):
    """The planners a bench ran, in the order they first appear in its results.csv (in its
    runs' summaries when it has no results.csv)."""
    f = bench_dir(bench) / "results.csv"
    if f.is_file():
        with f.open(newline="") as fh:
            return first_seen(csv.DictReader(fh))
    return first_seen(read_summaries(bench))


def default_cli():
    """The basereact binary to ask: $BASEREACT_CLI, else `basereact` on PATH, else the
    repository's build/basereact (next to python/)."""
    cli = os.environ.get("BASEREACT_CLI")
    if cli:
        return cli
    on_path = shutil.which("basereact")
    if on_path:
        return on_path
    return str(Path(__file__).resolve().parents[3] / "build" / "basereact")


def planner_order(cli=None):
    """The built-in planners' names in the binary's order (`CLI list --json`'s "planners").

    `cli` is the binary's path (default: default_cli()), or the order itself: a list of names,
    or of {"name": ...} objects, or the whole `list --json` document as a dict (for tests).
    None when the binary cannot be run or does not answer with that JSON.
    """
    if isinstance(cli, dict):
        return [p["name"] for p in cli["planners"]]
    if isinstance(cli, (list, tuple)):
        return [p["name"] if isinstance(p, dict) else p for p in cli]
    try:
        out = subprocess.run([cli or default_cli(), "list", "--json"], capture_output=True,
                             text=True, timeout=30, check=True).stdout
        return [p["name"] for p in json.loads(out)["planners"]]
    except (OSError, subprocess.SubprocessError, ValueError, KeyError, TypeError):
        return None


def ordered(names, order=None):
    """`names` without repeats, sorted by `order` (a list of names, e.g. planner_order());
    names `order` does not know keep their own order, after the ones it knows."""
    names = list(dict.fromkeys(names))
    if not order:
        return names
    rank = {n: k for k, n in enumerate(order)}
    return sorted(names, key=lambda n: (n not in rank, rank.get(n, 0), names.index(n)))


def resolve_order(order):
    """The order a report sorts planners by: `order` when given (planner_order's forms),
    else the binary's (None, keeping the results' order, when it does not answer)."""
    return planner_order(order) if order is not None else planner_order()


def median(values):
    """The median of `values` (statistics.median)."""
    return statistics.median(values)


def g3(x):
    """x with 3 significant digits (format "{:.3g}")."""
    return f"{x:.3g}"


def table_header(columns):
    """A markdown table's first two lines (header and separator) for `columns`."""
    return ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]


def table_row(cells):
    """A markdown table row of `cells` (strings)."""
    return "| " + " | ".join(cells) + " |"


def text(lines):
    """`lines` joined as print() would have printed them one by one."""
    return "".join(line + "\n" for line in lines)


def print_report(report, argv, count, usage):
    """Prints report(*argv) when argv holds exactly `count` arguments; else `usage` on stderr.

    Returns the exit status: 0, or 2 on a wrong argument count."""
    if len(argv) != count:
        print(usage, file=sys.stderr)
        return 2
    sys.stdout.write(report(*argv))
    return 0
