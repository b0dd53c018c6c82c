"""Copies the benches make_fixtures.sh ran into fixtures/, keeping only what the reports read.

    python3 python/tests/trim_fixtures.py SRC DEST   (make_fixtures.sh runs it)

Keeps distributions.csv, fastest.csv and results.csv (but a Monte Carlo bench's), and of each
run's summary.json (but a Monte Carlo bench's) only the keys the reports read (the station's
sites: their verdicts).
"""

import json
import shutil
import sys
from pathlib import Path

SUMMARY_KEYS = ["scenario", "base", "planner", "status", "reason", "cost_integral",
                "arm_cost_integral", "saturation", "loop_steps_per_s"]
SITE_KEYS = ["peak_ug", "worst_band_margin_db", "transient_margin_db", "compliant"]


def trim_summary(j):
    """The part of a run's summary.json the reports read."""
    out = {k: j[k] for k in SUMMARY_KEYS if k in j}
    if "station" in j:
        out["station"] = {"rack": j["station"]["rack"],
                          "sites": {name: {k: site[k] for k in SITE_KEYS}
                                    for name, site in j["station"]["sites"].items()}}
    return out


def main(src, dest):
    """Copies the kept files of every bench under src to the same paths under dest."""
    src, dest = Path(src), Path(dest)
    for f in sorted(src.rglob("*")):
        rel = f.relative_to(src)
        top = "runs" not in rel.parts
        monte_carlo = (f.parent / "distributions.csv").exists()  # its results.csv: not read
        if top and (f.name in ("distributions.csv", "fastest.csv") or
                    f.name == "results.csv" and not monte_carlo):
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(f, dest / rel)
        elif f.name == "summary.json" and rel.parts[-3] == "runs" and \
                not (f.parents[2] / "distributions.csv").exists():  # Monte Carlo: not read
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            (dest / rel).write_text(json.dumps(trim_summary(json.loads(f.read_text())),
                                               indent=1) + "\n")

if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
