#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""Properties of finger_sweep's output, each able to fail:

- the same seed gives the same file byte for byte with 1, 2 and 3 threads
  (every drawn distribution switched on: model error, fault ranges, noise,
  quantization, delay, force limits);
- another seed gives other draws;
- --first-run K --runs 1 reproduces row K of the sweep exactly;
- the header is the documented one, one row per run in run order, every
  drawn value inside its range, delay drawn at about its probability;
- within_bounds agrees with the max errors and --bounds;
- with no model error, no noise and the default fault, every run is the
  paper scenario: its max errors equal finger_sim's (spec 7) to 1e-9 deg.

Usage: sweep_checks.py --finger-sweep EXE --finger-sim EXE --scratch DIR
"""

import argparse
import csv
import io
import math
import os
import shutil
import subprocess
import sys

HEADER = ("run,run_seed,controller,mass_scale_1,mass_scale_2,mass_scale_3,inertia_scale_1,inertia_scale_2,"
          "inertia_scale_3,length_scale_1,length_scale_2,length_scale_3,viscous_scale_1,viscous_scale_2,"
          "viscous_scale_3,fault_mu_Nm,fault_time_s,angle_noise_std_rad,rate_noise_std_rad_s,angle_quantum_rad,"
          "delay,force_limit_N,status,max_error_deg_1,max_error_deg_2,max_error_deg_3,rms_error_deg_1,"
          "rms_error_deg_2,rms_error_deg_3,max_error_after_fault_deg_1,max_error_after_fault_deg_2,"
          "max_error_after_fault_deg_3,peak_flexor_N_1,peak_flexor_N_2,peak_flexor_N_3,peak_extensor_N_1,"
          "peak_extensor_N_2,peak_extensor_N_3,within_bounds,controller_faults,clipped_samples,steps,rhs_evals,"
          "error_test_failures,root_events,stick_events,slip_events,max_steps_in_sample")

# Every distribution on, a short run (0.6 s, so that the fault range
# 0.2..0.5 s acts) with the fast integrator: 24 runs take about a second.
RUNS = 24
DRAWN = ["--runs", str(RUNS), "--duration", "0.6", "--integrator", "erk", "--model-error", "0.2",
         "--fault-mu", "2e-4,2e-3", "--fault-time", "0.2,0.5", "--angle-noise", "0,1e-4",
         "--rate-noise", "0,1e-2", "--quantum", "0,1e-4", "--delay-probability", "0.5",
         "--force-limit", "2,20", "--quiet"]

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL " + what)
    else:
        print("ok   " + what)


def sweep(exe, args, out):
    p = subprocess.run([exe] + args + ["--out", out], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if p.returncode != 0:
        raise SystemExit("finger_sweep %s failed (%d): %s" % (" ".join(args), p.returncode, p.stderr.decode()))
    with open(out, "rb") as fh:
        return fh.read()


# The same seed gives the same bytes whatever the thread count, and another
# seed gives other draws. Returns the seed-7 file for the row checks.
def check_determinism(exe, d):
    t1 = sweep(exe, DRAWN + ["--seed", "7", "--threads", "1"], os.path.join(d, "t1.csv"))
    t2 = sweep(exe, DRAWN + ["--seed", "7", "--threads", "2"], os.path.join(d, "t2.csv"))
    t3 = sweep(exe, DRAWN + ["--seed", "7", "--threads", "3"], os.path.join(d, "t3.csv"))
    check(t1 == t2 == t3, "seed 7: 1, 2 and 3 threads give byte-identical files (%d bytes)" % len(t1))
    other = sweep(exe, DRAWN + ["--seed", "8", "--threads", "2"], os.path.join(d, "s8.csv"))
    check(other != t1, "seed 8 gives another file than seed 7")
    return t1


# The file's layout: the documented header, one row per run in run order,
# each run finished. Returns the lines, the rows and the rows that ran to
# the end.
def check_layout(text):
    lines = text.split("\n")
    check(lines[0] == HEADER, "the header is the documented one")
    check(text.endswith("\n") and len(lines) == RUNS + 2, "one row per run and a final newline")
    rows = list(csv.DictReader(text.splitlines()))
    check([int(r["run"]) for r in rows] == list(range(RUNS)), "rows in run order 0..N-1")
    # A run may stop as diverged (a joint beyond a revolution: these draws
    # combine a starved tendon, a delayed sensor and a wrong model); such a
    # row has no error figures (NaN), is never within the bounds, and the
    # sweep goes on.
    check(all(r["status"] in ("ok", "diverged") for r in rows), "every run finished (status ok or diverged)")
    finished = [r for r in rows if r["status"] == "ok"]
    check(len(finished) >= RUNS // 3, "most runs finish (%d of %d ok)" % (len(finished), RUNS))
    check(all(r["max_error_deg_1"] == "nan" and r["within_bounds"] == "0" for r in rows
              if r["status"] == "diverged"), "a diverged run has no error figures and is out of bounds")
    check(len({r["run_seed"] for r in rows}) == RUNS, "every run has its own generator seed")
    return lines, rows, finished


# --first-run: row K alone equals row K of the sweep.
def check_first_run(exe, d, lines):
    k = 17
    single = sweep(exe, DRAWN[2:] + ["--runs", "1", "--first-run", str(k), "--seed", "7", "--threads", "1"],
                   os.path.join(d, "single.csv")).decode().split("\n")
    check(single[1] == lines[1 + k], "--first-run %d --runs 1 reproduces row %d exactly" % (k, k))


# Every drawn value lies in the range DRAWN gives it, and each distribution
# is actually drawn (it spreads, or it acts), so a fixed value would fail.
def check_drawn_values(rows, finished):
    def col(name):
        return [float(r[name]) for r in rows]

    inside = True
    for j in (1, 2, 3):
        for stem in ("mass_scale", "inertia_scale", "length_scale", "viscous_scale"):
            inside &= all(0.8 <= v <= 1.2 for v in col("%s_%d" % (stem, j)))
    inside &= all(2e-4 <= v <= 2e-3 for v in col("fault_mu_Nm"))
    inside &= all(0.2 <= v <= 0.5 for v in col("fault_time_s"))
    inside &= all(0 <= v <= 1e-4 for v in col("angle_noise_std_rad"))
    inside &= all(0 <= v <= 1e-2 for v in col("rate_noise_std_rad_s"))
    inside &= all(0 <= v <= 1e-4 for v in col("angle_quantum_rad"))
    inside &= all(2 <= v <= 20 for v in col("force_limit_N"))
    check(inside, "every drawn value lies in its range")
    spread = max(col("mass_scale_1")) - min(col("mass_scale_1"))
    check(spread > 0.2, "the model error is drawn, not fixed (mass_scale_1 spreads %.3f)" % spread)
    delays = sum(int(r["delay"]) for r in rows)
    # Binomial(24, 0.5): 4..20 holds with probability 1 - 2e-3; the seed is
    # fixed, so this cannot flicker, but it fails if delay is never drawn.
    check(4 <= delays <= 20, "delay drawn at about its probability 0.5 (%d of %d)" % (delays, RUNS))
    check_force_limits(rows, finished)


# The drawn force limit bounds every tendon force, and it does clip some.
def check_force_limits(rows, finished):
    peaks = max(float(r["peak_%s_N_%d" % (kind, j)]) for r in finished for kind in ("flexor", "extensor")
                for j in (1, 2, 3))
    limits_hold = all(max(float(r["peak_flexor_N_%d" % j]), float(r["peak_extensor_N_%d" % j]))
                      <= float(r["force_limit_N"]) * (1 + 1e-12) for r in finished for j in (1, 2, 3))
    check(limits_hold, "no tendon force above the run's drawn limit (largest peak %.3g N)" % peaks)
    clipped = sum(1 for r in rows if int(r["clipped_samples"]) > 0)
    check(clipped > 0, "the force limits act: %d of %d runs have clipped samples" % (clipped, RUNS))


# within_bounds is the max errors compared with the paper's bounds.
def check_within_bounds(rows):
    bounds = (0.1, 0.8, 0.8)
    agree = all(int(r["within_bounds"]) == int(all(float(r["max_error_deg_%d" % j]) <= bounds[j - 1]
                                                     for j in (1, 2, 3))) for r in rows)
    check(agree, "within_bounds agrees with the max errors and the paper's bounds")


# The null sweep is the paper scenario: same max errors as finger_sim.
def check_null_sweep(exe, sim_exe, d):
    null = sweep(exe, ["--runs", "2", "--model-error", "0", "--integrator", "erk", "--rtol", "1e-9", "--threads", "2",
                       "--quiet"],
                 os.path.join(d, "null.csv")).decode()
    nrows = list(csv.DictReader(null.splitlines()))
    p = subprocess.run([sim_exe, "--integrator", "erk", "--rtol", "1e-9", "--out", os.path.join(d, "trace.csv"),
                        "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    check(p.returncode == 0, "finger_sim runs the paper scenario")
    with open(os.path.join(d, "trace.csv")) as fh:
        trace = list(csv.DictReader(fh))
    sim_max = [max(abs(float(t["theta_ref_%d" % j]) - float(t["theta_%d" % j])) for t in trace) * 180 / math.pi
               for j in (1, 2, 3)]
    # 1e-9 deg: both programs run the same loop with the same integrator;
    # only the summation order of the error could differ.
    same = all(abs(float(r["max_error_deg_%d" % j]) - sim_max[j - 1]) < 1e-9 for r in nrows for j in (1, 2, 3))
    check(same, "with no model error every run's max errors equal finger_sim's (%s deg)"
          % ", ".join("%.4f" % v for v in sim_max))
    # Spec 7: about 0.062 / 0.188 / 0.238 deg (an independent implementation).
    spec = (0.062, 0.188, 0.238)
    check(all(abs(sim_max[j] - spec[j]) < 0.01 for j in range(3)),
          "the paper scenario's max errors are spec 7's 0.062/0.188/0.238 deg to 0.01 deg")


# The sweep's own defaults: ETD with 4 steps per sample and rtol 1e-9 for
# the adaptive loop after a fast segment (the fastest settings at which every
# run stayed within 1e-7 deg of a tight run, docs/robustness.md), not the
# library's CVODE at 1e-8 that finger_sim keeps, nor ETD's 3 steps.
def check_defaults(exe, d):
    base = ["--runs", "3", "--duration", "0.3", "--seed", "5", "--quiet"]
    default = sweep(exe, base, os.path.join(d, "default.csv"))
    explicit = sweep(exe, base + ["--integrator", "etd", "--etd-steps", "4", "--rtol", "1e-9"],
                     os.path.join(d, "explicit.csv"))
    fewer = sweep(exe, base + ["--integrator", "etd", "--etd-steps", "3"], os.path.join(d, "fewer.csv"))
    erk = sweep(exe, base + ["--integrator", "erk", "--rtol", "1e-9"], os.path.join(d, "erk.csv"))
    cvode = sweep(exe, base + ["--integrator", "cvode"], os.path.join(d, "cvode.csv"))
    check(default == explicit, "the default sweep is --integrator etd --etd-steps 4 --rtol 1e-9, byte for byte")
    check(default != fewer and default != erk and default != cvode, "... and neither 3 ETD steps, nor ERK, nor CVODE")


# Runs that lose their track and flail through stick-slip events amplify
# every error of the steps before (runs 57, 171 and 401 of seed 1, up to
# 137 deg off their reference). ETD hands such a run to the adaptive loop
# partway, and the sweep then redoes the whole run with the adaptive loop:
# its row is the one of --integrator erk at the same rtol, byte for byte,
# within the sweep's 1e-7 deg of a tight run on each maximum (ETD's 4
# steps with the hand-over alone: up to 1.7e-7 deg off). A run that tracks
# (run 0) keeps ETD's row.
def check_sensitive_runs(exe, d):
    def rows(args, name):
        return list(csv.DictReader(io.StringIO(sweep(exe, args, os.path.join(d, name)).decode())))

    def maxima(rs):
        return [[float(r[c]) for c in r if c.startswith("max_error")] for r in rs]

    worst, same = 0.0, True
    for run in ["57", "171", "401"]:
        base = ["--runs", "1", "--first-run", run, "--seed", "1", "--quiet"]
        tight = rows(base + ["--integrator", "erk", "--rtol", "1e-12", "--atol", "1e-14"], "tight.csv")
        got = rows(base, "fast.csv")
        same = same and got == rows(base + ["--integrator", "erk", "--rtol", "1e-9"], "erk.csv")
        worst = max([worst] + [abs(a - b) for ra, rb in zip(maxima(got), maxima(tight)) for a, b in zip(ra, rb)])
    check(same, "a flailing run's row is the adaptive loop's, byte for byte")
    check(worst < 1e-7, "the default sweep's maxima on three flailing runs within 1e-7 deg of a tight run (%.2g)" % worst)
    base = ["--runs", "1", "--seed", "1", "--quiet"]
    check(rows(base, "fast.csv") != rows(base + ["--integrator", "erk", "--rtol", "1e-9"], "erk.csv"),
          "... while a run that tracks keeps ETD's row")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--finger-sweep", required=True)
    ap.add_argument("--finger-sim", required=True)
    ap.add_argument("--scratch", required=True)
    a = ap.parse_args()
    exe = os.path.abspath(a.finger_sweep)
    d = os.path.abspath(a.scratch)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)

    t1 = check_determinism(exe, d)
    lines, rows, finished = check_layout(t1.decode())
    check_first_run(exe, d, lines)
    check_drawn_values(rows, finished)
    check_within_bounds(rows)
    check_null_sweep(exe, os.path.abspath(a.finger_sim), d)
    check_defaults(exe, d)
    check_sensitive_runs(exe, d)

    shutil.rmtree(d, ignore_errors=True)
    print("\n%d failures" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
