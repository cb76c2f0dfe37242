# SPDX-License-Identifier: BSD-3-Clause
"""Per-call cost from Python of fingersmc's mass matrix and forward
dynamics against Pinocchio's Python crba and aba on the same finger (three
revolute joints about z, Table 1's masses, centres of mass and inertias,
gravity in the plane; the model of apps/benchmarks/peer_pinocchio.cpp).
Checks first that both give the same M and the same accelerations. A
measurement, not a test (docs/performance.md, section "Python").

    python python/benchmarks/bench_pinocchio.py [--repeat 7]

Needs Pinocchio's Python package (pip install pin) next to fingersmc.
"""

import argparse
import timeit

import numpy as np
import pinocchio as pin

import fingersmc


def finger(p):
    """Pinocchio's model of fingersmc's Params p."""
    model = pin.Model()
    parent = 0
    for i in range(3):
        placement = pin.SE3.Identity()
        placement.translation = np.array([0.0 if i == 0 else p.length_m[i - 1], 0.0, 0.0])
        j = model.addJoint(parent, pin.JointModelRZ(), placement, f"joint{i + 1}")
        inertia = pin.Inertia(p.mass_kg[i], np.array([p.com_m[i], 0.0, 0.0]), np.eye(3) * p.inertia_kgm2[i])
        model.appendBodyToJoint(j, inertia, pin.SE3.Identity())
        parent = j
    model.gravity.linear = np.array([p.gravity_mps2[0], p.gravity_mps2[1], 0.0])
    return model


def best_ns(stmt, number, repeat):
    return min(timeit.repeat(stmt, number=number, repeat=repeat)) / number * 1e9


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    p = fingersmc.Params()
    fm = fingersmc.Model(p)
    model = finger(p)
    data = model.createData()
    rng = np.random.default_rng(1)
    th, om, u = (rng.uniform(-0.5, 1.5, 3) for _ in range(3))
    b = np.asarray(p.viscous_Nms)
    m_pin = pin.crba(model, data, th)
    m_pin = np.triu(m_pin) + np.triu(m_pin, 1).T
    assert np.allclose(m_pin, fm.mass_matrix(th), rtol=1e-12, atol=1e-15), (m_pin, fm.mass_matrix(th))
    # Pinocchio has no joint damping: the viscous torque comes off u.
    dd_pin = pin.aba(model, data, th, om, u - b * om)
    assert np.allclose(dd_pin, fm.forward_dynamics(th, om, u), rtol=1e-9, atol=1e-12)
    rows = [
        ("mass matrix", best_ns(lambda: fm.mass_matrix(th), 20000, args.repeat),
         best_ns(lambda: pin.crba(model, data, th), 20000, args.repeat)),
        ("forward dynamics", best_ns(lambda: fm.forward_dynamics(th, om, u), 20000, args.repeat),
         best_ns(lambda: pin.aba(model, data, th, om, u), 20000, args.repeat)),
    ]
    print(f"fingersmc {fingersmc.__version__}, Pinocchio {pin.__version__}; best of {args.repeat}, ns per call")
    print("| call | fingersmc [ns] | Pinocchio [ns] |")
    print("|---|---:|---:|")
    for name, ours, theirs in rows:
        print(f"| {name} | {ours:.0f} | {theirs:.0f} |")


if __name__ == "__main__":
    main()
