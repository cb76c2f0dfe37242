// SPDX-License-Identifier: BSD-3-Clause
// finger_sim's summary: tracking errors per joint in
// degrees (whole run and after the fault), peak tendon forces, solver
// statistics, wall time and real-time factor.
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "cli_options.hpp"
#include "fingersmc/sim/scenario.hpp"

namespace finger_sim {

/// The paper's reported maxima with the fault (section 4): MCP below
/// 0.1 deg, PIP and DIP 0.8 deg. The summary says whether a run stays
/// within them.
inline constexpr double kPaperMaxErrorDeg[3] = {0.1, 0.8, 0.8};

/// What the summary reports of a --pil run.
struct PilFacts {
  std::string target;          ///< the link ("QEMU mps2-an386 running pil_firmware.elf", a serial port)
  std::uint32_t build_id = 0;  ///< the firmware's source revision (its handshake)
  bool instructions = false;   ///< QEMU: the cycles are instructions (-icount shift=0)
  double mean_cycles = 0;      ///< the firmware's step, mean over the samples [cycles]
  double max_cycles = 0;       ///< and its largest
  long samples = 0;
};

/// What the summary reports besides the runner's result.
struct RunFacts {
  const CliOptions* cli = nullptr;
  const fingersmc::sim::ScenarioOptions* options = nullptr;
  long reference_samples = 0;
  fingersmc::JointVector<double> fit_rms_residual_rad = fingersmc::JointVector<double>::Zero();
  double fault_from_s = 0;  ///< rows with t >= this are "after the fault" (inf: none)
  long long rows_written = 0;
  double wall_time_s = 0;         ///< loop, trace formatting and commit
  const PilFacts* pil = nullptr;  ///< with --pil
};

void printSummary(std::ostream& os, const RunFacts& facts, const fingersmc::sim::ScenarioResult& result,
                  const fingersmc::sim::TrackingSummary& tracking);

}  // namespace finger_sim
