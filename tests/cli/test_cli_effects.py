#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Each flag of finger_sim changes the trace as it says (checked on the
trace where the flag's effect is known)."""

import math
import re
import os
import subprocess
import sys

import cli_support as S
from cli_support import check, fresh_dir, max_errors_deg, read_trace, run, trace_of

RAD = S.RAD

def group_effects(controllers):
    base = trace_of([], "eff_base")
    if base is None:
        return
    b = base[2]
    effects_of_run_and_fault(b)
    effects_of_smc(b)
    effects_of_integrator(b)
    effects_of_reference_and_output(controllers)


def effects_of_run_and_fault(b):
    """--out, --duration, --dt and the fault flags, against the default run b."""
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



def effects_of_smc(b):
    """The paper controller's flags and the model and gravity, against the default run b."""
    e_base = max_errors_deg(b)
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
        G = S.gravity_torque([c[f"theta_{j}"][0] for j in (1, 2, 3)], g=(9.81, 0.0))
        check(all(abs(c[f"u_eq_hat_{j + 1}"][0] - G[j]) <= 1e-12 * abs(G[j]) for j in range(3)),
              "--gravity 9.81,0: u_eq_hat(0) = G(theta(0)) with that gravity")


def effects_of_integrator(b):
    """--integrator erk and etd against cvode, their step counts, --rtol and --atol."""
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
    # --integrator etd: 3 exponential steps per sample by default, --etd-steps
    # 6 twice as many, angles as cvode's (1e-6 rad, as above).
    for args, n_per in (([], 3), (["--etd-steps", "6"], 6)):
        d = fresh_dir("eff_etd")
        rc, out, _ = run(["--integrator", "etd"] + args, cwd=d, expect=0)
        if rc != 0:
            continue
        c = read_trace(os.path.join(d, "finger_sim.csv"))[2]
        worst = max(abs(c[f"theta_{j}"][k] - b[f"theta_{j}"][k]) for j in (1, 2, 3) for k in range(len(c["t"])))
        check(worst < 1e-6, f"--integrator etd {args}: angles agree with cvode (worst {worst:.3g} rad)")
        n = int(next(ln for ln in out.splitlines() if ln.startswith("solver:")).split()[1])
        check(n_per * 960 <= n <= n_per * 960 + 40, f"--integrator etd {args}: {n_per} steps per sample ({n} steps)")
        check(f"{n_per} exponential steps per sample" in out, f"--integrator etd {args}: the summary says so")
        check("handed the run to adaptive ERK" not in out, f"--integrator etd {args}: a finger that tracks stays on ETD")
    # A controller so stiff that the finger flails (no angle limit): ETD
    # hands the run to adaptive ERK, and the summary says for how many segments.
    _, out, _ = run(["--integrator", "etd", "--lambda", "200", "--max-angle", "none", "--duration", "0.2", "--out",
                     os.path.join(fresh_dir("eff_etd_fast"), "t.csv")], expect=0)
    check(re.search(r"^note: the finger moved so fast that ETD handed the run to adaptive ERK for its last [1-9]\d* "
                    r"segments$", out, re.M) is not None, "--integrator etd: the hand-over to adaptive ERK is reported")
    # --rtol / --atol reach the integrator: looser tolerance, fewer steps.
    def steps(args):
        _, out, _ = run(list(args) + ["--out", os.path.join(fresh_dir("eff_tol"), "t.csv")], expect=0)
        return int(next(ln for ln in out.splitlines() if ln.startswith("solver:")).split()[1])
    s0, s1, s2 = steps([]), steps(["--rtol", "1e-5"]), steps(["--atol", "1e-6", "--rtol", "1e-5"])
    check(s1 < s0, f"--rtol 1e-5 takes fewer steps than the default ({s1} against {s0})")
    check(s2 <= s1, f"--atol 1e-6 takes no more steps than 1e-10 ({s2} against {s1})")


def effects_of_reference_and_output(controllers):
    """--reference and --fit-order, --quiet, and every --controller kind."""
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



def group_standard_output():
    """--out - writes the CSV to standard output, byte for byte what --out
    FILE writes, and the summary to stderr; no file or temporary file appears
    (both programs)."""
    d = fresh_dir("eff_stdout")
    args = ["--duration", "0.1"]
    run(args + ["--out", "file.csv", "--quiet"], cwd=d, expect=0)
    before = sorted(os.listdir(d))
    p = subprocess.run([S.EXE] + args + ["--out", "-"], cwd=d, capture_output=True, timeout=120)
    with open(os.path.join(d, "file.csv"), "rb") as f:
        check(p.returncode == 0 and p.stdout == f.read(),
              f"finger_sim --out -: standard output is the trace --out FILE writes (rc {p.returncode})")
    check(b"max, whole run" in p.stderr and b"rows -> -" in p.stderr,
          f"finger_sim --out -: the summary goes to stderr ({p.stderr[:80]!r})")
    check(sorted(os.listdir(d)) == before, f"finger_sim --out -: no file written ({sorted(os.listdir(d))})")
    # A pipe: the trace can be read as it is produced (head closes early).
    sh = subprocess.run(f"'{S.EXE}' --duration 0.1 --quiet --out - | head -n 2", shell=True, cwd=d,
                        capture_output=True, text=True, timeout=120)
    check(sh.stdout.splitlines()[:1] == [",".join(S.trace_columns_from_help())],
          f"finger_sim --out - | head: the header first ({sh.stdout[:60]!r})")
    if not S.SWEEP:
        return
    sweep = ["--runs", "3", "--duration", "0.02", "--threads", "1"]
    rc, _, err = S.run_exe(S.SWEEP, sweep + ["--out", "sweep.csv", "--quiet"], cwd=d, timeout=120)
    before = sorted(os.listdir(d))
    p = subprocess.run([S.SWEEP] + sweep + ["--out", "-"], cwd=d, capture_output=True, timeout=120)
    with open(os.path.join(d, "sweep.csv"), "rb") as f:
        check(rc == 0 and p.returncode == 0 and p.stdout == f.read(),
              f"finger_sweep --out -: standard output is the CSV --out FILE writes (rc {rc}, {p.returncode})")
    check(b"within the bounds" in p.stderr, f"finger_sweep --out -: the summary goes to stderr ({p.stderr[:80]!r})")
    check(sorted(os.listdir(d)) == before, f"finger_sweep --out -: no file written ({sorted(os.listdir(d))})")


if __name__ == "__main__":
    sys.exit(S.main({"effects": lambda a: (group_effects(set(a.controllers.split(","))), group_standard_output())}))
