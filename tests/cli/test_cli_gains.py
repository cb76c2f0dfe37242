#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause
"""The baselines' gain flags reach their controllers."""

import sys

import cli_support as S
from cli_support import check, trace_of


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
                M = S.mass_matrix([c[f"theta_{j}"][k] for j in (1, 2, 3)])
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



if __name__ == "__main__":
    sys.exit(S.main({"gains": lambda a: group_baseline_gains(set(a.controllers.split(",")))}))
