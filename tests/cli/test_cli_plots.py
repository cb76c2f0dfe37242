#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""scripts/plot_trace.py on a finger_sim trace: the paper's figures as PNGs,
and a non-trace refused with one line (needs matplotlib)."""

import os
import subprocess
import sys

import cli_support as S
from cli_support import check, fresh_dir, run


def group_plots(plot_script):
    d = fresh_dir("plots")
    run(["--quiet"], cwd=d, expect=0)
    outdir = os.path.join(d, "figs")
    os.makedirs(outdir)
    p = subprocess.run(["/usr/bin/python3", plot_script, os.path.join(d, "finger_sim.csv"), "--outdir", outdir],
                       capture_output=True, text=True, timeout=300)
    check(p.returncode == 0, f"plot_trace.py exits 0 (rc {p.returncode}: {p.stderr.strip()[-300:]})")
    for name in ("fig6_reference_fit.png", "fig7_fault_torque.png", "fig8_joint_angles.png",
                 "fig9_fingertip_path.png", "fig10_tendon_forces.png"):
        path = os.path.join(outdir, name)
        ok = os.path.isfile(path)
        if ok:
            with open(path, "rb") as f:
                head = f.read(8)
            # A PNG signature and more than 10 kB (an empty axes is about 5 kB).
            ok = head == b"\x89PNG\r\n\x1a\n" and os.path.getsize(path) > 10000
        check(ok, f"plot_trace.py writes {name} (a PNG over 10 kB)")
    with open(os.path.join(d, "bad.csv"), "w") as f:
        f.write("t,theta_1\n0,1\n")
    p = subprocess.run(["/usr/bin/python3", plot_script, os.path.join(d, "bad.csv"), "--outdir", outdir],
                       capture_output=True, text=True, timeout=300)
    check(p.returncode == 2 and "lacks column" in p.stderr and p.stderr.count("\n") == 1,
          f"plot_trace.py on a non-trace: exit 2 with one line (rc {p.returncode}: {p.stderr!r})")



if __name__ == "__main__":
    sys.exit(S.main({"plots": lambda a: group_plots(a.plot)}))
