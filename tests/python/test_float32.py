# SPDX-License-Identifier: BSD-3-Clause
"""The float32 model and controllers against float64, within the tolerances
that docs/python.md states (relative to the largest entry of the float64
result)."""

import numpy as np

import fingersmc

RNG = np.random.default_rng(11)
THETA = RNG.uniform(-0.5, 1.6, (200, 3))
OMEGA = RNG.uniform(-10, 10, (200, 3))
U = RNG.uniform(-0.01, 0.01, (200, 3))


def rel_err(a32, a64):
    a64 = np.asarray(a64)
    scale = np.max(np.abs(a64), axis=tuple(range(1, a64.ndim)), keepdims=True)
    return np.max(np.abs(np.asarray(a32, dtype=np.float64) - a64) / scale)


def test_mass_matrix_float32():
    m64, m32 = fingersmc.Model(), fingersmc.ModelF32()
    assert m32.mass_matrix(THETA).dtype == np.float32
    assert rel_err(m32.mass_matrix(THETA), m64.mass_matrix(THETA)) < 1e-6


def test_forward_dynamics_float32():
    m64, m32 = fingersmc.Model(), fingersmc.ModelF32()
    assert rel_err(m32.forward_dynamics(THETA, OMEGA, U), m64.forward_dynamics(THETA, OMEGA, U)) < 1e-5
    assert rel_err(m32.gravity_vector(THETA), m64.gravity_vector(THETA)) < 5e-6
    assert rel_err(m32.coriolis_vector(THETA, OMEGA), m64.coriolis_vector(THETA, OMEGA)) < 1e-6


def test_controllers_float32_follow_float64():
    fit = fingersmc.fit_reference(
        fingersmc.ReferenceData(np.linspace(0, 1, 50), np.column_stack([np.linspace(0, 1, 50)] * 3) * 0.5)
    )
    for name in fingersmc.CONTROLLERS:
        c64 = fingersmc.controller(name)
        c32 = fingersmc.controller(name, dtype="float32")
        theta0 = np.array([0.01, 0.02, -0.01])
        c64.reset(theta0)
        c32.reset(theta0)
        for k in range(100):
            th = theta0 + 0.001 * k
            om = np.full(3, 0.5)
            r = fit.polynomial.evaluate(k * 0.001)
            u64 = c64.step(th, om, *r)
            u32 = c32.step(th, om, *r)
            assert u32.dtype == np.float32
            assert np.max(np.abs(u32 - u64)) <= 1e-5 * np.max(np.abs(u64)), (name, k)
