// SPDX-License-Identifier: BSD-3-Clause
// The whole closed loop of the paper scenario (spec 7):
// wall time per simulated second for CVODE and adaptive ERK at several
// tolerances, with the accuracy each reaches against a CVODE run at rtol
// 1e-12, and the cost against the sampling rate (250 Hz to 10 kHz); and,
// on the scenario without the fault, the plant's own fixed-step loop
// against many runs sharing one ARKODE instance (bench_batched_erk.cpp).
//
//   fingersmc_bench_closed_loop --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Counters: ms_per_sim_s (wall ms per simulated second), steps_per_sample,
// rhs_per_sample, err_test_fails, max_err_rad (largest |theta - theta_ref12|
// over every trace row and joint, against the tight run at the same rate);
// cpu_ms_per_run_sim_s (CPU ms per run and simulated second), max_diff_rad
// (the batched runs against the own loop) for the batched benchmarks.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <exception>
#include <map>
#include <string>
#include <vector>

#include "bench_batched_erk.hpp"
#include "bench_context.hpp"
#include "bench_plain_cvode.hpp"
#include "fingersmc/io/reference_csv.hpp"
#include "fingersmc/io/reference_fit.hpp"
#include "fingersmc/sim/scenario.hpp"

#ifndef FINGERSMC_DEFAULT_REFERENCE_CSV
#error "FINGERSMC_DEFAULT_REFERENCE_CSV must name data/index_finger_closing.csv"
#endif

namespace fingersmc::bench {
namespace {

using sim::Integrator;

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

const PolynomialReference<double>& paperFit() {
  static const PolynomialReference<double> ref =
      io::fitReference(io::readReferenceCsv(FINGERSMC_DEFAULT_REFERENCE_CSV)).polynomial;
  return ref;
}

/// rtol for the adaptive runs; fixed_steps > 0 selects that many fixed
/// steps per sample: ERK's PlantOptions::erk_fixed_steps_per_sample, or
/// ETD's etd_steps_per_sample.
sim::ScenarioOptions scenario(Integrator integrator, double rtol, double dt_s, int fixed_steps = 0) {
  sim::ScenarioOptions o = sim::defaultScenario(paperFit());
  o.plant.integrator = integrator;
  o.plant.rtol = rtol;
  if (integrator == Integrator::etd)
    o.plant.etd_steps_per_sample = fixed_steps;
  else
    o.plant.erk_fixed_steps_per_sample = fixed_steps;
  o.dt_s = dt_s;
  return o;
}

/// Joint angles of every row of a run (the trace's theta columns).
std::vector<JointVector<double>> angles(const sim::ScenarioOptions& o) {
  std::vector<JointVector<double>> a;
  sim::runScenario(o, [&a](const sim::TraceRow& r) { a.push_back(r.theta); });
  return a;
}

/// The tight reference run of one sampling rate: CVODE at rtol 1e-12,
/// atol 1e-14, computed once per rate.
const std::vector<JointVector<double>>& tightRun(double dt_s) {
  static std::map<double, std::vector<JointVector<double>>> runs;
  auto it = runs.find(dt_s);
  if (it == runs.end()) {
    sim::ScenarioOptions o = scenario(Integrator::cvode, 1e-12, dt_s);
    o.plant.atol = 1e-14;
    it = runs.emplace(dt_s, angles(o)).first;
  }
  return it->second;
}

double maxError(const std::vector<JointVector<double>>& a, const std::vector<JointVector<double>>& b) {
  if (a.size() != b.size()) return INFINITY;
  double e = 0;
  for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, (a[i] - b[i]).cwiseAbs().maxCoeff());
  return e;
}

/// runScenario once per benchmark iteration, the rows to a sink that
/// keeps nothing (the loop's own cost): the last result and the totals.
struct ScenarioTiming {
  sim::ScenarioResult last;
  double simulated_s = 0, wall_s = 0, cpu_s = 0;
};

ScenarioTiming timeScenario(benchmark::State& st, const sim::ScenarioOptions& o) {
  ScenarioTiming tm;
  for (auto _ : st) {
    const auto start = std::chrono::steady_clock::now();
    const double cpu_start = threadCpuSeconds();
    tm.last = sim::runScenario(o, [](const sim::TraceRow& row) { benchmark::DoNotOptimize(row.theta); });
    tm.cpu_s += threadCpuSeconds() - cpu_start;
    tm.wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    tm.simulated_s += tm.last.simulated_time_s;
  }
  return tm;
}

/// Times runScenario (timeScenario()) and reports its counters.
void BM_closedLoop(benchmark::State& st, Integrator integrator, double rtol, double dt_s, int fixed_steps) {
  const sim::ScenarioOptions o = scenario(integrator, rtol, dt_s, fixed_steps);
  double max_err = 0;
  try {
    max_err = maxError(angles(o), tightRun(dt_s));
  } catch (const std::exception& e) {
    failBenchmark(st, e.what());
    return;
  }
  const ScenarioTiming tm = timeScenario(st, o);
  const sim::ScenarioResult& r = tm.last;
  const double samples = static_cast<double>(std::max(1L, r.stats.samples));
  st.counters["ms_per_sim_s"] = 1e3 * tm.wall_s / tm.simulated_s;
  // The thread's CPU time: on a shared machine the wall time also counts
  // the time other processes held the core.
  st.counters["cpu_ms_per_sim_s"] = 1e3 * tm.cpu_s / tm.simulated_s;
  st.counters["steps_per_sample"] = static_cast<double>(r.stats.steps) / samples;
  st.counters["rhs_per_sample"] = static_cast<double>(r.stats.rhs_evals) / samples;
  st.counters["err_test_fails"] = static_cast<double>(r.stats.error_test_failures);
  st.counters["max_err_rad"] = max_err;
  st.counters["rate_Hz"] = 1.0 / dt_s;
}

/// The same scenario as a plain CVODE program (bench_plain_cvode.cpp): the
/// yardstick of BM_closedLoop/cvode/rtol:1e-08 (same tolerances).
void BM_plainCvode(benchmark::State& st) {
  const double dt_s = 1e-3, duration_s = sim::ScenarioOptions{}.duration_s;
  PlainRun r;
  double wall_s = 0, cpu_s = 0;
  long runs = 0;
  try {
    for (auto _ : st) {
      const auto start = std::chrono::steady_clock::now();
      const double cpu_start = threadCpuSeconds();
      r = runPlainCvodeLoop(paperFit(), dt_s, duration_s);
      cpu_s += threadCpuSeconds() - cpu_start;
      wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ++runs;
    }
  } catch (const std::exception& e) {
    failBenchmark(st, e.what());
    return;
  }
  const double simulated_s = static_cast<double>(runs) * static_cast<double>(r.theta.size() - 1) * dt_s;
  st.counters["ms_per_sim_s"] = 1e3 * wall_s / simulated_s;
  st.counters["cpu_ms_per_sim_s"] = 1e3 * cpu_s / simulated_s;
  st.counters["steps_per_sample"] = static_cast<double>(r.steps) / static_cast<double>(r.theta.size() - 1);
  st.counters["rhs_per_sample"] = static_cast<double>(r.rhs_evals) / static_cast<double>(r.theta.size() - 1);
  st.counters["max_err_rad"] = maxError(r.theta, tightRun(dt_s));
}

/// The paper scenario without the fault and with N fixed ERK steps per
/// sample: the plant's own loop, which BM_batchedErk is measured against.
sim::ScenarioOptions noFaultScenario(int steps) {
  sim::ScenarioOptions o = scenario(Integrator::erk, 1e-8, 1e-3, steps);
  o.plant.fault.enabled = false;
  return o;
}

/// The plant's own fixed-step loop on the scenario without the fault.
void BM_ownErkNoFault(benchmark::State& st, int steps) {
  ScenarioTiming tm;
  try {
    tm = timeScenario(st, noFaultScenario(steps));
  } catch (const std::exception& e) {
    failBenchmark(st, e.what());
    return;
  }
  const double samples = static_cast<double>(std::max(1L, tm.last.stats.samples));
  st.counters["cpu_ms_per_run_sim_s"] = 1e3 * tm.cpu_s / tm.simulated_s;
  st.counters["steps_per_sample"] = static_cast<double>(tm.last.stats.steps) / samples;
  st.counters["rhs_per_sample"] = static_cast<double>(tm.last.stats.rhs_evals) / samples;
}

/// `runs` copies of the same scenario in one ERKStep instance
/// (bench_batched_erk.cpp). max_diff_rad: its first and last runs against
/// the own loop's trace (the same method and steps, so rounding only);
/// over 1e-9 rad fails the benchmark.
void BM_batchedErk(benchmark::State& st, int steps, int runs) {
  const double dt_s = 1e-3, duration_s = sim::ScenarioOptions{}.duration_s;
  BatchedRun r;
  double cpu_s = 0;
  long batches = 0;
  try {
    for (auto _ : st) {
      const double cpu_start = threadCpuSeconds();
      r = runBatchedErkLoop(paperFit(), dt_s, duration_s, runs, steps);
      cpu_s += threadCpuSeconds() - cpu_start;
      ++batches;
    }
  } catch (const std::exception& e) {
    failBenchmark(st, e.what());
    return;
  }
  const std::vector<JointVector<double>> own = angles(noFaultScenario(steps));
  const double diff = std::max(maxError(r.theta_first, own), maxError(r.theta_last, own));
  if (!(diff <= 1e-9)) {
    const std::string why = "the batched runs differ from the own loop by " + std::to_string(diff) + " rad";
    failBenchmark(st, why.c_str());
    return;
  }
  const double samples = static_cast<double>(r.theta_first.size() - 1);
  const double run_s = static_cast<double>(batches) * runs * samples * dt_s;
  st.counters["cpu_ms_per_run_sim_s"] = 1e3 * cpu_s / run_s;
  st.counters["steps_per_sample"] = static_cast<double>(r.steps) / samples;
  st.counters["rhs_per_sample"] = static_cast<double>(r.rhs_evals) / samples;
  st.counters["max_diff_rad"] = diff;
}

void registerAll() {
  benchmark::RegisterBenchmark("BM_plainCvode/rtol:1e-08/rate_Hz:1000", BM_plainCvode)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  const struct {
    const char* name;
    Integrator integrator;
  } integrators[] = {{"cvode", Integrator::cvode}, {"erk", Integrator::erk}};
  // Tolerances at the default 1 kHz.
  for (const auto& in : integrators) {
    for (double rtol : {1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
      char name[96];
      std::snprintf(name, sizeof name, "BM_closedLoop/%s/rtol:%.0e/rate_Hz:1000", in.name, rtol);
      benchmark::RegisterBenchmark(name, BM_closedLoop, in.integrator, rtol, 1e-3, 0)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
  // ERK with N fixed steps per sample (no error control; fingersmc's own
  // Dormand-Prince loop), at 1 kHz.
  for (int n : {4, 6, 7, 8, 10, 16}) {
    char name[96];
    std::snprintf(name, sizeof name, "BM_closedLoop/erk-fixed/steps:%d/rate_Hz:1000", n);
    benchmark::RegisterBenchmark(name, BM_closedLoop, Integrator::erk, 1e-8, 1e-3, n)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  // The exponential integrator with N steps per sample, at 1 kHz.
  for (int n : {1, 2, 3, 4, 6}) {
    char name[96];
    std::snprintf(name, sizeof name, "BM_closedLoop/etd/steps:%d/rate_Hz:1000", n);
    benchmark::RegisterBenchmark(name, BM_closedLoop, Integrator::etd, 1e-8, 1e-3, n)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  // Many runs in one ERKStep against the own loop, 7 fixed steps, no fault.
  benchmark::RegisterBenchmark("BM_ownErkNoFault/steps:7", BM_ownErkNoFault, 7)
      ->Unit(benchmark::kMillisecond);
  for (int runs : {1, 8, 64, 256}) {
    char name[96];
    std::snprintf(name, sizeof name, "BM_batchedErk/steps:7/runs:%d", runs);
    benchmark::RegisterBenchmark(name, BM_batchedErk, 7, runs)->Unit(benchmark::kMillisecond);
  }
  // The sampling-rate sweep at the default rtol 1e-8 (docs/figures/closed_loop_rate.png).
  for (const auto& in : integrators) {
    for (double rate : {250.0, 500.0, 1000.0, 2000.0, 5000.0, 10000.0}) {
      char name[96];
      std::snprintf(name, sizeof name, "BM_closedLoopRate/%s/rtol:1e-08/rate_Hz:%.0f", in.name, rate);
      benchmark::RegisterBenchmark(name, BM_closedLoop, in.integrator, 1e-8, 1.0 / rate, 0)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
}

}  // namespace
}  // namespace fingersmc::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  fingersmc::bench::addBuildContext();
  fingersmc::bench::registerAll();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return fingersmc::bench::anyBenchmarkFailed() ? 1 : 0;
}
