"""Shared fixtures of the Python API's tests (run by CTest with PYTHONPATH=<build>/python and
FORMSIM_BINARY=<build>/src/cli/formsim; see tests/CMakeLists.txt)."""

import os
import subprocess

import numpy as np
import pytest

import formsim


@pytest.fixture(scope="session")
def formsim_binary():
    path = os.environ.get("FORMSIM_BINARY")
    if not path or not os.path.exists(path):
        pytest.skip("FORMSIM_BINARY (the formsim program) is not set")
    return path


@pytest.fixture(scope="session")
def report_scenario():
    return formsim.load_scenario()


@pytest.fixture(scope="session")
def builtin_run(report_scenario):
    """The report's scenario on the kinematic plant with the built-in law (shared: ~0.2 s)."""
    return formsim.run(report_scenario)


def read_csv(path):
    """timeseries.csv read by numpy on its own (empty cells as NaN), column -> array."""
    data = np.genfromtxt(path, delimiter=",", names=True, dtype=np.float64, deletechars="",
                         filling_values=np.nan)
    return {name: np.asarray(data[name], dtype=np.float64) for name in data.dtype.names}


def run_cli(binary, *args):
    return subprocess.run([binary, *args], capture_output=True, text=True, timeout=120)
