"""Ctrl-C in Python stops a run as SIGINT stops the command line, then raises KeyboardInterrupt
with Python's own handler back."""

import os
import signal
import subprocess
import sys
import time

import basereact

SCRIPT = r"""
import signal, sys, time
import numpy as np
import basereact

class Slow(basereact.Planner):
    name = "py-slow"
    def reset(self, setup):
        self.q0 = setup.qpos0[-setup.n:].copy()
    def plan(self, state):
        time.sleep(0.02)
        q = np.tile(self.q0, (5, 1))
        return q, 0 * q, 0 * q

basereact.register_planner(Slow)
print("ready", flush=True)
try:
    basereact.run("example1", planner="py-slow", out=sys.argv[1])
except KeyboardInterrupt:
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    print("interrupted", flush=True)
    sys.exit(0)
print("not interrupted", flush=True)
sys.exit(3)
"""


def interrupted(script, out, after):
    """Runs `script` with `out` in a child interpreter, sends it SIGINT `after` seconds past its
    "ready", and returns what it printed (it must exit 0: it caught KeyboardInterrupt)."""
    child = subprocess.Popen([sys.executable, "-c", script, str(out)],
                             stdout=subprocess.PIPE, text=True, env=os.environ)
    assert child.stdout.readline().strip() == "ready"
    time.sleep(after)
    child.send_signal(signal.SIGINT)
    printed, _ = child.communicate(timeout=60)
    assert child.returncode == 0, printed
    return printed


def test_ctrl_c_stops_a_run_and_raises_keyboard_interrupt(tmp_path):
    out = interrupted(SCRIPT, tmp_path / "r", after=1.0)
    assert out.strip() == "interrupted"
    summary = (tmp_path / "r" / "summary.json").read_text()
    assert '"status": "interrupted"' in summary


BENCH_SCRIPT = SCRIPT.replace(
    'basereact.run("example1", planner="py-slow", out=sys.argv[1])',
    'basereact.bench(["example1", "example2"], planners=["py-slow", "unoptimized"], '
    'bases="mounted", out=sys.argv[1], jobs=2, figures=False, quiet=True)')


def test_ctrl_c_stops_a_bench_writes_its_tables_and_raises_keyboard_interrupt(tmp_path):
    out = interrupted(BENCH_SCRIPT, tmp_path / "b", after=1.5)
    assert out.strip().splitlines()[-1] == "interrupted"
    rows = basereact.load_bench(tmp_path / "b").rows
    assert len(rows) == 4
    assert any(r["status"] == "interrupted" for r in rows)
