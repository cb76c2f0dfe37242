# SPDX-License-Identifier: BSD-3-Clause
"""The reference from Python: read_reference_csv() reads the corpus of
tests/reliability exactly as the C++ reader does (same data, or a
ValueError with the C++ InputError's one-line text), fit_reference() and
PolynomialReference.evaluate() equal the C++ fit bit for bit."""

import os
import re

import numpy as np
import pytest

import fingersmc
from conftest import assert_bitwise


def test_corpus_reads_as_in_cpp(cpp):
    assert len(cpp["csv"]) >= 10
    errors = 0
    for case in cpp["csv"]:
        if "error" in case:
            with pytest.raises(ValueError) as e:
                fingersmc.read_reference_csv(case["path"])
            assert str(e.value) == case["error"]
            errors += 1
        else:
            data = fingersmc.read_reference_csv(case["path"])
            assert data.path == case["path"]
            assert_bitwise(data.t_s, case["t_s"], case["path"] + ": t_s")
            assert_bitwise(data.theta_rad, case["theta_rad"], case["path"] + ": theta_rad")
    assert errors >= 5


def test_malformed_csv_names_file_line_field(cpp):
    # The line-and-field errors of the corpus have the form file:line: field 'x': problem.
    named = [c for c in cpp["csv"] if "error" in c and "field '" in c["error"]]
    assert named
    for case in named:
        with pytest.raises(ValueError) as e:
            fingersmc.read_reference_csv(case["path"])
        assert re.match(re.escape(case["path"]) + r":\d+: field '[a-z_]+': .+", str(e.value)), str(e.value)


def test_parse_text_and_missing_file(tmp_path):
    with pytest.raises(ValueError, match=r"^mem\.csv:3: field 'pip_deg': not a number: \"abc\"$"):
        fingersmc.parse_reference_csv("t_s,mcp_deg,pip_deg,dip_deg\n0,1,2,3\n0.1,1,abc,3\n", "mem.csv")
    missing = str(tmp_path / "none.csv")
    with pytest.raises(ValueError, match=re.escape(missing)):
        fingersmc.read_reference_csv(missing)


def test_fit_equals_cpp(cpp, source_dir):
    fit = fingersmc.fit_reference(fingersmc.read_reference_csv(str(source_dir / "data/index_finger_closing.csv")))
    want = cpp["fit"]
    assert_bitwise(fit.rms_residual_rad, want["rms_residual_rad"], "rms residual")
    assert fit.polynomial.coeffs.shape == (3, fit.polynomial.order + 1)
    assert_bitwise(fit.polynomial.coeffs.ravel(), want["coeffs"], "coefficients")
    for s in want["samples"]:
        theta, omega, alpha = fit.polynomial.evaluate(s["t"])
        assert_bitwise(theta, s["theta"], f"theta at {s['t']}")
        assert_bitwise(omega, s["omega"], f"omega at {s['t']}")
        assert_bitwise(alpha, s["alpha"], f"alpha at {s['t']}")
    times = np.array([s["t"] for s in want["samples"]])
    theta, omega, alpha = fit.polynomial.evaluate(times)
    assert theta.shape == (len(times), 3)
    assert_bitwise(alpha, [s["alpha"] for s in want["samples"]], "alpha at all times")


def test_fit_from_arrays_and_bad_order():
    t = np.linspace(0, 1, 20)
    theta = np.column_stack([t, t**2, 0.5 * t])
    fit = fingersmc.fit_reference(fingersmc.ReferenceData(t, theta), order=2)
    th, om, al = fit.polynomial.evaluate(0.5)
    assert np.allclose(th, [0.5, 0.25, 0.25]) and np.allclose(om, [1, 1, 0.5]) and np.allclose(al, [0, 2, 0])
    sample = fit.polynomial.sample(0.5)
    assert np.array_equal(sample.theta, th)
    f32 = fit.polynomial.cast_f32().evaluate(np.float32(0.5))[0]
    assert f32.dtype == np.float32 and np.allclose(f32, th, rtol=1e-6)
    with pytest.raises(ValueError, match="order"):
        fingersmc.fit_reference(fingersmc.ReferenceData(t, theta), order=11)
    with pytest.raises(ValueError, match="theta_rad: expected shape"):
        fingersmc.ReferenceData(t, theta[:5])
