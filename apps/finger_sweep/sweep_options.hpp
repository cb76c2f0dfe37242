// SPDX-License-Identifier: BSD-3-Clause
// finger_sweep's command line: every option is a row of sweepOptionTable()
// (sweep_options.cpp), parsed by the shared CLI library (apps/common/), so
// that each bad value gets one line naming the flag (exit status 2).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "fingersmc/sim/scenario.hpp"
#include "option_parser.hpp"
#include "option_table.hpp"
#include "random_draws.hpp"
#include "run_options.hpp"
#include "sweep_shard.hpp"
#include "usage_error.hpp"

namespace finger_sweep {

using fingersmc::cli::integratorName;
using fingersmc::cli::ParseOutcome;
using fingersmc::cli::UsageError;

/// Everything a sweep needs, SI units; defaults: the paper scenario (spec 7)
/// with +-20 % controller-model error and the paper's fault.
/// The sweep's relative tolerance for adaptive ERK, and for the adaptive
/// loop ETD hands a fast finger to, when --rtol is not given: the loosest
/// at which every run's maxima stayed within 1e-7 deg of a tight run of
/// the same draw (docs/robustness.md, section 6). CVODE keeps
/// sim::PlantOptions' default.
inline constexpr double kSweepErkRtol = 1e-9;
/// The sweep's ETD steps per sample when --etd-steps is not given. A run
/// whose finger flails (ETD hands it to the adaptive loop partway) is
/// redone by the adaptive loop from its start (sweep_runner.cpp), so these
/// steps integrate the runs that track. With 4 every run's maxima stayed
/// within the sweep's 1e-7 deg of a tight run, with 3 not
/// (docs/robustness.md, section 6).
inline constexpr int kSweepEtdSteps = 4;

/// The sweep's own defaults: ETD at kSweepEtdSteps (the adaptive loop at
/// kSweepErkRtol for a run that flails), the fastest path that meets that
/// accuracy; finger_sim keeps the library's (CVODE, the reference path).
struct SweepOptions : fingersmc::cli::RunSettings {
  SweepOptions() {
    out_path = "finger_sweep.csv";
    integrator = fingersmc::sim::Integrator::etd;
    etd_steps = kSweepEtdSteps;
  }

  long runs = 100;         ///< number of runs
  long first_run = 0;      ///< index of the first run (to redo one run of a sweep)
  std::uint64_t seed = 1;  ///< sweep seed; run i draws from runSeed(seed, i)
  int threads = 1;         ///< worker threads (default: hardware_concurrency)
  DrawRanges ranges{};
  /// The paper's error bounds (section 4): MCP 0.1 deg, PIP and DIP 0.8 deg.
  fingersmc::JointVector<double> bounds_deg{0.1, 0.8, 0.8};
  // Interruption and batch schedulers (sweep_journal.hpp, sweep_shard.hpp).
  bool resume = false;  ///< --resume: continue from the journal next to out_path
  Shard shard{};        ///< --shard K/N: run one slice of the sweep (count 0: all of it)
};

/// The relative tolerance the runs of `o` integrate with: --rtol, else
/// kSweepErkRtol for adaptive ERK and ETD, else sim::PlantOptions' default.
double effectiveRtol(const SweepOptions& o);

/// The largest per-run sample count accepted (as finger_sim's).
inline constexpr long long kMaxSamplesPerRun = 10'000'000;
/// Upper estimates of the cost of one control sample on one thread [s],
/// for the refusal of a sweep that would run for days (the measured costs
/// are in docs/performance.md).
inline constexpr double kSampleCostEtd_s = 8e-6;
inline constexpr double kSampleCostErk_s = 20e-6;
inline constexpr double kSampleCostCvode_s = 40e-6;

/// The upper estimate above for one integrator.
double sampleCost_s(fingersmc::sim::Integrator integrator);
/// A sweep estimated to take longer than this is refused with the estimate
/// (split it with --shard) rather than left to run silently [h].
inline constexpr double kMaxEstimatedHours = 24.0;
/// The largest number of runs (the rows are kept in memory until written).
inline constexpr long kMaxRuns = 10'000'000;
/// The largest index of a first run.
inline constexpr long kMaxFirstRun = 1'000'000'000'000L;

/// Every option of finger_sweep, in --help's order, and their infos.
const fingersmc::cli::OptionTable<SweepOptions>& sweepOptionTable();
const std::vector<fingersmc::cli::OptionInfo>& sweepOptionInfos();

/// Parses argv; on --help or --version prints to stdout and returns
/// exit_success. Throws UsageError.
ParseOutcome parseCommandLine(int argc, const char* const* argv, SweepOptions& out);

}  // namespace finger_sweep
