// SPDX-License-Identifier: BSD-3-Clause
// finger_sim --pil: the scenario with the controller running as firmware,
// lock-step over the processor-in-the-loop link (fingersmc::pil,
// docs/embedded.md). pil_run.cpp has it; in a build without the link
// (not POSIX) pil_unavailable.cpp refuses --pil with one line.
#pragma once

#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <utility>

#include "cli_options.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "summary.hpp"

namespace finger_sim {

/// The trace's extra column with --pil: the firmware's step in processor
/// cycles (on QEMU: instructions, see PilFacts::instructions).
inline constexpr const char* kPilCycleColumn = "fw_step_cycles";

/// Receives each trace row with its sample's firmware step [cycles].
using PilRowSink = std::function<void(const fingersmc::sim::TraceRow& row, double step_cycles)>;

/// True when this finger_sim has the link.
bool pilAvailable() noexcept;

/// Resolves --pil-image's default and refuses what can be refused before
/// the run (no link in this build, no image); throws UsageError.
void preparePil(CliOptions& c);

/// Runs the scenario with the controller on the firmware that `c` names:
/// starts QEMU (ended on every way out) or opens the serial port, checks
/// the firmware's protocol and options digest, then runs the loop. Throws
/// fingersmc::pil::PilError naming the fault and the sample.
fingersmc::sim::ScenarioResult runPil(const CliOptions& c, const fingersmc::sim::ScenarioOptions& o,
                                      const PilRowSink& sink, PilFacts& facts);

/// Exit status and line of a link failure: 2 for a firmware whose protocol
/// or options differ (found in the handshake), 1 for a fault of the run;
/// nothing for other exceptions.
std::optional<std::pair<int, std::string>> classifyPilFailure(const std::exception& e);

}  // namespace finger_sim
