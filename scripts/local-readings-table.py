#!/usr/bin/env python3
"""Shim: `python3 -m basereact.reports local-readings` (python/basereact/reports/)."""
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "python"))
from basereact.reports.__main__ import main  # noqa: E402

sys.exit(main(["local-readings"] + sys.argv[1:]))
