// SPDX-License-Identifier: BSD-3-Clause
// Lean replacements of the serial N_Vector's hottest operations for the
// plant's small state (internal to src/sim/).
#pragma once

#include <sundials/sundials_nvector.h>

namespace fingersmc::sim::detail {

/// Replaces the linear sum, scale, weighted RMS norm, linear combination
/// and scale-add-multi operations of the serial vector v by plain
/// element loops. With six to nine entries SUNDIALS' own versions spend
/// more on dispatch and special cases (a == 1, b == -1, aliasing, ...)
/// than on arithmetic, and CVODE calls them several hundred thousand
/// times per simulated second. Call before the integrator clones v: the
/// clones copy the operation table. The content stays a serial vector.
void useSmallVectorOps(N_Vector v) noexcept;

}  // namespace fingersmc::sim::detail
