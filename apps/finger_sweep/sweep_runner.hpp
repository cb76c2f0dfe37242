// SPDX-License-Identifier: BSD-3-Clause
// Runs the scenarios of a sweep over worker threads. Each run's options
// depend only on (seed, run index), and each run writes only its own row,
// so the result does not depend on the number of threads.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "fingersmc/reference.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "random_draws.hpp"
#include "sweep_options.hpp"

namespace finger_sweep {

/// The outcome of one run: its draws, its tracking summary and its solver
/// statistics (one CSV row).
struct SweepRow {
  long run = 0;
  RunDraw draw{};
  /// "ok", or what stopped the run: the integrator's flag name
  /// ("CV_TOO_MUCH_WORK", "NON_FINITE_STATE", ...), "invalid_options" or
  /// "error". A run that did not finish has NaN errors and forces.
  std::string status = "ok";
  fingersmc::sim::TrackingSummary summary{};
  bool within_bounds = false;
  std::uint32_t controller_faults = 0;
  std::uint32_t clipped_samples = 0;
  fingersmc::sim::SolverStats stats{};
};

/// The scenario of one run: the paper scenario (spec 7) with the sweep's
/// settings and the run's draws applied to the controller's model, the
/// fault, the sensor and the tendon limits.
fingersmc::sim::ScenarioOptions scenarioForRun(const SweepOptions& options,
                                               const fingersmc::PolynomialReference<double>& reference,
                                               const RunDraw& draw);

/// Runs one run (never throws: a failure is the row's status).
SweepRow runOne(const SweepOptions& options, const fingersmc::PolynomialReference<double>& reference,
                long run);

/// Called on the calling thread about four times a second while a sweep
/// runs: runs done, runs in all, seconds since the start.
using ProgressFn = std::function<void(long done, long total, double elapsed_s)>;

/// What a sweep does besides running every run: the runs a journal already
/// holds, where each row goes as it ends, and when to stop.
struct SweepHooks {
  /// skip[i] true: run first + i is not run. Empty: none skipped.
  std::vector<bool> skip;
  /// Called on the worker threads (concurrently, in the order runs end)
  /// with each finished row; when set, runSweep keeps no rows.
  std::function<void(SweepRow&& row)> on_row;
  /// Once true, no run starts and the runs under way are abandoned (their
  /// rows are not handed on); runSweep returns when the workers have left.
  const std::atomic<bool>* stop = nullptr;
};

/// Runs options.first_run .. first_run + runs - 1 on options.threads
/// threads; without hooks.on_row the rows come back in run order (default
/// rows for skipped or abandoned runs). The progress counts the runs to do.
std::vector<SweepRow> runSweep(const SweepOptions& options,
                               const fingersmc::PolynomialReference<double>& reference,
                               const ProgressFn& progress = {}, const SweepHooks& hooks = {});

}  // namespace finger_sweep
