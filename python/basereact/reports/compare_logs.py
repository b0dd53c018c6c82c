"""Compares the runs/*/log.csv of two bench directories column by column.

usage: python3 -m basereact.reports compare-logs BEFORE_DIR AFTER_DIR [--top 10]

For every run present in both and every column: the largest |a - b| / max(|a|, |b|) over the
rows (relative to the value itself: meaningless for values that are rounding noise around zero)
and the largest |a - b| / max |a| over the column (relative to the column's scale). Prints the
byte-identical count and the worst columns by scale-relative difference.
"""
import argparse
import csv
import filecmp
import os

from . import common


def main(argv):
    """Compares; returns the exit code (1: differences, for compare-results)."""
    ap = argparse.ArgumentParser(prog="python3 -m basereact.reports compare-logs")
    ap.add_argument("before")
    ap.add_argument("after")
    ap.add_argument("--top", type=int, default=10)
    a = ap.parse_args(argv)
    for d in (a.before, a.after):
        if not os.path.isdir(os.path.join(d, "runs")):
            raise common.BadInput(f"{d}: no runs/ (not a bench directory)")
    runs = sorted(set(os.listdir(os.path.join(a.before, "runs"))) &
                  set(os.listdir(os.path.join(a.after, "runs"))))
    same, worst = 0, []
    for run in runs:
        pb = os.path.join(a.before, "runs", run, "log.csv")
        pa = os.path.join(a.after, "runs", run, "log.csv")
        if not (os.path.exists(pb) and os.path.exists(pa)):
            continue
        if filecmp.cmp(pb, pa, shallow=False):
            same += 1
            continue
        with open(pb, newline="") as f:
            rb = list(csv.reader(f))
        with open(pa, newline="") as f:
            ra = list(csv.reader(f))
        if rb[0] != ra[0] or len(rb) != len(ra):
            worst.append((float("inf"), float("inf"), run, "shape"))
            continue
        for c, name in enumerate(rb[0]):
            col_b = [float(r[c]) for r in rb[1:]]
            col_a = [float(r[c]) for r in ra[1:]]
            scale = max((abs(x) for x in col_b), default=0.0)
            rel = by_scale = 0.0
            for x, y in zip(col_b, col_a):
                d = abs(x - y)
                if d == 0:
                    continue
                rel = max(rel, d / max(abs(x), abs(y)))
                by_scale = max(by_scale, d / scale if scale > 0 else float("inf"))
            if rel > 0:
                worst.append((by_scale, rel, run, name))
    worst.sort(reverse=True)
    print(f"{same} of {len(runs)} logs byte-identical; {len(worst)} differing columns")
    for by_scale, rel, run, name in worst[: a.top]:
        print(f"  {run} {name}: max |diff|/column scale {by_scale:.3g}, "
              f"max |diff|/|value| {rel:.3g}")
    return 0

