# SPDX-License-Identifier: BSD-3-Clause
"""Every controller of the C++ registry (ControllerTypes) steps from Python
exactly as in C++ over a short closed loop (tests/python/cpp_reference.cpp
records the C++ run: measurements, references, outputs), with the default
options and with every tunable changed, in float64 and float32."""

import numpy as np
import pytest

import fingersmc
from conftest import assert_bitwise

REGISTRIES = {"float64": (np.float64, fingersmc.CONTROLLERS), "float32": (np.float32, fingersmc.CONTROLLERS_F32)}


def test_every_cpp_controller_is_bound(cpp):
    for kind, (_, registry) in REGISTRIES.items():
        names = {run["name"] for run in cpp["controllers"] if run["dtype"] == kind}
        assert names == set(registry), kind
    assert len(cpp["controllers"]) == 2 * 2 * len(fingersmc.CONTROLLERS)


def pytest_generate_tests(metafunc):
    # The helper records two runs (defaults, modified) per controller and dtype.
    if "run_index" in metafunc.fixturenames:
        metafunc.parametrize("run_index", range(2 * 2 * len(fingersmc.CONTROLLERS)))


def test_closed_loop_equals_cpp(cpp, run_index):
    runs = cpp["controllers"]
    assert run_index < len(runs)
    run = runs[run_index]
    dtype, registry = REGISTRIES[run["dtype"]]
    controller = registry[run["name"]](**run["options"])
    for key, value in run["options"].items():  # the options arrived under their names
        got = controller.options[key]
        if isinstance(value, str):
            assert got == value, key
        else:
            assert np.array_equal(np.asarray(got).astype(dtype), np.asarray(value).astype(dtype)), key
    controller.reset(np.asarray(run["theta0"]).astype(dtype))
    faults = 0
    for k, s in enumerate(run["steps"]):
        args = [np.asarray(s[name]).astype(dtype) for name in ("theta", "omega", "theta_ref", "omega_ref", "alpha_ref")]
        u, flexor, extensor = controller.step(*args, forces=True)
        what = f"{run['name']} {run['dtype']} step {k}"
        assert_bitwise(u, s["u"], what + ": u", dtype)
        assert_bitwise(flexor, s["flexor"], what + ": flexor", dtype)
        assert_bitwise(extensor, s["extensor"], what + ": extensor", dtype)
        assert_bitwise(controller.sigma, s["sigma"], what + ": sigma", dtype)
        assert_bitwise(controller.u_eq_hat, s["u_eq_hat"], what + ": u_eq_hat", dtype)
        assert controller.status == s["status"], what
        assert controller.allocation_status == s["allocation_status"], what
        assert controller.fault == s["fault"], what
        assert controller.fault_count == s["fault_count"], what
        faults += s["fault"]
    assert faults == 1  # the NaN measurement at step 60
    if run["options"]:
        # The tight torque limit is active at some step of the modified run.
        assert any(s["status"] == "clipped" for s in run["steps"])


def test_step_with_a_reference_sample_equals_step_with_arrays(cpp):
    run = cpp["controllers"][0]
    a = fingersmc.controller(run["name"])
    b = fingersmc.controller(run["name"])
    a.reset(run["theta0"])
    b.reset(run["theta0"])
    for s in run["steps"][:20]:
        ref = fingersmc.ReferenceSample(s["theta_ref"], s["omega_ref"], s["alpha_ref"])
        ua = a.step(s["theta"], s["omega"], ref)
        ub = b.step(s["theta"], s["omega"], s["theta_ref"], s["omega_ref"], s["alpha_ref"])
        assert np.array_equal(ua, ub)


def test_controller_factory_and_options_roundtrip():
    for name, cls in fingersmc.CONTROLLERS.items():
        c = fingersmc.controller(name, dtype="float32")
        assert type(c) is fingersmc.CONTROLLERS_F32[name]
        c64 = cls()
        again = cls(**c64.options)
        assert again.options.keys() == c64.options.keys()
        assert cls.name == name
    with pytest.raises(ValueError, match="unknown name 'nope'"):
        fingersmc.controller("nope")
    with pytest.raises(ValueError, match="dtype"):
        fingersmc.controller("smc", dtype="int8")
