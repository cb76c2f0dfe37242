// SPDX-License-Identifier: BSD-3-Clause
// finger_sim's command line and config file: every option is a row of
// simOptionTable() (sim_option_table.cpp), parsed by the shared CLI
// library (apps/common/), so that each bad value gets one line naming the
// flag (or file:line and key) and what is wrong.
#pragma once

#include <string>
#include <vector>

#include "fingersmc/io/reference_fit.hpp"
#include "fingersmc/params.hpp"
#include "fingersmc/types.hpp"
#include "option_parser.hpp"
#include "option_table.hpp"
#include "run_options.hpp"
#include "usage_error.hpp"

namespace finger_sim {

using fingersmc::cli::ParseOutcome;
using fingersmc::cli::UsageError;

/// Where the controller runs (--pil).
enum class PilTarget {
  none,    ///< on the host, in finger_sim (default)
  qemu,    ///< firmware on QEMU's mps2-an386, started and ended by finger_sim
  serial,  ///< firmware on a board (or QEMU -serial pty) behind a serial port
};

/// Everything one run needs, SI units. The defaults are the library's: the
/// paper scenario (spec 7), the controllers' and the plant's own Options.
struct CliOptions : fingersmc::cli::RunSettings {
  CliOptions() { out_path = "finger_sim.csv"; }

  // The controller and its gains are RunSettings::controller (the
  // registry's Options, set by the generated gain options).
  double fault_mu_Nm = fingersmc::sim::FaultOptions{}.mu_Nm;
  double fault_time_s = fingersmc::sim::FaultOptions{}.time_s;
  fingersmc::sim::FrictionModel friction = fingersmc::sim::FaultOptions{}.model;
  double model_scale =
      fingersmc::sim::ScenarioOptions{}.model_scale;  ///< controller's masses and inertias times this
  fingersmc::Vector2<double> gravity_mps2 = fingersmc::Params<double>{}.gravity_mps2;
  int fit_order = fingersmc::io::kDefaultFitOrder;  ///< paper section 4
  std::string config_path;                          ///< the --config file, if any
  bool keep_partial = false;                        ///< a failed run keeps its trace up to the failure
  /// The scalar type of the host's controller (the plant stays double).
  fingersmc::sim::ControllerScalar controller_scalar = fingersmc::sim::ScenarioOptions{}.controller_scalar;

  // Processor-in-the-loop (docs/embedded.md): the controller as firmware.
  PilTarget pil = PilTarget::none;
  std::string pil_serial_path;  ///< --pil serial:PATH
  std::string pil_image;        ///< --pil-image; empty: the build tree's pil_firmware.elf
  long baud = 115200;           ///< the serial port's rate (--pil serial:PATH)
  double pil_timeout_s = 2.0;   ///< longest wait for each of the firmware's answers
  /// The processor clock the summary's share of the sample period assumes:
  /// the mps2-an386's 25 MHz (its SysTick runs at the processor clock).
  double pil_clock_hz = 25e6;
};

/// The largest number of sample intervals N accepted (the runner's
/// sim::sampleCount: N = ceil(duration / dt - 1e-9), rows k = 0..N): about
/// 6 GB of trace and several minutes of CVODE. A larger run is refused with
/// the estimate rather than left to run for hours or fill the disk.
inline constexpr long long kMaxSamples = 10'000'000;

/// Every option of finger_sim, in --help's order.
const fingersmc::cli::OptionTable<CliOptions>& simOptionTable();

/// The options' infos with their defaults (for --help, the config reader
/// and the flag of a library field).
const std::vector<fingersmc::cli::OptionInfo>& simOptionInfos();

/// Parses argv (and the --config file it names). On --help, --version or
/// --list-keys the text is printed to stdout and exit_success returned.
/// Throws UsageError.
ParseOutcome parseCommandLine(int argc, const char* const* argv, CliOptions& out);

}  // namespace finger_sim
