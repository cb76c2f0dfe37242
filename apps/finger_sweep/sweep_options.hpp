// SPDX-License-Identifier: BSD-3-Clause
// finger_sweep's command line (issue 5): every flag parsed with CLI11 into
// text and converted here, so that each bad value gets one line naming the
// flag and what is wrong (exit status 2).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "fingersmc/sim/scenario.hpp"
#include "random_draws.hpp"
#include "sweep_shard.hpp"

namespace finger_sweep {

/// Bad input: what() is the whole line to print after "finger_sweep: ".
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Everything a sweep needs, SI units; defaults: the paper scenario (spec 7)
/// with +-20 % controller-model error and the paper's fault.
struct SweepOptions {
  long runs = 100;         ///< number of runs
  long first_run = 0;      ///< index of the first run (to redo one run of a sweep)
  std::uint64_t seed = 1;  ///< sweep seed; run i draws from runSeed(seed, i)
  int threads = 1;         ///< worker threads (default: hardware_concurrency)
  std::string out_path = "finger_sweep.csv";
  std::string reference_path;                      ///< resolved: --reference or the shipped data
  double duration_s = 0.96;                        ///< spec 7
  double dt_s = 0.001;                             ///< spec 7
  fingersmc::sim::ControllerOptions controller{};  ///< the controller and its (default) options
  fingersmc::sim::Integrator integrator = fingersmc::sim::Integrator::cvode;
  std::optional<double> rtol;  ///< empty: the simulator's default
  std::optional<double> atol;  ///< empty: the simulator's default
  int erk_fixed_steps = 0;     ///< --erk-steps: fixed ERK steps per sample (0: adaptive)
  bool fault_enabled = true;
  DrawRanges ranges{};
  /// The paper's error bounds (section 4): MCP 0.1 deg, PIP and DIP 0.8 deg.
  fingersmc::JointVector<double> bounds_deg{0.1, 0.8, 0.8};
  bool quiet = false;  ///< no summary on stdout
  // Interruption and batch schedulers (sweep_journal.hpp, sweep_shard.hpp).
  bool resume = false;  ///< --resume: continue from the journal next to out_path
  Shard shard{};        ///< --shard K/N: run one slice of the sweep (count 0: all of it)
};

/// What parseCommandLine() asks main to do.
enum class ParseOutcome { run, exit_success };

/// The largest per-run sample count accepted (as finger_sim's).
inline constexpr long long kMaxSamplesPerRun = 10'000'000;
/// Cost of one control sample on one thread of this class of machine [s]
/// (issue 4's measurements: ERK about 17 us, CVODE about 36 us per sample
/// at rtol 1e-8, rounded up), for the time estimate of a sweep.
inline constexpr double kSampleCostErk_s = 20e-6;
inline constexpr double kSampleCostCvode_s = 40e-6;
/// A sweep estimated to take longer than this is refused with the estimate
/// (split it with --shard) rather than left to run silently [h].
inline constexpr double kMaxEstimatedHours = 24.0;
/// The largest number of runs (the rows are kept in memory until written).
inline constexpr long kMaxRuns = 10'000'000;

/// Parses argv; on --help or --version prints to stdout and returns
/// exit_success. Throws UsageError.
ParseOutcome parseCommandLine(int argc, const char* const* argv, SweepOptions& out);

/// The default reference file (as finger_sim's): <exe>/../share/fingersmc/
/// when installed, else the source tree's data/. Empty when neither exists.
std::string defaultReferencePath();

/// "cvode" / "erk", as on the command line.
const char* integratorName(fingersmc::sim::Integrator i) noexcept;

}  // namespace finger_sweep
