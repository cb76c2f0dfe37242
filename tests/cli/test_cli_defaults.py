#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""finger_sim with no arguments: the paper scenario's trace (header, rows,
maxima, kinematics, fault, start, tendon forces, number format) and where
an installed finger_sim finds its default reference."""

import math
import os
import shutil
import subprocess
import sys

import cli_support as S
from cli_support import check, fresh_dir, max_errors_deg, read_trace, run

PAPER_MAX_DEG = (0.1, 0.8, 0.8)  # paper section 4, with the fault
RAD = S.RAD

def group_defaults():
    d = fresh_dir("defaults")
    rc, out, err = run([], cwd=d, expect=0)
    path = os.path.join(d, "finger_sim.csv")
    if not check(os.path.isfile(path), "no arguments: finger_sim.csv written in the working folder"):
        return
    header, rows, cols, lines = read_trace(path)
    # The header the trace carries is the column list --help documents.
    columns = S.trace_columns_from_help()
    check(len(columns) == 28 and header == ",".join(columns),
          f"header is the 28 columns --help lists (got {header}, --help lists {columns})")
    # 0.96 s at 1 kHz: rows k = 0..960 (sim::sampleCount: N = ceil(0.96/0.001 - 1e-9) = 960).
    check(len(rows) == 961, f"961 data rows (got {len(rows)})")
    check(all(len(r) == 28 for r in rows), "every row has 28 fields")
    # t_k = k dt from an integer tick (spec 7): exactly the double k * 0.001.
    check(all(t == k * 0.001 for k, t in enumerate(cols["t"])), "t_k == k * 0.001 exactly on every row")
    emax = max_errors_deg(cols)
    for j in range(3):
        check(emax[j] < PAPER_MAX_DEG[j], f"joint {j + 1} max error {emax[j]:.4f} deg within the paper's "
              f"{PAPER_MAX_DEG[j]} deg")
    # spec 7: an independent implementation gives about 0.062 / 0.188 / 0.238 deg;
    # 0.002 deg covers its three printed digits and integrator tolerance.
    for j, ref in enumerate((0.062, 0.188, 0.238)):
        check(abs(emax[j] - ref) < 0.002, f"joint {j + 1} max error {emax[j]:.4f} deg matches spec 7's {ref}")
    # The summary prints the same maxima (4 decimals: tolerance 6e-5 deg).
    line = [ln for ln in out.splitlines() if ln.strip().startswith("max, whole run")]
    if check(len(line) == 1, "summary has a 'max, whole run' line"):
        printed = [float(v) for v in line[0].split()[-3:]]
        check(all(abs(p - e) < 6e-5 for p, e in zip(printed, emax)),
              f"summary maxima {printed} equal the trace's {emax}")
    for word in ("RMS, whole run", "t >= 0.5 s", "flexor", "extensor", "steps", "real-time factor", "within"):
        check(word in out, f"summary mentions '{word}'")
    check(err == "", f"nothing on stderr on success (got {err!r})")
    # Fingertip = spec 1 forward kinematics of theta (1e-12 m: round-off on 0.075 m).
    worst = 0.0
    for k in range(len(rows)):
        a1 = cols["theta_1"][k]
        a12 = a1 + cols["theta_2"][k]
        a123 = a12 + cols["theta_3"][k]
        x = S.LENGTH[0] * math.cos(a1) + S.LENGTH[1] * math.cos(a12) + S.LENGTH[2] * math.cos(a123)
        y = S.LENGTH[0] * math.sin(a1) + S.LENGTH[1] * math.sin(a12) + S.LENGTH[2] * math.sin(a123)
        worst = max(worst, abs(x - cols["tip_x"][k]), abs(y - cols["tip_y"][k]))
    check(worst < 1e-12, f"tip_x, tip_y are the forward kinematics of theta (worst {worst:.3g} m)")
    # Fault (spec 3, 7): zero before 0.5 s, |tau| <= mu after, and active.
    before = [v for t, v in zip(cols["t"], cols["tau_fault_2"]) if t < 0.5]
    after = [v for t, v in zip(cols["t"], cols["tau_fault_2"]) if t >= 0.5]
    check(all(v == 0.0 for v in before), "tau_fault_2 is 0 before t_fault")
    check(all(abs(v) <= 5e-4 * (1 + 1e-12) for v in after), "|tau_fault_2| <= mu after t_fault")
    check(any(v != 0.0 for v in after), "the fault acts after t_fault")
    # Start (spec 7): theta(0) = theta_ref(0), at rest; filter at G(theta(0)).
    check(all(cols[f"theta_{j}"][0] == cols[f"theta_ref_{j}"][0] for j in (1, 2, 3)), "theta(0) = theta_ref(0)")
    check(all(cols[f"omega_{j}"][0] == 0.0 for j in (1, 2, 3)), "omega(0) = 0")
    G = S.gravity_torque([cols[f"theta_{j}"][0] for j in (1, 2, 3)])
    # 1e-12 relative: two orders of summation of the same few terms.
    check(all(abs(cols[f"u_eq_hat_{j + 1}"][0] - G[j]) <= 1e-12 * abs(G[j]) for j in range(3)),
          f"u_eq_hat(0) = G(theta(0)) of spec 3 (got {[cols[f'u_eq_hat_{j}'][0] for j in (1, 2, 3)]}, want {G})")
    # Tendons pull only (spec 4).
    check(all(cols[c][k] >= 0.0 for c in columns if c.startswith("F_") for k in range(len(rows))),
          "every tendon force >= 0")
    # Shortest round trip (std::to_chars): each field parses back to its
    # double, and one significant digit fewer would not (not %.17g).
    not_shortest = []
    for ln in lines[::37]:
        for s in ln.split(","):
            v = float(s)
            n = S.significant_digits(s)
            if n > 1 and float(f"{v:.{n - 2}e}") == v:
                not_shortest.append(s)
    check(not not_shortest, f"numbers in shortest round-trip form (too long: {not_shortest[:3]})")


def group_install_layout():
    """The default reference of an installed finger_sim is
    <prefix>/share/fingersmc/index_finger_closing.csv, found from the
    executable's own folder (<prefix>/bin), before the source tree's."""
    prefix = fresh_dir("install_layout")
    os.makedirs(os.path.join(prefix, "bin"))
    os.makedirs(os.path.join(prefix, "share", "fingersmc"))
    exe = os.path.join(prefix, "bin", "finger_sim")
    shutil.copy2(S.EXE, exe)
    # A distinct data set (constant 20/30/40 deg), so the test sees which file was used.
    with open(os.path.join(prefix, "share", "fingersmc", "index_finger_closing.csv"), "w") as f:
        f.write("t_s,mcp_deg,pip_deg,dip_deg\n" + "".join(f"{0.08 * k!r},20,30,40\n" for k in range(13)))
    run_dir = fresh_dir("install_layout_run")
    p = subprocess.run([exe, "--quiet", "--duration", "0.01"], cwd=run_dir, capture_output=True, text=True, timeout=60)
    check(p.returncode == 0, f"installed layout: exit 0 (rc {p.returncode}: {p.stderr.strip()})")
    if p.returncode == 0:
        c = read_trace(os.path.join(run_dir, "finger_sim.csv"))[2]
        # 1e-12 rad: a constant fitted by QR.
        got = [c[f"theta_ref_{j}"][0] / RAD for j in (1, 2, 3)]
        check(all(abs(g - w) < 1e-9 for g, w in zip(got, (20, 30, 40))),
              f"installed layout: the reference comes from <prefix>/share/fingersmc ({got} deg)")
    # Without share/fingersmc next to it, the source tree's data/ is used.
    shutil.rmtree(os.path.join(prefix, "share"))
    p = subprocess.run([exe, "--duration", "0.01"], cwd=run_dir, capture_output=True, text=True, timeout=60)
    check(p.returncode == 0 and os.path.join("data", "index_finger_closing.csv") in p.stdout,
          f"no share/ folder: the source tree's data/index_finger_closing.csv is used ({p.stdout[:300]!r})")



if __name__ == "__main__":
    sys.exit(S.main({"defaults": lambda a: (group_defaults(), group_install_layout())}))
