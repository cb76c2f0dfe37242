# SPDX-License-Identifier: BSD-3-Clause
"""Per-call cost of fingersmc's model functions and a controller step from
Python, single calls and (N, 3) batches. A measurement, not a test: it
prints a table (docs/performance.md, section "Python", quotes it with the
command). Each figure is the best of `--repeat` timeit runs.

    python python/benchmarks/bench_model.py [--batch 1000] [--repeat 7]
"""

import argparse
import platform
import sys
import timeit

import numpy as np

import fingersmc


def best_ns(stmt, number, repeat):
    return min(timeit.repeat(stmt, number=number, repeat=repeat)) / number * 1e9


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=1000, help="rows of the batched calls")
    parser.add_argument("--repeat", type=int, default=7, help="timeit repetitions (the best is reported)")
    args = parser.parse_args()
    rng = np.random.default_rng(1)
    n = args.batch
    theta, omega, u = (rng.uniform(-0.5, 1.5, (n, 3)) for _ in range(3))
    rows = []
    for label, model in (("float64", fingersmc.Model()), ("float32", fingersmc.ModelF32())):
        dt = np.float64 if label == "float64" else np.float32
        th, om, uu = theta.astype(dt), omega.astype(dt), u.astype(dt)
        t1, o1, u1 = th[0].copy(), om[0].copy(), uu[0].copy()
        cases = [
            ("mass_matrix", lambda: model.mass_matrix(t1), lambda: model.mass_matrix(th)),
            ("gravity_vector", lambda: model.gravity_vector(t1), lambda: model.gravity_vector(th)),
            ("forward_dynamics", lambda: model.forward_dynamics(t1, o1, u1), lambda: model.forward_dynamics(th, om, uu)),
            ("tendon_map", lambda: model.tendon_map(t1), lambda: model.tendon_map(th)),
        ]
        for name, single, batch in cases:
            rows.append((f"{name} ({label})", best_ns(single, 20000, args.repeat), best_ns(batch, 20, args.repeat) / n))
    theta_list = [0.1, 0.2, 0.3]
    m = fingersmc.Model()
    rows.append(("mass_matrix (float64, list in)", best_ns(lambda: m.mass_matrix(theta_list), 20000, args.repeat), None))
    # A float out: the call and its input conversion without a result array.
    t1 = theta[0].copy()
    rows.append(("potential_energy (float64)", best_ns(lambda: m.potential_energy(t1), 20000, args.repeat), None))
    for name in fingersmc.CONTROLLERS:
        c = fingersmc.controller(name)
        c.reset(theta[0])
        z = np.zeros(3)
        t1 = theta[0].copy()
        rows.append((f"{name}.step", best_ns(lambda: c.step(t1, z, t1, z, z), 20000, args.repeat), None))
        rows.append(
            (f"{name}.step(forces=True)", best_ns(lambda: c.step(t1, z, t1, z, z, forces=True), 20000, args.repeat), None)
        )
    print(f"fingersmc {fingersmc.__version__}, Python {platform.python_version()} ({sys.executable}), "
          f"numpy {np.__version__}, batch {n} rows")
    print(f"| call | single call [ns] | batched, per row [ns] |")
    print("|---|---:|---:|")
    for name, single, per_row in rows:
        print(f"| `{name}` | {single:.0f} | {'' if per_row is None else f'{per_row:.1f}'} |")


if __name__ == "__main__":
    main()
