// SPDX-License-Identifier: BSD-3-Clause
// The paper scenario's closed loop as a plain CVODE program
// (bench_plain_cvode.cpp): the yardstick of BM_closedLoop/cvode.
#pragma once

#include <vector>

#include "fingersmc/reference.hpp"
#include "fingersmc/types.hpp"

namespace fingersmc::bench {

/// One run's joint angles at every sample (the trace's theta) and CVODE's counters.
struct PlainRun {
  std::vector<JointVector<double>> theta;
  long steps = 0;
  long rhs_evals = 0;
};

/// Runs the loop at sampling time dt_s for duration_s (spec 7 defaults).
PlainRun runPlainCvodeLoop(const PolynomialReference<double>& reference, double dt_s, double duration_s);

}  // namespace fingersmc::bench
