// SPDX-License-Identifier: BSD-3-Clause
#include "sweep_runner.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "fingersmc/sim/simulation_error.hpp"

namespace finger_sweep {
namespace {
namespace sim = fingersmc::sim;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The flag of a run that ETD stopped where the finger moved too fast for
// it (PlantOptions::etd_hand_over = false): the status of a first pass
// that is redone, never of a row.
constexpr const char* kEtdFastFinger = "ETD_FAST_FINGER";
}  // namespace

sim::ScenarioOptions scenarioForRun(const SweepOptions& options,
                                    const fingersmc::PolynomialReference<double>& reference,
                                    const RunDraw& draw) {
  sim::ScenarioOptions o = sim::defaultScenario(reference);
  o.duration_s = options.duration_s;
  o.dt_s = options.dt_s;
  o.max_samples = kMaxSamplesPerRun;
  o.divergence = options.divergence;
  o.controller = options.controller;
  o.plant.integrator = options.integrator;
  o.plant.rtol = effectiveRtol(options);
  o.plant.erk_fixed_steps_per_sample = options.erk_fixed_steps;
  o.plant.etd_steps_per_sample = options.etd_steps;
  if (options.atol) o.plant.atol = *options.atol;

  o.plant.fault.enabled = options.fault_enabled;
  o.plant.fault.mu_Nm = draw.fault_mu_Nm;
  o.plant.fault.time_s = draw.fault_time_s;

  // The controller believes in a perturbed copy of the plant: the sweep
  // measures robustness to model error. A longer link keeps its shape: its centre of mass and tendon
  // attachment move out with it (they stay inside the link).
  fingersmc::Params<double> model = o.plant.params;
  model.mass_kg = model.mass_kg.cwiseProduct(draw.mass_scale);
  model.inertia_kgm2 = model.inertia_kgm2.cwiseProduct(draw.inertia_scale);
  model.length_m = model.length_m.cwiseProduct(draw.length_scale);
  model.com_m = model.com_m.cwiseProduct(draw.length_scale);
  model.attach_m = model.attach_m.cwiseProduct(draw.length_scale);
  model.viscous_Nms = model.viscous_Nms.cwiseProduct(draw.viscous_scale);
  o.controller_model_from_plant = false;
  o.model_scale = 1.0;
  std::visit([&model](auto& own) { own.model = model; }, o.controller);

  o.measurement.angle_noise_std_rad = draw.angle_noise_std_rad;
  o.measurement.rate_noise_std_rad_s = draw.rate_noise_std_rad_s;
  o.measurement.angle_quantum_rad = draw.angle_quantum_rad;
  o.measurement.one_sample_delay = draw.delay;
  o.measurement.seed = draw.sensor_seed;

  if (options.ranges.force_limited) {
    o.allocation.max_flexor_N.setConstant(draw.force_limit_N);
    o.allocation.max_extensor_N.setConstant(draw.force_limit_N);
    o.drive_through_tendons = true;  // so that the limit acts on the plant
  }
  return o;
}

namespace {

/// Thrown by a run's row sink when the sweep is asked to stop; not a
/// std::exception, so that runOne's handlers do not make it a row status.
struct RunAbandoned {};

/// One integration of a run's scenario into `row` (its draw set): the
/// row's figures, or the status of a run that did not finish. `adaptive`:
/// by the adaptive ERK loop instead of the sweep's integrator.
SweepRow integrateRun(const SweepOptions& options, const fingersmc::PolynomialReference<double>& reference,
                      SweepRow row, bool adaptive, const std::atomic<bool>* stop) {
  const double fault_time =
      options.fault_enabled ? row.draw.fault_time_s : std::numeric_limits<double>::infinity();
  try {
    sim::ScenarioOptions o = scenarioForRun(options, reference, row.draw);
    if (adaptive) {
      o.plant.integrator = sim::Integrator::erk;
      o.plant.erk_fixed_steps_per_sample = 0;
    }
    o.plant.etd_hand_over = false;  // such a run is redone (runOneUnlessStopped)
    sim::TrackingAccumulator acc(fault_time);
    // The stop flag is read once a sample: a long run ends within a sample
    // of Ctrl-C instead of running to its end.
    const sim::ScenarioResult result = sim::runScenario(o, [&acc, stop](const sim::TraceRow& r) {
      if (stop != nullptr && stop->load(std::memory_order_relaxed)) throw RunAbandoned{};
      acc.add(r);
    });
    row.summary = acc.summary();
    row.controller_faults = result.controller_faults;
    row.clipped_samples = result.clipped_samples;
    row.stats = result.stats;
    row.within_bounds = (row.summary.max_error_deg.array() <= options.bounds_deg.array()).all();
    return row;
  } catch (const sim::DivergenceError& e) {
    row.status = "diverged";  // left the physical range or faulted too long (sim/divergence.hpp)
    row.controller_faults = e.counters().controller_faults;
    row.clipped_samples = e.counters().clipped_samples;
    row.stats = e.counters().stats;
  } catch (const sim::SimulationError& e) {
    row.status = e.flagName().empty() ? "simulation_error" : e.flagName();
  } catch (const std::invalid_argument&) {
    row.status = "invalid_options";
  } catch (const std::exception&) {
    row.status = "error";
  }
  // A run that did not finish: no errors to report (NaN, never 0).
  for (fingersmc::JointVector<double>* v :
       {&row.summary.max_error_deg, &row.summary.rms_error_deg, &row.summary.max_error_after_fault_deg,
        &row.summary.rms_error_after_fault_deg, &row.summary.peak_flexor_N, &row.summary.peak_extensor_N}) {
    v->setConstant(kNaN);
  }
  row.within_bounds = false;
  return row;
}

SweepRow runOneUnlessStopped(const SweepOptions& options,
                             const fingersmc::PolynomialReference<double>& reference, long run,
                             const std::atomic<bool>* stop) {
  SweepRow row;
  row.run = run;
  row.draw = drawRun(options.ranges, options.seed, static_cast<std::uint64_t>(run));
  const SweepRow first = integrateRun(options, reference, row, false, stop);
  if (first.status != kEtdFastFinger) return first;
  // ETD stopped where the finger started to flail. Such a run amplifies
  // every error of the steps before, so the whole run is redone by the
  // adaptive loop, at the same rtol (docs/robustness.md, section 6).
  return integrateRun(options, reference, row, true, stop);
}

}  // namespace

SweepRow runOne(const SweepOptions& options, const fingersmc::PolynomialReference<double>& reference,
                long run) {
  return runOneUnlessStopped(options, reference, run, nullptr);
}

std::vector<SweepRow> runSweep(const SweepOptions& options,
                               const fingersmc::PolynomialReference<double>& reference,
                               const ProgressFn& progress, const SweepHooks& hooks) {
  // The runs to do, as offsets from first_run.
  std::vector<long> todo;
  todo.reserve(static_cast<std::size_t>(options.runs));
  for (long i = 0; i < options.runs; ++i) {
    if (hooks.skip.empty() || !hooks.skip[static_cast<std::size_t>(i)]) todo.push_back(i);
  }
  const long n = static_cast<long>(todo.size());
  std::vector<SweepRow> rows(hooks.on_row ? 0 : static_cast<std::size_t>(options.runs));
  std::atomic<long> next{0};
  std::atomic<long> done{0};
  std::atomic<int> left{0};  // workers still running
  std::mutex mutex;
  std::condition_variable all_done;
  auto stopped = [&hooks] { return hooks.stop != nullptr && hooks.stop->load(std::memory_order_relaxed); };
  // Work stealing by an atomic counter: runs differ in cost (a fault that
  // sticks takes more steps), so static slices would leave threads idle.
  auto worker = [&]() {
    for (;;) {
      const long k = next.fetch_add(1, std::memory_order_relaxed);
      if (k >= n || stopped()) break;
      const long i = todo[static_cast<std::size_t>(k)];
      try {
        SweepRow row = runOneUnlessStopped(options, reference, options.first_run + i, hooks.stop);
        if (hooks.on_row) {
          hooks.on_row(std::move(row));
        } else {
          rows[static_cast<std::size_t>(i)] = std::move(row);
        }
      } catch (const RunAbandoned&) {
        break;
      }
      done.fetch_add(1, std::memory_order_acq_rel);
    }
    if (left.fetch_sub(1, std::memory_order_acq_rel) == 1) {
      const std::lock_guard<std::mutex> lock(mutex);
      all_done.notify_all();
    }
  };
  const int threads = static_cast<int>(std::max<long>(1, std::min<long>(options.threads, n)));
  const auto start = std::chrono::steady_clock::now();
  // With a progress report the calling thread only reports and all the
  // runs go to the pool; without, it is one of the workers.
  const int spawned = progress ? threads : threads - 1;
  left.store(progress ? spawned : spawned + 1);
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(spawned));
  for (int t = 0; t < spawned; ++t) pool.emplace_back(worker);
  if (progress) {
    std::unique_lock<std::mutex> lock(mutex);
    while (!all_done.wait_for(lock, std::chrono::milliseconds(250),
                              [&] { return left.load(std::memory_order_acquire) == 0; })) {
      const std::chrono::duration<double> el = std::chrono::steady_clock::now() - start;
      progress(done.load(std::memory_order_acquire), n, el.count());
    }
  } else {
    worker();
  }
  for (std::thread& t : pool) t.join();
  if (progress && !stopped()) {
    const std::chrono::duration<double> el = std::chrono::steady_clock::now() - start;
    progress(n, n, el.count());
  }
  return rows;
}

}  // namespace finger_sweep
