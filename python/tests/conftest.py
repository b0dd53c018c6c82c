"""Fixtures of the report tests: the committed benches (fixtures/) and copies to modify."""

import shutil
from pathlib import Path

import pytest

import basereact

FIXTURES = Path(__file__).resolve().parent / "fixtures"
PYTHON = Path(basereact.__file__).resolve().parents[1]  # the package under test's directory

# What `basereact list --json` answers about the fixtures' planners, in an order that is not the
# benches' (so a test sees the sort); tests pass it instead of asking the binary.
ORDER = ["balancing-arm", "base-actuators", "rns", "pseudoinverse", "local", "unoptimized"]


@pytest.fixture
def fixtures():
    """The committed fixture benches' directory (read only)."""
    return FIXTURES


@pytest.fixture
def copy(tmp_path):
    """copy(name): a writable copy of fixture bench `name` under tmp_path."""
    def make(name):
        dest = tmp_path / name
        shutil.copytree(FIXTURES / name, dest)
        return dest
    return make
