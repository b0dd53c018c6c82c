"""Compares two bench results.csv files row by row, timing columns aside.

usage: python3 -m basereact.reports compare-results BEFORE.csv AFTER.csv [--rtol 1e-9]
       [--planners a,b] [--column int_G]

Rows are matched by (scenario, sweep, planner, base). Prints every differing value with its
relative difference; exits 1 when a row is missing or a value differs beyond --rtol.
The timing columns are the last seven numeric ones (ResultColumns, kTimingColumns = 7): any
column whose name ends in _s, _ms, _us or _per_s, and the costs in mj_steps (*_cost_*).
"""
import argparse
import csv
import math
from pathlib import Path

from . import common

KEY = ("scenario", "sweep", "planner", "base")


def load(path):
    """({key: row}, columns) of a results.csv (or a bench directory's)."""
    path = common.results_path(path)
    if not Path(path).is_file():
        raise common.BadInput(f"{path}: no such file")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {tuple(r.get(k, "") for k in KEY): r for r in rows}, (rows[0].keys() if rows else [])


def timing(column):
    """Whether `column` is measured by a clock (or in mj_steps of the machine)."""
    return column.endswith(("_s", "_ms", "_us", "_per_s")) or column in (
        "wall_s", "plan_cost_steps_per_tick", "loop_cost_steps")


def main(argv):
    """Compares; returns the exit code (1: differences, for compare-results)."""
    ap = argparse.ArgumentParser(prog="python3 -m basereact.reports compare-results")
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--rtol", type=float, default=1e-9)
    ap.add_argument("--planners", default="")
    ap.add_argument("--column", action="append", default=[])
    a = ap.parse_args(argv)
    before, columns = load(a.before)
    after, _ = load(a.after)
    wanted = set(filter(None, a.planners.split(",")))
    bad = 0
    for key, rb in before.items():
        if wanted and key[2] not in wanted:
            continue
        ra = after.get(key)
        if ra is None:
            print("missing in after:", key)
            bad += 1
            continue
        for c in columns:
            if c in KEY or c == "id" or timing(c) or (a.column and c not in a.column):
                continue
            vb, va = rb.get(c, ""), ra.get(c, "")
            if vb == va:
                continue
            try:
                fb, fa = float(vb), float(va)
                rel = abs(fa - fb) / max(abs(fb), abs(fa), 1e-300)
                if math.isnan(fb) and math.isnan(fa):
                    continue
            except ValueError:
                rel = math.inf
            if rel > a.rtol:
                print(f"{'/'.join(key)} {c}: {vb} -> {va} (rel {rel:.3g})")
                bad += 1
    print(f"compare-results: {bad} difference(s) beyond rtol {a.rtol}")
    return 1 if bad else 0

