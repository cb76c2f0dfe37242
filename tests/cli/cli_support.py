#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""What the end-to-end tests of finger_sim share: running the program, the
trace reader, the model written out independently (spec 1-3), and the
values the checks need, read from the program or the library's header
rather than retyped (the trace header from --help and the trace itself,
Table 1 from include/fingersmc/params.hpp).

Each test_cli_<group>.py calls main() with its groups:

    test_cli_<group>.py --exe FINGER_SIM --workdir DIR --group GROUP
                        [--source-dir DIR] [--sweep FINGER_SWEEP] [--plot SCRIPT]
                        [--controllers smc,ctc,...]

Each check states its tolerance and why. Python standard library only.
"""

import argparse
import math
import os
import re
import shutil
import subprocess

RAD = math.pi / 180.0

EXE = None
SWEEP = None
WORK = None
SOURCE = None
FAILURES = []
# Table 1 (spec 2), read by load_table1() from the library's defaults.
MASS = LENGTH = COM = INERTIA = None


def check(cond, what):
    if not cond:
        FAILURES.append(what)
        print("FAIL: " + what)
    return cond


def run(args, cwd=None, expect=None, env=None):
    """Runs finger_sim; returns (rc, stdout, stderr)."""
    p = subprocess.run([EXE] + list(args), cwd=cwd or WORK, capture_output=True, text=True, timeout=300, env=env)
    if expect is not None and p.returncode != expect:
        check(False, f"finger_sim {' '.join(args)}: exit {p.returncode}, expected {expect}; stderr: {p.stderr.strip()}")
    return p.returncode, p.stdout, p.stderr


def check_refused(args, want, d, before, keep):
    """finger_sim refuses `args` in folder d: exit 2, one line on stderr
    containing `want`, nothing on stdout, no new file in d (listed in
    `before`) and the earlier trace `keep` untouched."""
    rc, out, err = run(args, cwd=d)
    one_line = err.count("\n") == 1 and err.startswith("finger_sim: ")
    check(rc == 2 and one_line and want in err,
          f"{args}: exit 2 with one line containing {want!r} (rc {rc}: {err!r})")
    check(out == "", f"{args}: nothing on stdout (got {out[:60]!r})")
    check(sorted(os.listdir(d)) == before, f"{args}: no file appeared ({sorted(os.listdir(d))})")
    check(open(keep).read() == "earlier result\n", f"{args}: the earlier trace is untouched")


def fresh_dir(name):
    d = os.path.join(WORK, name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def read_trace(path):
    with open(path, encoding="ascii") as f:
        lines = f.read().split("\n")
    assert lines[-1] == "", "the trace must end with a newline"
    header = lines[0]
    rows = [[float(v) for v in ln.split(",")] for ln in lines[1:-1]]
    cols = {name: [r[i] for r in rows] for i, name in enumerate(header.split(","))}
    return header, rows, cols, lines[1:-1]


def max_errors_deg(cols, t_from=-1.0):
    out = []
    for j in (1, 2, 3):
        e = [abs(r - a) / RAD for t, r, a in zip(cols["t"], cols[f"theta_ref_{j}"], cols[f"theta_{j}"])
             if t >= t_from]
        out.append(max(e))
    return out


def trace_of(args, name):
    d = fresh_dir(name)
    rc, out, err = run(list(args) + ["--out", "trace.csv", "--quiet"], cwd=d, expect=0)
    if rc != 0:
        return None
    return read_trace(os.path.join(d, "trace.csv"))


def gravity_torque(th, g=(0.0, -9.81), scale=1.0):
    """G = dV/dth of spec 3, V = -sum M_i g . p_ci, written out independently."""
    angles = [th[0], th[0] + th[1], th[0] + th[1] + th[2]]
    G = [0.0, 0.0, 0.0]
    for i in range(3):  # centre of mass of link i
        for l in range(i + 1):  # the segment along link l that reaches it
            length = COM[l] if l == i else LENGTH[l]
            # d/dth_j of length (cos a_l, sin a_l) for j <= l: length (-sin a_l, cos a_l)
            dot = g[0] * -math.sin(angles[l]) + g[1] * math.cos(angles[l])
            for j in range(l + 1):
                G[j] -= scale * MASS[i] * length * dot
    return G


def mass_matrix(th):
    """M = sum_i m_i Jv_i^T Jv_i + I_i Jw_i^T Jw_i of the centres of mass
    (spec 3), from the point Jacobians written out independently."""
    angles = [th[0], th[0] + th[1], th[0] + th[1] + th[2]]
    M = [[0.0] * 3 for _ in range(3)]
    for i in range(3):
        J = [[0.0, 0.0] for _ in range(3)]  # column j: d p_ci / d th_j
        for l in range(i + 1):
            length = COM[l] if l == i else LENGTH[l]
            for j in range(l + 1):
                J[j][0] -= length * math.sin(angles[l])
                J[j][1] += length * math.cos(angles[l])
        for a in range(i + 1):
            for b in range(i + 1):
                M[a][b] += MASS[i] * (J[a][0] * J[b][0] + J[a][1] * J[b][1]) + INERTIA[i]
    return M


def significant_digits(s):
    """Number of significant digits of a decimal literal ("0.00120" -> 2)."""
    mant = s.lower().split("e")[0].lstrip("+-").replace(".", "")
    return len(mant.strip("0"))



def run_exe(exe, args, cwd=None, env=None, timeout=300):
    """Runs another program (finger_sweep, a copy of finger_sim); returns (rc, stdout, stderr)."""
    p = subprocess.run([exe] + list(args), cwd=cwd or WORK, capture_output=True, text=True, timeout=timeout,
                       env=env)
    return p.returncode, p.stdout, p.stderr


def trace_columns_from_help():
    """The trace's columns as --help lists them ("theta_ref_1..3" is three columns)."""
    _, out, _ = run(["--help"], expect=0)
    text = " ".join(out.split())
    m = re.search(r"Columns: (.*?) \(SI:", text)
    if not check(m is not None, "--help lists the trace columns ('Columns: ... (SI:')"):
        return []
    cols = []
    for name in m.group(1).split(", "):
        r = re.fullmatch(r"(.*)_1\.\.3", name.strip())
        cols += [f"{r.group(1)}_{j}" for j in (1, 2, 3)] if r else [name.strip()]
    return cols


def load_table1(source_dir):
    """Table 1 (spec 2) as the library's Params defaults declare it."""
    global MASS, LENGTH, COM, INERTIA
    with open(os.path.join(source_dir, "include", "fingersmc", "params.hpp"), encoding="utf-8") as f:
        text = f.read()

    def field(name):
        m = re.search(name + r"\s*=\s*JointVector<Scalar>\(\s*Scalar\(([^)]*)\),\s*Scalar\(([^)]*)\),\s*Scalar\(([^)]*)\)\)",
                      text)
        assert m, f"params.hpp declares {name}"
        return tuple(float(v) for v in m.groups())

    MASS, INERTIA, LENGTH, COM = field("mass_kg"), field("inertia_kgm2"), field("length_m"), field("com_m")


def main(groups):
    """Runs the group named by --group; exit 1 when a check failed."""
    global EXE, SWEEP, WORK, SOURCE
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--group", required=True, choices=sorted(groups))
    ap.add_argument("--source-dir", default=os.path.join(os.path.dirname(__file__), "..", ".."))
    ap.add_argument("--sweep", default=None)
    ap.add_argument("--plot", default=None)
    ap.add_argument("--controllers", default="smc")
    a = ap.parse_args()
    EXE = os.path.abspath(a.exe)
    SWEEP = os.path.abspath(a.sweep) if a.sweep else None
    SOURCE = os.path.abspath(a.source_dir)
    WORK = os.path.abspath(os.path.join(a.workdir, a.group))
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    load_table1(SOURCE)
    groups[a.group](a)
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        return 1
    print("all checks passed")
    return 0
