"""What the command line writes, read back: a run directory and a bench directory.

Pure Python (NumPy; pandas only for ``to_pandas``): works on any directory ``basereact run`` or
``basereact bench`` wrote, with or without the compiled module.
"""

import csv
import json
import math
from collections.abc import Mapping
from pathlib import Path


class Log(Mapping):
    """``log.csv`` as columns: ``log["t"]``, ``log["cost"]`` are NumPy arrays (one value a logged
    tick; the header's names, docs/outputs.md)."""

    def __init__(self, columns, data):
        self._columns = list(columns)
        self._data = data  # 2-D array, rows x columns

    @classmethod
    def read(cls, path):
        """Reads a ``log.csv`` (a header line, then numbers)."""
        import numpy as np

        path = Path(path)
        with path.open() as f:
            header = f.readline().strip().split(",")
            empty = not f.readline()
        if empty:  # a run that failed before its first tick
            return cls(header, np.zeros((0, len(header))))
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
        return cls(header, data)

    @property
    def columns(self):
        """The column names, in the file's order."""
        return list(self._columns)

    def __getitem__(self, name):
        try:
            return self._data[:, self._columns.index(name)]
        except ValueError:
            raise KeyError(f"log has no column {name!r} (it has {len(self._columns)}: "
                           f"{', '.join(self._columns[:8])}, ...)") from None

    def __iter__(self):
        return iter(self._columns)

    def __len__(self):
        return len(self._columns)

    @property
    def rows(self):
        """The number of logged ticks."""
        return 0 if self._data is None else self._data.shape[0]

    def to_numpy(self):
        """The whole log, rows x columns."""
        return self._data

    def to_pandas(self):
        """The log as a ``pandas.DataFrame`` (pandas must be installed)."""
        import pandas as pd

        return pd.DataFrame(self._data, columns=self._columns)

    def __repr__(self):
        return f"<basereact.Log {self.rows} rows x {len(self._columns)} columns>"


class RunResult:
    """One run: ``summary`` (summary.json as a dict), ``log`` (log.csv, a Log), ``dir`` (the run
    directory, or None when the run was made in a temporary one)."""

    def __init__(self, summary, log, dir=None, line=""):
        self.summary = summary
        self.log = log
        self.dir = Path(dir) if dir is not None else None
        self.line = line

    @property
    def ok(self):
        return self.summary.get("status") == "ok"

    @property
    def reason(self):
        return self.summary.get("reason", "")

    def __repr__(self):
        s = self.summary
        return (f"<basereact.RunResult {s.get('scenario')} {s.get('planner')} {s.get('base')} "
                f"{s.get('status')} cost_integral={s.get('cost_integral')}>")


def load_run(dir):
    """The run in ``dir`` (what ``basereact run --out DIR`` wrote): its summary and log."""
    dir = Path(dir)
    summary_file = dir / "summary.json"
    if not summary_file.exists():
        raise FileNotFoundError(f"{dir}: no summary.json (not a run directory, or the run was "
                                "stopped before it started)")
    summary = json.loads(summary_file.read_text())
    log = Log.read(dir / "log.csv") if (dir / "log.csv").exists() else Log([], None)
    return RunResult(summary, log, dir)


def _value(text):
    """A results.csv cell: a float when it is a number, None when empty, else the text."""
    if text == "":
        return None
    try:
        return float(text)
    except ValueError:
        return text


# results.csv's text columns (everything else is a number or empty)
_TEXT_COLUMNS = {"name", "scenario", "sweep", "planner", "strategy", "base", "status", "reason"}


class BenchResult:
    """A bench: ``rows`` (results.csv, one dict a run, numbers as floats, empty cells None),
    ``dir``, ``status`` (the command line's exit status: 0 all ok, 1 some run not ok)."""

    def __init__(self, rows, columns, dir, status=0):
        self.rows = rows
        self.columns = columns
        self.dir = Path(dir)
        self.status = status

    def to_pandas(self):
        """results.csv as a ``pandas.DataFrame``."""
        import pandas as pd

        return pd.DataFrame(self.rows, columns=self.columns)

    def run(self, name):
        """The run ``name`` (a row's ``name``) from its directory: a RunResult."""
        return load_run(self.dir / "runs" / name)

    def __len__(self):
        return len(self.rows)

    def __repr__(self):
        not_ok = sum(1 for r in self.rows if r.get("status") != "ok")
        return f"<basereact.BenchResult {len(self.rows)} runs, {not_ok} not ok, in {self.dir}>"


def load_bench(dir, status=0):
    """The bench in ``dir`` (what ``basereact bench --out DIR`` wrote): its results.csv rows."""
    dir = Path(dir)
    results = dir / "results.csv"
    if not results.exists():
        raise FileNotFoundError(f"{dir}: no results.csv (not a bench directory)")
    with results.open(newline="") as f:
        reader = csv.DictReader(f)
        columns = list(reader.fieldnames or [])
        rows = []
        for raw in reader:
            row = {}
            for k, v in raw.items():
                if k in _TEXT_COLUMNS:
                    row[k] = v
                elif k in ("id", "point", "seed") and v != "":
                    row[k] = int(v)
                else:
                    row[k] = _value(v)
            rows.append(row)
    return BenchResult(rows, columns, dir, status)


def is_close(a, b, rtol, atol=0.0):
    """Whether two results.csv values agree: |a - b| <= rtol max(|a|, |b|) + atol (text and None
    must be equal)."""
    if isinstance(a, float) and isinstance(b, float):
        if math.isnan(a) or math.isnan(b):
            return math.isnan(a) and math.isnan(b)
        return abs(a - b) <= rtol * max(abs(a), abs(b)) + atol
    return a == b
