#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""End-to-end tests of finger_sim through its real command line (issue 4).

    test_cli.py --exe FINGER_SIM --workdir DIR --group GROUP [--plot SCRIPT]
                [--controllers smc,ctc,...]

Groups (one ctest test each): defaults, help, effects, gains, config, errors,
plots. Each check states its tolerance and why. Python standard library
only, except the plots group (matplotlib via the plot script).
"""

import argparse
import math
import os
import shutil
import signal
import subprocess
import sys
import time

HEADER = (
    "t,theta_ref_1,theta_ref_2,theta_ref_3,theta_1,theta_2,theta_3,omega_1,omega_2,omega_3,"
    "sigma_1,sigma_2,sigma_3,u_1,u_2,u_3,u_eq_hat_1,u_eq_hat_2,u_eq_hat_3,F_flex_1,F_flex_2,"
    "F_flex_3,F_ext_1,F_ext_2,F_ext_3,tip_x,tip_y,tau_fault_2"
)
COLUMNS = HEADER.split(",")
RAD = math.pi / 180.0
PAPER_MAX_DEG = (0.1, 0.8, 0.8)  # paper section 4, with the fault
# spec 2, Table 1
MASS = (0.0090, 0.0032, 0.0010)
LENGTH = (0.038, 0.021, 0.016)
COM = (0.0165, 0.0091, 0.0068)
INERTIA = (1.1291e-6, 1.3303e-7, 2.3656e-8)

EXE = None
WORK = None
FAILURES = []


def check(cond, what):
    if not cond:
        FAILURES.append(what)
        print("FAIL: " + what)
    return cond


def run(args, cwd=None, expect=None):
    """Runs finger_sim; returns (rc, stdout, stderr)."""
    p = subprocess.run([EXE] + list(args), cwd=cwd or WORK, capture_output=True, text=True, timeout=300)
    if expect is not None and p.returncode != expect:
        check(False, f"finger_sim {' '.join(args)}: exit {p.returncode}, expected {expect}; stderr: {p.stderr.strip()}")
    return p.returncode, p.stdout, p.stderr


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


# ---------------------------------------------------------------- groups

def group_defaults():
    d = fresh_dir("defaults")
    rc, out, err = run([], cwd=d, expect=0)
    path = os.path.join(d, "finger_sim.csv")
    if not check(os.path.isfile(path), "no arguments: finger_sim.csv written in the working folder"):
        return
    header, rows, cols, lines = read_trace(path)
    check(header == HEADER, f"header exactly as issue 4 says (got {header})")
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
        x = LENGTH[0] * math.cos(a1) + LENGTH[1] * math.cos(a12) + LENGTH[2] * math.cos(a123)
        y = LENGTH[0] * math.sin(a1) + LENGTH[1] * math.sin(a12) + LENGTH[2] * math.sin(a123)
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
    G = gravity_torque([cols[f"theta_{j}"][0] for j in (1, 2, 3)])
    # 1e-12 relative: two orders of summation of the same few terms.
    check(all(abs(cols[f"u_eq_hat_{j + 1}"][0] - G[j]) <= 1e-12 * abs(G[j]) for j in range(3)),
          f"u_eq_hat(0) = G(theta(0)) of spec 3 (got {[cols[f'u_eq_hat_{j}'][0] for j in (1, 2, 3)]}, want {G})")
    # Tendons pull only (spec 4).
    check(all(cols[c][k] >= 0.0 for c in COLUMNS if c.startswith("F_") for k in range(len(rows))),
          "every tendon force >= 0")
    # Shortest round trip (std::to_chars): each field parses back to its
    # double, and one significant digit fewer would not (not %.17g).
    not_shortest = []
    for ln in lines[::37]:
        for s in ln.split(","):
            v = float(s)
            n = significant_digits(s)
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
    shutil.copy2(EXE, exe)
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


def group_help():
    rc, out, err = run(["--help"], expect=0)
    flags = ["--reference", "--out", "--duration", "--dt", "--lambda", "--gamma", "--filter-tau", "--fault-mu",
             "--fault-time", "--no-fault", "--friction", "--init-ueq", "--model-scale", "--gravity", "--controller",
             "--integrator", "--rtol", "--atol", "--erk-steps", "--boundary-layer", "--ctc-kp", "--ctc-kd", "--pid-kp", "--pid-ki",
             "--pid-kd", "--pid-integral-limit", "--pid-no-gravity-ff",
             "--config", "--fit-order", "--quiet", "--version", "--help"]
    for f in flags:
        check(f in out, f"--help lists {f}")
    # Every flag with a value states its default.
    for f in flags[:-3]:
        if f in ("--no-fault", "--quiet", "--config", "--pid-no-gravity-ff"):
            continue
        text = out[out.index(f):]
        nxt = min([text.find("\n  --", 1)] + [len(text)])
        check("Default" in text[:nxt], f"--help gives the default of {f}")
    for word in ("EXIT STATUS", "CONFIG FILE", "t_k = k dt"):
        check(word in out, f"--help explains '{word}'")
    rc, out, err = run(["--version"], expect=0)
    check(out.startswith("finger_sim ") and out.strip() != "finger_sim", f"--version prints a version (got {out!r})")


def group_effects(controllers):
    base = trace_of([], "eff_base")
    if base is None:
        return
    _, _, b, _ = base
    e_base = max_errors_deg(b)

    # --out writes there, and nowhere else.
    d = fresh_dir("eff_out")
    os.makedirs(os.path.join(d, "sub"))
    run(["--out", "sub/x.csv", "--quiet"], cwd=d, expect=0)
    check(os.listdir(d) == ["sub"] and os.listdir(os.path.join(d, "sub")) == ["x.csv"],
          f"--out sub/x.csv writes only that file (got {os.listdir(d)}, {os.listdir(os.path.join(d, 'sub'))})")

    # --duration and --dt change the rows (N = ceil(duration / dt - 1e-9)).
    tr = trace_of(["--duration", "0.5"], "eff_duration")
    if tr:
        check(len(tr[1]) == 501 and tr[2]["t"][-1] == 0.5, f"--duration 0.5: 501 rows to t = 0.5 (got {len(tr[1])})")
    tr = trace_of(["--dt", "0.002"], "eff_dt")
    if tr:
        check(len(tr[1]) == 481 and all(t == k * 0.002 for k, t in enumerate(tr[2]["t"])),
              f"--dt 0.002: 481 rows at t = k 0.002 (got {len(tr[1])})")

    # --no-fault: no fault torque, lower PIP error (0.083 against 0.188 deg).
    tr = trace_of(["--no-fault"], "eff_nofault")
    if tr:
        c = tr[2]
        check(all(v == 0.0 for v in c["tau_fault_2"]), "--no-fault: tau_fault_2 is 0 throughout")
        e = max_errors_deg(c)
        check(e[1] < 0.6 * e_base[1], f"--no-fault lowers the PIP error ({e[1]:.4f} against {e_base[1]:.4f} deg)")
    # --fault-mu 2e-3: spec 7 says PIP about 0.77 deg (0.02: its two digits and integrator noise).
    tr = trace_of(["--fault-mu", "2e-3"], "eff_mu")
    if tr:
        e = max_errors_deg(tr[2])
        check(abs(e[1] - 0.77) < 0.02, f"--fault-mu 2e-3: PIP max error {e[1]:.4f} deg is about 0.77 (spec 7)")
        check(max(abs(v) for v in tr[2]["tau_fault_2"]) > 5e-4, "--fault-mu 2e-3: the fault torque exceeds 5e-4")
    # --fault-time 0.3: the torque starts at 0.3 s, not before.
    tr = trace_of(["--fault-time", "0.3"], "eff_ft")
    if tr:
        c = tr[2]
        first = next(t for t, v in zip(c["t"], c["tau_fault_2"]) if v != 0.0)
        check(0.3 <= first < 0.31, f"--fault-time 0.3: first fault torque at {first} s")
    # --friction tanh: no stick events, the same maxima to 0.01 deg (a
    # regularized Coulomb law with a 0.01 rad/s scale).
    d = fresh_dir("eff_tanh")
    rc, out, _ = run(["--friction", "tanh"], cwd=d, expect=0)
    check("0 root events" in out, "--friction tanh: no root events in the summary")
    c = read_trace(os.path.join(d, "finger_sim.csv"))[2]
    e = max_errors_deg(c)
    check(all(abs(a - b) < 0.01 for a, b in zip(e, e_base)), f"--friction tanh maxima {e} near exact {e_base}")
    check(c["tau_fault_2"] != b["tau_fault_2"], "--friction tanh changes the fault torque")

    # --lambda L1,L2,L3: after the data (t > 0.96 s) the reference holds
    # (th_r' = 0, spec 6), so sigma = lambda e - omega exactly (1e-9 rel: a
    # sum of two rounded products).
    tr = trace_of(["--lambda", "30,40,60", "--duration", "1.1"], "eff_lambda")
    if tr:
        c = tr[2]
        lam = (30.0, 40.0, 60.0)
        worst = 0.0
        for k, t in enumerate(c["t"]):
            if t <= 0.961:
                continue
            for j in range(3):
                want = lam[j] * (c[f"theta_ref_{j + 1}"][k] - c[f"theta_{j + 1}"][k]) - c[f"omega_{j + 1}"][k]
                got = c[f"sigma_{j + 1}"][k]
                worst = max(worst, abs(got - want) / max(1e-12, abs(want)))
        check(worst < 1e-9, f"--lambda 30,40,60: sigma = lambda e + e' (worst relative {worst:.3g})")
    # --gamma 2x: at k = 0 the state and u_eq_hat are the same, so
    # u_0 - u_eq_hat_0 = M Gamma sigma_0 doubles (1e-12 rel).
    tr = trace_of(["--gamma", "400,800,1200"], "eff_gamma")
    if tr:
        c = tr[2]
        ratios = [(c[f"u_{j}"][0] - c[f"u_eq_hat_{j}"][0]) / (b[f"u_{j}"][0] - b[f"u_eq_hat_{j}"][0]) for j in (1, 2, 3)]
        check(all(abs(r - 2.0) < 1e-12 for r in ratios), f"--gamma doubled: M Gamma sigma at k=0 doubles ({ratios})")
    # --filter-tau T: u_eq_hat_k = p u_eq_hat_{k-1} + (1-p) u_{k-1}, p = exp(-dt/T) (spec 5; 1e-12 abs on mN m).
    tr = trace_of(["--filter-tau", "0.005"], "eff_tau")
    if tr:
        c = tr[2]
        p = math.exp(-0.001 / 0.005)
        worst = 0.0
        for k in range(1, 200):
            for j in (1, 2, 3):
                want = p * c[f"u_eq_hat_{j}"][k - 1] + (1 - p) * c[f"u_{j}"][k - 1]
                worst = max(worst, abs(want - c[f"u_eq_hat_{j}"][k]))
        check(worst < 1e-12, f"--filter-tau 0.005: the filter recursion of spec 5 holds (worst {worst:.3g} N m)")
    # --init-ueq zero: cold start, u_eq_hat(0) = 0.
    tr = trace_of(["--init-ueq", "zero"], "eff_init")
    if tr:
        check(all(tr[2][f"u_eq_hat_{j}"][0] == 0.0 for j in (1, 2, 3)), "--init-ueq zero: u_eq_hat(0) = 0")
    # --model-scale 0.8: G and M of the controller scale by 0.8 at k = 0.
    tr = trace_of(["--model-scale", "0.8"], "eff_scale")
    if tr:
        c = tr[2]
        ok = all(abs(c[f"u_{j}"][0] - 0.8 * b[f"u_{j}"][0]) <= 1e-12 * abs(b[f"u_{j}"][0]) for j in (1, 2, 3))
        check(ok, "--model-scale 0.8: u_0 is 0.8 times the default's (G and M scale with the masses)")
        check(max_errors_deg(c) != e_base, "--model-scale 0.8 changes the tracking")
    # --gravity: the gravity start follows it (spec 3 G with that g; 1e-12 rel).
    tr = trace_of(["--gravity", "9.81,0"], "eff_gravity")
    if tr:
        c = tr[2]
        G = gravity_torque([c[f"theta_{j}"][0] for j in (1, 2, 3)], g=(9.81, 0.0))
        check(all(abs(c[f"u_eq_hat_{j + 1}"][0] - G[j]) <= 1e-12 * abs(G[j]) for j in range(3)),
              "--gravity 9.81,0: u_eq_hat(0) = G(theta(0)) with that gravity")
    # --integrator erk agrees with cvode (1e-6 rad: both at rtol 1e-8 on ~2 rad).
    d = fresh_dir("eff_erk")
    rc, out, _ = run(["--integrator", "erk"], cwd=d, expect=0)
    c = read_trace(os.path.join(d, "finger_sim.csv"))[2]
    worst = max(abs(c[f"theta_{j}"][k] - b[f"theta_{j}"][k]) for j in (1, 2, 3) for k in range(len(c["t"])))
    check(worst < 1e-6, f"--integrator erk: angles agree with cvode (worst {worst:.3g} rad)")
    check("erk plant" in out, "--integrator erk: the summary names it")
    # --erk-steps 8: fixed steps, 8 per sample (a few more where the fault's
    # onset and the 2 stick/slip events cut a sample), angles as cvode's
    # (1e-6 rad, as above; the plant test checks 1e-9 against a tight run).
    d = fresh_dir("eff_erk_fixed")
    rc, out, _ = run(["--integrator", "erk", "--erk-steps", "8"], cwd=d, expect=0)
    if rc == 0:
        c = read_trace(os.path.join(d, "finger_sim.csv"))[2]
        worst = max(abs(c[f"theta_{j}"][k] - b[f"theta_{j}"][k]) for j in (1, 2, 3) for k in range(len(c["t"])))
        check(worst < 1e-6, f"--erk-steps 8: angles agree with cvode (worst {worst:.3g} rad)")
        n = int(next(ln for ln in out.splitlines() if ln.startswith("solver:")).split()[1])
        check(8 * 960 <= n <= 8 * 960 + 40, f"--erk-steps 8: 8 steps per sample ({n} steps for 960 samples)")
        check("8 fixed steps per sample" in out, "--erk-steps 8: the summary says so")
    # --rtol / --atol reach the integrator: looser tolerance, fewer steps.
    def steps(args):
        _, out, _ = run(list(args) + ["--out", os.path.join(fresh_dir("eff_tol"), "t.csv")], expect=0)
        return int(next(ln for ln in out.splitlines() if ln.startswith("solver:")).split()[1])
    s0, s1, s2 = steps([]), steps(["--rtol", "1e-5"]), steps(["--atol", "1e-6", "--rtol", "1e-5"])
    check(s1 < s0, f"--rtol 1e-5 takes fewer steps than the default ({s1} against {s0})")
    check(s2 <= s1, f"--atol 1e-6 takes no more steps than 1e-10 ({s2} against {s1})")
    # --reference and --fit-order: a quadratic in degrees, fitted at order 2,
    # is reproduced at the sample times (1e-9 rad: QR on 13 points).
    d = fresh_dir("eff_ref")
    ts = [0.08 * k for k in range(13)]
    quad = lambda t, j: 10.0 * j + 20.0 * t + 30.0 * t * t
    with open(os.path.join(d, "quad.csv"), "w") as f:
        f.write("t_s,mcp_deg,pip_deg,dip_deg\n")
        for t in ts:
            f.write(f"{t!r},{quad(t, 1)!r},{quad(t, 2)!r},{quad(t, 3)!r}\n")
    rc, _, _ = run(["--reference", "quad.csv", "--fit-order", "2", "--quiet"], cwd=d, expect=0)
    if rc == 0:
        c = read_trace(os.path.join(d, "finger_sim.csv"))[2]
        worst = 0.0
        for k, t in enumerate(c["t"]):
            if k % 80 == 0:
                for j in (1, 2, 3):
                    worst = max(worst, abs(c[f"theta_ref_{j}"][k] - quad(t, j) * RAD))
        check(worst < 1e-9, f"--reference quad.csv --fit-order 2: theta_ref is the quadratic (worst {worst:.3g} rad)")
    # --quiet: nothing on stdout.
    d = fresh_dir("eff_quiet")
    rc, out, err = run(["--quiet"], cwd=d, expect=0)
    check(out == "" and err == "", f"--quiet prints nothing (got {out[:80]!r})")
    # --controller: every kind the build has runs; the others exit 2 naming the flag.
    for kind in ("smc", "smc-model", "ctc", "pid"):
        d = fresh_dir("eff_ctrl_" + kind)
        rc, out, err = run(["--controller", kind, "--quiet"], cwd=d)
        if kind in controllers:
            check(rc == 0 and os.path.isfile(os.path.join(d, "finger_sim.csv")), f"--controller {kind} runs (rc {rc}: {err.strip()})")
            if rc == 0:
                e = max_errors_deg(read_trace(os.path.join(d, "finger_sim.csv"))[2])
                check(all(x < 5.0 for x in e), f"--controller {kind}: tracks within 5 deg ({e})")
        else:
            check(rc == 2 and err.startswith("finger_sim: --controller:"),
                  f"--controller {kind} (not in this build): exit 2 naming the flag (rc {rc}: {err.strip()})")


def group_baseline_gains(controllers):
    """The baselines' gain flags reach their controllers (--boundary-layer,
    --ctc-*, --pid-*): each law checked on the trace where its terms are known."""
    def tail_rows(c):
        # After the data (t > 0.96 s) the reference holds: th_r' = th_r'' = 0.
        return [k for k, t in enumerate(c["t"]) if t > 0.961]

    if "smc-model" in controllers:
        # k = 0: same state and u_eq in both runs, |sigma_0| = (0.027, 1.06,
        # 0.28) rad/s beyond both layers, so u - u_eq = M Gamma Phi sign(sigma)
        # doubles with Phi (1e-12 rel: one product with M).
        t1 = trace_of(["--controller", "smc-model", "--boundary-layer", "0.005"], "eff_layer1")
        t2 = trace_of(["--controller", "smc-model", "--boundary-layer", "0.01,0.01,0.01"], "eff_layer2")
        if t1 and t2:
            a, b2 = t1[2], t2[2]
            ratios = [(b2[f"u_{j}"][0] - b2[f"u_eq_hat_{j}"][0]) / (a[f"u_{j}"][0] - a[f"u_eq_hat_{j}"][0])
                      for j in (1, 2, 3)]
            check(all(abs(r - 2.0) < 1e-12 for r in ratios),
                  f"--boundary-layer doubled: the saturated reaching torque at k=0 doubles ({ratios})")
    if "ctc" in controllers:
        # u - u_eq_hat = M(th) (Kp e + Kd e') (the trace's sigma is spec 5's
        # for every controller); with th_r' = 0, e' = -omega. 1e-9 relative to
        # the largest component: M here and in the library round differently.
        kp, kd = (4000.0, 9000.0, 16000.0), (130.0, 190.0, 260.0)
        tr = trace_of(["--controller", "ctc", "--ctc-kp", "4000,9000,16000", "--ctc-kd", "130,190,260",
                       "--duration", "1.1"], "eff_ctc")
        if tr:
            c = tr[2]
            worst = 0.0
            for k in tail_rows(c):
                M = mass_matrix([c[f"theta_{j}"][k] for j in (1, 2, 3)])
                pd = [kp[j] * (c[f"theta_ref_{j + 1}"][k] - c[f"theta_{j + 1}"][k]) - kd[j] * c[f"omega_{j + 1}"][k]
                      for j in range(3)]
                want = [sum(M[a][b] * pd[b] for b in range(3)) for a in range(3)]
                got = [c[f"u_{j + 1}"][k] - c[f"u_eq_hat_{j + 1}"][k] for j in range(3)]
                scale = max(abs(w) for w in want)
                worst = max([worst] + [abs(g - w) / scale for g, w in zip(got, want)])
            check(worst < 1e-9, f"--ctc-kp/--ctc-kd: u - u_eq = M (Kp e + Kd e') (worst relative {worst:.3g})")
    if "pid" in controllers:
        # u_k - u_eq_hat_k = Kp e_k + Kd e'_k + I_k, I_k = I_{k-1} + Ki dt e_k inside
        # the clamp: with th_r' = 0 the integral recovered from the trace
        # must follow that recursion (1e-14 N m: a few ulp of the 1e-3 N m
        # torques), and u_eq_hat (the feed-forward) is 0 without gravity ff.
        kp, ki, kd = (0.1, 0.015, 0.004), (5.0, 0.5, 0.2), (2e-3, 2e-4, 3e-5)
        tr = trace_of(["--controller", "pid", "--pid-kp", "0.1,0.015,0.004", "--pid-ki", "5,0.5,0.2",
                       "--pid-kd", "2e-3,2e-4,3e-5", "--pid-no-gravity-ff", "--duration", "1.1"], "eff_pid")
        if tr:
            c = tr[2]
            check(all(v == 0.0 for j in (1, 2, 3) for v in c[f"u_eq_hat_{j}"]),
                  "--pid-no-gravity-ff: the feed-forward u_eq_hat is 0 throughout")
            rows = tail_rows(c)
            worst = 0.0
            for k0, k1 in zip(rows, rows[1:]):
                for j in range(3):
                    def integral(k):
                        e = c[f"theta_ref_{j + 1}"][k] - c[f"theta_{j + 1}"][k]
                        fb = c[f"u_{j + 1}"][k] - c[f"u_eq_hat_{j + 1}"][k]
                        return fb - kp[j] * e + kd[j] * c[f"omega_{j + 1}"][k]
                    e1 = c[f"theta_ref_{j + 1}"][k1] - c[f"theta_{j + 1}"][k1]
                    worst = max(worst, abs(integral(k1) - integral(k0) - ki[j] * 0.001 * e1))
            check(worst < 1e-14, f"--pid-kp/-ki/-kd: the PID law and its integral hold (worst {worst:.3g} N m)")
        # --pid-integral-limit: the integral recovered as above never exceeds
        # the clamp (1e-9 rel: its recovery subtracts rounded products), and
        # sits at it for part of the tail (the start transient winds it up).
        lim = 2e-5
        tr = trace_of(["--controller", "pid", "--pid-kp", "0.1,0.015,0.004", "--pid-kd", "2e-3,2e-4,3e-5",
                       "--pid-integral-limit", str(lim), "--duration", "1.1"], "eff_pid_lim")
        if tr:
            c = tr[2]
            peak = 0.0
            for k in tail_rows(c):
                for j in range(3):
                    e = c[f"theta_ref_{j + 1}"][k] - c[f"theta_{j + 1}"][k]
                    fb = c[f"u_{j + 1}"][k] - c[f"u_eq_hat_{j + 1}"][k]
                    peak = max(peak, abs(fb - kp[j] * e + kd[j] * c[f"omega_{j + 1}"][k]))
            check(lim * (1 - 1e-6) <= peak <= lim * (1 + 1e-9),
                  f"--pid-integral-limit {lim}: |I_k| reaches and never exceeds the limit (peak {peak!r})")


def group_config():
    d = fresh_dir("config")
    args = ["--fault-mu", "1e-3", "--lambda", "40,50,60", "--duration", "0.7", "--gravity", "0,-5"]
    run(args + ["--out", "flags.csv", "--quiet"], cwd=d, expect=0)
    with open(os.path.join(d, "run.toml"), "w") as f:
        f.write("# the same run as flags\n"
                "fault_mu = 1e-3          # underscores are accepted\n"
                "lambda = [40, 50, 60]\n"
                "duration = 0.7\n"
                "gravity = \"0,-5\"\n"
                "out = \"from_config.csv\"\n"
                "quiet = true\n")
    run(["--config", "run.toml"], cwd=d, expect=0)
    a = open(os.path.join(d, "flags.csv"), "rb").read()
    b_path = os.path.join(d, "from_config.csv")
    if check(os.path.isfile(b_path), "--config: out = relative to the config file's folder"):
        check(a == open(b_path, "rb").read(), "--config run.toml gives the byte-identical trace of the same flags")
    # Relative paths are relative to the config file, not the working folder.
    sub = os.path.join(d, "cfgdir")
    os.makedirs(sub)
    shutil.copy(os.path.join(d, "run.toml"), os.path.join(sub, "run.toml"))
    run(["--config", os.path.join("cfgdir", "run.toml")], cwd=d, expect=0)
    check(os.path.isfile(os.path.join(sub, "from_config.csv")), "--config cfgdir/run.toml writes cfgdir/from_config.csv")
    # The command line overrides the file.
    run(["--config", "run.toml", "--duration", "0.3", "--out", "override.csv"], cwd=d, expect=0)
    n = len(open(os.path.join(d, "override.csv")).read().splitlines()) - 1
    check(n == 301, f"--duration on the command line overrides the file's (got {n} rows)")
    # --fault-mu on the command line undoes no-fault in the file.
    with open(os.path.join(d, "nofault.toml"), "w") as f:
        f.write("no-fault = true\nquiet = true\n")
    run(["--config", "nofault.toml", "--out", "nf.csv"], cwd=d, expect=0)
    run(["--config", "nofault.toml", "--fault-mu", "1e-3", "--out", "nf_mu.csv"], cwd=d, expect=0)
    nf = read_trace(os.path.join(d, "nf.csv"))[2]["tau_fault_2"]
    mu = read_trace(os.path.join(d, "nf_mu.csv"))[2]["tau_fault_2"]
    check(all(v == 0 for v in nf) and any(v != 0 for v in mu), "no-fault in the file; --fault-mu on the command line wins")
    # The baselines' gains from a file equal the same flags (byte-identical traces).
    pid_args = ["--controller", "pid", "--pid-kp", "0.1,0.015,0.004", "--pid-no-gravity-ff", "--duration", "0.3"]
    run(pid_args + ["--out", "pid_flags.csv", "--quiet"], cwd=d, expect=0)
    with open(os.path.join(d, "pid.toml"), "w") as f:
        f.write("controller = pid\npid_kp = [0.1, 0.015, 0.004]\npid-no-gravity-ff = true\nduration = 0.3\n"
                "out = pid_file.csv\nquiet = true\n")
    run(["--config", "pid.toml"], cwd=d, expect=0)
    if check(os.path.isfile(os.path.join(d, "pid_file.csv")), "--config pid.toml writes its trace"):
        check(open(os.path.join(d, "pid_flags.csv"), "rb").read() == open(os.path.join(d, "pid_file.csv"), "rb").read(),
              "--config with pid gains gives the byte-identical trace of the same flags")
    # Errors name file:line and key.
    cases = [
        ("ctc-kp = 100\n", "bad.toml:1: field 'ctc-kp': does not apply to --controller smc"),
        ("dt = -1\n", "bad.toml:1: field 'dt': must be positive"),
        ("# c\n\nbogus = 1\n", "bad.toml:3: field 'bogus': unknown key"),
        ("dt = 0.001\ndt = 0.002\n", "bad.toml:2: field 'dt': given twice"),
        ("[section]\n", "bad.toml:1: sections are not supported"),
        ("just words\n", "bad.toml:1: expected 'key = value'"),
        ("lambda = [1, 2\n", "bad.toml:1: field 'lambda': missing closing ']'"),
        ("dt =\n", "bad.toml:1: field 'dt': missing value"),
        ("config = other.toml\n", "bad.toml:1: field 'config': a config file cannot include another one"),
        ("no-fault = maybe\n", "bad.toml:1: field 'no-fault': expected true or false"),
        ("no-fault = true\nfault-mu = 1e-3\n", "bad.toml:1: field 'no-fault': conflicts with fault-mu"),
        ("dt = 1\x00\n", "bad.toml:1: binary data"),
    ]
    for text, want in cases:
        with open(os.path.join(d, "bad.toml"), "w") as f:
            f.write(text)
        before = sorted(os.listdir(d))
        rc, out, err = run(["--config", "bad.toml"], cwd=d)
        check(rc == 2 and err == f"finger_sim: {err[12:]}" and err.count("\n") == 1 and want in err,
              f"config {text!r}: exit 2 with one line containing {want!r} (rc {rc}: {err!r})")
        check(sorted(os.listdir(d)) == before, f"config {text!r}: no file written")


def group_errors():
    d = fresh_dir("errors")
    # An earlier trace that a failed run must not touch.
    keep = os.path.join(d, "finger_sim.csv")
    with open(keep, "w") as f:
        f.write("earlier result\n")
    os.makedirs(os.path.join(d, "adir"))
    with open(os.path.join(d, "empty.csv"), "w"):
        pass
    with open(os.path.join(d, "header_only.csv"), "w") as f:
        f.write("t_s,mcp_deg,pip_deg,dip_deg\n")
    with open(os.path.join(d, "garbage.csv"), "wb") as f:
        f.write(bytes(range(256)) * 8)
    with open(os.path.join(d, "backwards.csv"), "w") as f:
        f.write("t_s,mcp_deg,pip_deg,dip_deg\n" + "".join(f"{0.9 - 0.08 * k},1,2,3\n" for k in range(10)))
    # (arguments, text the one line must contain)
    bad = [
        (["--dt", "-1"], "--dt: must be positive (got -1)"),
        (["--dt", "0"], "--dt: must be positive"),
        (["--dt", "nan"], "--dt: must be a finite number"),
        (["--dt", "inf"], "--dt: must be a finite number"),
        (["--dt", "1ms"], "--dt: expected a number"),
        (["--dt"], "--dt: missing value"),
        (["--dt", "0.001", "--dt", "0.002"], "--dt: given more than once"),
        (["--dt", "1e-10"], "--dt:"),  # absurd size: refused with the estimate
        (["--dt", "5"], "--dt: 5 s is longer than the duration"),
        (["--duration", "-0.5"], "--duration: must be positive"),
        (["--duration", "1e9"], "samples"),
        (["--lambda", "1,2"], "--lambda: expected 1 or 3"),
        (["--lambda", "50,-1,50"], "--lambda: value 2 must be positive"),
        (["--gamma", "x"], "--gamma: expected a number"),
        (["--filter-tau", "-1"], "--filter-tau: must not be negative"),
        (["--fault-mu", "-1e-3"], "--fault-mu: must not be negative"),
        (["--fault-time", "nan"], "--fault-time: must be a finite number"),
        (["--no-fault", "--no-fault"], "--no-fault: given more than once"),
        (["--no-fault", "--fault-mu", "1e-3"], "--no-fault: conflicts with --fault-mu"),
        (["--friction", "coulomb"], "--friction: expected one of exact, tanh"),
        (["--init-ueq", "cold"], "--init-ueq: expected one of gravity, zero"),
        (["--model-scale", "0"], "--model-scale: must be positive"),
        (["--gravity", "1,2,3"], "--gravity: expected 2"),
        (["--controller", "lqr"], "--controller: expected one of smc, smc-model, ctc, pid"),
        (["--integrator", "rk4"], "--integrator: expected one of cvode, erk"),
        (["--rtol", "0"], "--rtol: must be positive"),
        (["--rtol", "1e-300"], "--rtol:"),
        (["--atol", "-1"], "--atol: must be positive"),
        (["--fit-order", "11"], "--fit-order: must be between 0 and 10"),
        (["--fit-order", "two"], "--fit-order: expected a whole number"),
        (["--erk-steps", "8"], "--erk-steps: does not apply to --integrator cvode (only to erk)"),
        (["--integrator", "erk", "--erk-steps", "-1"], "--erk-steps: must be between 0 and 100000"),
        (["--integrator", "erk", "--erk-steps", "2.5"], "--erk-steps: expected a whole number"),
        (["--bogus"], "not expected: --bogus"),
        (["stray"], "not expected: stray"),
        (["--reference", "missing.csv"], "missing.csv"),
        (["--reference", "adir"], "adir"),
        (["--reference", "empty.csv"], "empty.csv"),
        (["--reference", "header_only.csv"], "header_only.csv"),
        (["--reference", "garbage.csv"], "garbage.csv"),
        (["--reference", "backwards.csv"], "backwards.csv:3"),
        (["--fit-order", "10", "--reference", "header_only.csv"], "header_only.csv"),
        (["--out", "adir"], "--out: 'adir' is a directory"),
        (["--out", "nofolder/x.csv"], "--out: folder 'nofolder' does not exist"),
        (["--out", ""], "--out: expected a file name"),
        (["--out", "/dev/null"], "--out: '/dev/null' exists and is not a regular file"),
        (["--config", "missing.toml"], "--config: cannot read 'missing.toml'"),
        (["--config", "adir"], "--config: 'adir' is a directory"),
        (["--config", "a.toml", "--config", "b.toml"], "--config: given more than once"),
        (["--reference", ""], "--reference: expected a file name"),
        (["--dt=", "--out", "x.csv"], "--dt: missing value after '='"),
        (["--no-fault=false"], "--no-fault: takes no value"),
        (["--controller", "pid", "--gamma", "100"], "--gamma: does not apply to --controller pid"),
        (["--controller", "ctc", "--filter-tau", "0.002"], "--filter-tau: does not apply to --controller ctc"),
        (["--controller", "smc-model", "--init-ueq", "zero"], "--init-ueq: does not apply to --controller smc-model"),
        (["--ctc-kp", "1000"], "--ctc-kp: does not apply to --controller smc (only to ctc)"),
        (["--controller", "pid", "--boundary-layer", "1"], "--boundary-layer: does not apply to --controller pid"),
        (["--controller", "ctc", "--pid-no-gravity-ff"], "--pid-no-gravity-ff: does not apply to --controller ctc"),
        (["--controller", "smc-model", "--boundary-layer", "0"], "--boundary-layer: value 1 must be positive"),
        (["--controller", "ctc", "--ctc-kd", "1,2"], "--ctc-kd: expected 1 or 3"),
        (["--controller", "pid", "--pid-ki", "1,-1,2"], "--pid-ki: value 2 must not be negative"),
        (["--controller", "pid", "--pid-integral-limit", "nan"], "--pid-integral-limit: must be a finite number"),
    ]
    before = sorted(os.listdir(d))
    for args, want in bad:
        rc, out, err = run(args, cwd=d)
        one_line = err.count("\n") == 1 and err.startswith("finger_sim: ")
        check(rc == 2 and one_line and want in err,
              f"{args}: exit 2 with one line containing {want!r} (rc {rc}: {err!r})")
        check(out == "", f"{args}: nothing on stdout (got {out[:60]!r})")
        check(sorted(os.listdir(d)) == before, f"{args}: no file appeared ({sorted(os.listdir(d))})")
        check(open(keep).read() == "earlier result\n", f"{args}: the earlier trace is untouched")
    # Simulation failure: exit 1, one line, nothing partial, nothing destroyed.
    # (Gamma 1e6 makes the sampled loop explode; CVODE stops with CV_TOO_MUCH_WORK.)
    rc, out, err = run(["--gamma", "1e6"], cwd=d)
    check(rc == 1 and err.startswith("finger_sim: simulation failed:") and err.count("\n") == 1,
          f"--gamma 1e6: exit 1 with one line (rc {rc}: {err!r})")
    check(sorted(os.listdir(d)) == before, "failed simulation: no temporary or partial file left")
    check(open(keep).read() == "earlier result\n", "failed simulation: the earlier trace is untouched")
    # Interrupted run: while it runs, the rows go to a hidden temporary file
    # next to the target; SIGINT removes it and keeps the earlier trace.
    p = subprocess.Popen([EXE, "--duration", "60", "--integrator", "erk", "--quiet"], cwd=d,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    temp_seen = []
    for _ in range(100):  # up to 5 s for the temporary file to appear
        temp_seen = [n for n in os.listdir(d) if n.startswith(".finger_sim.csv.") and n.endswith(".tmp")]
        if temp_seen or p.poll() is not None:
            break
        time.sleep(0.05)
    p.send_signal(signal.SIGINT)
    p.communicate(timeout=60)
    check(len(temp_seen) == 1, f"a running trace goes to a temporary file in the target's folder ({temp_seen})")
    check(p.returncode == -signal.SIGINT, f"SIGINT ends the run by that signal (rc {p.returncode})")
    check(sorted(os.listdir(d)) == before, f"SIGINT: the temporary file is removed ({sorted(os.listdir(d))})")
    check(open(keep).read() == "earlier result\n", "SIGINT: the earlier trace is untouched")
    # Success replaces the earlier file.
    rc, _, _ = run(["--quiet", "--duration", "0.1"], cwd=d, expect=0)
    check(open(keep).read().startswith(HEADER + "\n"), "a successful run replaces the earlier trace")
    check(sorted(os.listdir(d)) == before, "a successful run leaves no temporary file")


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


def main():
    global EXE, WORK
    ap = argparse.ArgumentParser()
    ap.add_argument("--exe", required=True)
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--group", required=True,
                    choices=["defaults", "help", "effects", "gains", "config", "errors", "plots"])
    ap.add_argument("--plot", default=None)
    ap.add_argument("--controllers", default="smc")
    a = ap.parse_args()
    EXE = os.path.abspath(a.exe)
    WORK = os.path.abspath(os.path.join(a.workdir, a.group))
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    if a.group == "defaults":
        group_defaults()
        group_install_layout()
    elif a.group == "help":
        group_help()
    elif a.group == "effects":
        group_effects(set(a.controllers.split(",")))
    elif a.group == "gains":
        group_baseline_gains(set(a.controllers.split(",")))
    elif a.group == "config":
        group_config()
    elif a.group == "errors":
        group_errors()
    elif a.group == "plots":
        group_plots(a.plot)
    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        return 1
    print("all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
