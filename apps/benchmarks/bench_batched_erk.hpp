// SPDX-License-Identifier: BSD-3-Clause
// Many runs of the closed loop in one SUNDIALS integrator
// (bench_batched_erk.cpp): the batching alternative to the plant's own
// fixed-step loop, measured against it.
#pragma once

#include <vector>

#include "fingersmc/reference.hpp"
#include "fingersmc/types.hpp"

namespace fingersmc::bench {

/// The joint angles of the first and the last run at every sample, and
/// ARKODE's counters for the whole batch.
struct BatchedRun {
  std::vector<JointVector<double>> theta_first;
  std::vector<JointVector<double>> theta_last;
  long steps = 0;
  long rhs_evals = 0;  ///< right-hand sides of the whole batch (each covers every run)
};

/// `runs` copies of the paper scenario without the fault, in one ARKODE
/// ERKStep instance over one N_Vector of runs x 6 states (Dormand-Prince,
/// `steps_per_sample` fixed steps per sample, each run with its own
/// controller and input), at sampling time dt_s for duration_s.
BatchedRun runBatchedErkLoop(const PolynomialReference<double>& reference, double dt_s, double duration_s,
                             int runs, int steps_per_sample);

}  // namespace fingersmc::bench
