"""Fixtures of the module's tests (ctest PythonModule): the package from the build tree
(PYTHONPATH=BUILD/python) and the command line of the same build (BASEREACT_CLI)."""

import os
import subprocess

import pytest

import basereact


@pytest.fixture(scope="session")
def cli():
    """cli(*args): runs the build's `basereact` and returns the CompletedProcess."""
    program = os.environ["BASEREACT_CLI"]

    def run(*args, check=True):
        return subprocess.run([program, *args], capture_output=True, text=True, check=check)

    return run


@pytest.fixture(scope="session")
def py_pseudoinverse():
    """The Python pseudo-inverse (basereact.examples.pseudoinverse), registered."""
    from basereact.examples.pseudoinverse import PyPseudoInverse

    basereact.register_planner(PyPseudoInverse)
    return PyPseudoInverse
