// SPDX-License-Identifier: BSD-3-Clause
// Checks of the processor-in-the-loop driver: firmware runs against the
// host's float controller (bit-equal or within the tolerances derived in
// docs/embedded.md), and the firmware's step timing across runs.
#pragma once

#include <vector>

#include "pil_closed_loop.hpp"

namespace fingersmc::pil::test {

/// Tolerances of the closed loop with default flags on both sides (the
/// firmware fuses a*b+c into VFMA, the host does not); docs/embedded.md,
/// "Processor-in-the-loop", derives them. Largest relative difference of
/// u, forces and u_eq_hat (per joint: max |firmware - host| over the run
/// over max |host|).
inline constexpr double kOutputRelTolerance = 1e-4;
/// Largest joint-angle and joint-rate differences of the trajectories.
inline constexpr double kAngleTolerance_rad = 1e-6;
inline constexpr double kRateTolerance_rad_s = 1e-4;
/// Largest sigma difference, absolute: sigma crosses zero by design, so a
/// relative bound would divide by a joint's small peak. Lambda (50 1/s)
/// times the angle tolerance and two float ulps of an angle below 2 rad,
/// plus the rate tolerance and two ulps of a rate below 8 rad/s: 1.8e-4.
inline constexpr double kSigmaTolerance_rad_s =
    50.0 * (kAngleTolerance_rad + 2 * 2.384185791015625e-7) + kRateTolerance_rad_s + 2 * 9.5367431640625e-7;

/// Prints the comparison with `host` (named `what`), each line prefixed
/// with the calling program's name; true when bit-equal (`exact`) or
/// within tolerance.
bool compare(const char* program, const std::vector<LoopRow>& firmware, const std::vector<LoopRow>& host,
             bool exact, const char* what = "the host's SlidingModeController<float>");

/// Prints the SysTick counts of the steps; with several runs, true only
/// when every run gave the same count at every sample.
bool checkTicks(const std::vector<std::vector<LoopRow>>& runs);

}  // namespace fingersmc::pil::test
