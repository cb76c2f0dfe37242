// SPDX-License-Identifier: BSD-3-Clause
// The check of a sweep's ranges before anything runs, shared by
// finger_sweep and the Python package's sweep (python/src/bind_sweep.cpp),
// so that both refuse the same sweeps with the same line.
#pragma once

#include "fingersmc/reference.hpp"
#include "sweep_options.hpp"

namespace finger_sweep {

/// Checks the scenarios the ranges can produce: the first run's draws with
/// every range at its minimum and at its maximum. Throws UsageError naming
/// the flag of the first field that does not validate.
void validateScenarios(const SweepOptions& options, const fingersmc::PolynomialReference<double>& reference);

}  // namespace finger_sweep
