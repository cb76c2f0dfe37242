// SPDX-License-Identifier: BSD-3-Clause
// The sweep's summary CSV: the header and one row per run with numbers in
// shortest round-trip form (std::to_chars, the same text on every
// platform). The file is written by the shared atomic writer
// (apps/common/atomic_output.hpp).
#pragma once

#include <string>
#include <vector>

#include "sweep_runner.hpp"

namespace finger_sweep {

/// The header row (no newline); the columns are listed in --help.
std::string csvHeader();

/// One run as a CSV row (no newline).
std::string csvRow(const SweepRow& row, const fingersmc::sim::ControllerOptions& controller);

}  // namespace finger_sweep
