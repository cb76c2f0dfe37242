# SPDX-License-Identifier: BSD-3-Clause
"""The model functions from Python equal the C++ core's bit for bit, at
random states (tests/python/cpp_reference.cpp prints the C++ values), in
float64 and float32, for single states and for (N, 3) batches."""

import numpy as np
import pytest

import fingersmc
from conftest import assert_bitwise

DTYPES = {"float64": (np.float64, fingersmc.Model), "float32": (np.float32, fingersmc.ModelF32)}


def model_of(cpp, kind):
    params = fingersmc.Params(**cpp["params"])
    return DTYPES[kind][1](params)


def results(model, s, dtype):
    """The values the C++ helper prints for one state, from Python."""
    th, om, u, tau, al = (np.asarray(s[k]).astype(dtype) for k in ("theta", "omega", "u", "tau_d", "alpha"))
    flexor, extensor, status = model.allocate_tendon_forces(th, u, pretension_N=0.05, max_flexor_N=1.5)
    R_flexor, R_extensor = model.tendon_map(th)
    return {
        "M": model.mass_matrix(th),
        "C": model.coriolis_vector(th, om),
        "G": model.gravity_vector(th),
        "fd": model.forward_dynamics(th, om, u),
        "fd_tau": model.forward_dynamics(th, om, u, tau),
        "id": model.inverse_dynamics(th, om, al),
        "ke": np.asarray(model.kinetic_energy(th, om), dtype=dtype),
        "pe": np.asarray(model.potential_energy(th), dtype=dtype),
        "tip": model.fingertip_position(th),
        "tip_jacobian": model.fingertip_jacobian(th),
        "com1": model.centre_of_mass(th, 1),
        "flexor_attachment2_jacobian": model.flexor_attachment_jacobian(th, 2),
        "R_flexor": R_flexor,
        "R_extensor": R_extensor,
        "appendix_b_flexor": model.flexor_forces_appendix_b(th, u),
        "appendix_b_extensor": model.extensor_forces_appendix_b(th, u),
        "flexor": flexor,
        "extensor": extensor,
        "status": status,
    }


@pytest.mark.parametrize("kind", ["float64", "float32"])
def test_single_states_equal_cpp(cpp, kind):
    dtype = DTYPES[kind][0]
    model = model_of(cpp, kind)
    for k, s in enumerate(cpp["states"]):
        got = results(model, s, dtype)
        want = s[kind]
        assert got.keys() == want.keys()
        assert got.pop("status") == want["status"], f"state {k}: allocation status"
        for name, value in got.items():
            assert_bitwise(value, want[name], f"{kind} state {k}: {name}", dtype)


@pytest.mark.parametrize("kind", ["float64", "float32"])
def test_batches_equal_cpp(cpp, kind):
    dtype = DTYPES[kind][0]
    model = model_of(cpp, kind)
    stack = {k: np.array([s[k] for s in cpp["states"]]).astype(dtype) for k in ("theta", "omega", "u", "tau_d")}
    want = {name: np.array([s[kind][name] for s in cpp["states"]]) for name in ("M", "C", "G", "fd", "fd_tau", "ke")}
    th, om, u, tau = stack["theta"], stack["omega"], stack["u"], stack["tau_d"]
    n = len(th)
    assert model.mass_matrix(th).shape == (n, 3, 3)
    assert_bitwise(model.mass_matrix(th), want["M"], "batched M", dtype)
    assert_bitwise(model.coriolis_vector(th, om), want["C"], "batched C", dtype)
    assert_bitwise(model.gravity_vector(th), want["G"], "batched G", dtype)
    assert_bitwise(model.forward_dynamics(th, om, u), want["fd"], "batched forward dynamics", dtype)
    assert_bitwise(model.forward_dynamics(th, om, u, tau), want["fd_tau"], "batched forward dynamics", dtype)
    assert_bitwise(model.kinetic_energy(th, om), want["ke"], "batched kinetic energy", dtype)
    flexor, extensor, statuses = model.allocate_tendon_forces(th, u, pretension_N=0.05, max_flexor_N=1.5)
    assert_bitwise(flexor, [s[kind]["flexor"] for s in cpp["states"]], "batched flexor forces", dtype)
    assert_bitwise(extensor, [s[kind]["extensor"] for s in cpp["states"]], "batched extensor forces", dtype)
    assert statuses == [s[kind]["status"] for s in cpp["states"]]
    R_flexor, R_extensor = model.tendon_map(th)
    assert_bitwise(R_flexor, [s[kind]["R_flexor"] for s in cpp["states"]], "batched tendon map", dtype)
    assert_bitwise(R_extensor, [s[kind]["R_extensor"] for s in cpp["states"]], "batched tendon map", dtype)


def test_model_takes_the_params_it_is_given(cpp):
    # The helper's parameters are not the defaults: a binding that ignored
    # them would fail the exact comparisons above; check the premise.
    params = fingersmc.Params(**cpp["params"])
    assert params != fingersmc.Params()
    th = np.asarray(cpp["states"][0]["theta"])
    assert not np.array_equal(fingersmc.Model(params).gravity_vector(th), fingersmc.Model().gravity_vector(th))
