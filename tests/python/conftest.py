# SPDX-License-Identifier: BSD-3-Clause
"""Shared fixtures of the Python package's tests.

scripts/python-test.sh (ctest python_package) sets
FINGERSMC_CPP_REFERENCE_JSON to the output of the fingersmc_py_reference
helper (the C++ values) and FINGERSMC_SOURCE_DIR to the repository.
"""

import json
import os
import pathlib

import numpy as np
import pytest


@pytest.fixture(scope="session")
def source_dir() -> pathlib.Path:
    env = os.environ.get("FINGERSMC_SOURCE_DIR")
    return pathlib.Path(env) if env else pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cpp():
    path = os.environ.get("FINGERSMC_CPP_REFERENCE_JSON")
    if not path:
        pytest.skip("FINGERSMC_CPP_REFERENCE_JSON not set: run through ctest -R python_package")
    with open(path, encoding="utf-8") as f:
        return json.load(f)


def bits(a, dtype=np.float64):
    """The bit patterns of a as integers, so that == is exact (also for -0.0)."""
    a = np.asarray(a, dtype=dtype)
    return a.view(np.uint64 if a.dtype == np.float64 else np.uint32)


def assert_bitwise(actual, expected, what, dtype=np.float64):
    """actual (a result of dtype) has exactly the bits of expected (C++ values
    printed in shortest round-trip form of the double they convert to)."""
    actual = np.asarray(actual)
    assert actual.dtype == dtype, f"{what}: dtype {actual.dtype}, expected {np.dtype(dtype)}"
    want = np.asarray(expected, dtype=np.float64).astype(dtype).reshape(actual.shape)
    if not np.array_equal(bits(actual, dtype), bits(want, dtype)):
        diff = np.max(np.abs(actual.astype(np.float64) - want.astype(np.float64)))
        raise AssertionError(f"{what}: differs from C++ (max |diff| {diff:g})\n{actual}\n{want}")


def _program(env: str) -> pathlib.Path:
    path = os.environ.get(env)
    if not path:
        pytest.skip(f"{env} not set: run through ctest -R python_package")
    return pathlib.Path(path)


@pytest.fixture(scope="session")
def finger_sim() -> pathlib.Path:
    """The finger_sim program of the same tree (scripts/python-test.sh sets it)."""
    return _program("FINGERSMC_FINGER_SIM")


@pytest.fixture(scope="session")
def finger_sweep() -> pathlib.Path:
    """The finger_sweep program of the same tree."""
    return _program("FINGERSMC_FINGER_SWEEP")


def require(module: str):
    """Imports an optional test dependency; the ctest run installs them all
    (FINGERSMC_TEST_EXTRAS=1), so there a missing one fails instead of skipping."""
    if os.environ.get("FINGERSMC_TEST_EXTRAS") == "1":
        import importlib

        return importlib.import_module(module)
    return pytest.importorskip(module)
