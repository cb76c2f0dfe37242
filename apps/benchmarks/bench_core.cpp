// SPDX-License-Identifier: BSD-3-Clause
// Google Benchmark suite of the header-only core: dynamics (spec 3), tendon
// map and allocation (spec 4), the sliding-mode controller's step (spec 5)
// and the polynomial reference (spec 6), in double and float.
//
// Every benchmark cycles through a pool of 1024 varied inputs
// (input_pool.hpp) and passes its result to benchmark::DoNotOptimize, so
// the compiler can neither fold the input nor drop the work. Run with
//   fingersmc_bench_core --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// and quote the medians (docs/performance.md). With --calls=NAME (no
// benchmark runs) it calls one hot function 100,000 times through an
// out-of-line wrapper instead, for an instruction count under
//   valgrind --tool=callgrind fingersmc_bench_core --calls=step/float
// (the wrapper's inclusive count / 100,000; docs/performance.md).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "bench_context.hpp"
#include "fingersmc/dynamics.hpp"
#include "fingersmc/reference.hpp"
#include "fingersmc/sliding_mode.hpp"
#include "fingersmc/tendons.hpp"
#include "input_pool.hpp"
#include "sincos_check.hpp"

namespace fingersmc::bench {
namespace {

/// The three sin/cos pairs and the addition theorems: the floor of every
/// configuration-dependent quantity.
template <class Scalar>
void BM_trig(benchmark::State& st) {
  const auto pool = makeInputPool<Scalar>();
  std::size_t i = 0;
  for (auto _ : st) {
    const Trig<Scalar> t(pool[i++ & kPoolMask].state.theta);
    benchmark::DoNotOptimize(t);
  }
}

/// The same six values from std::sin/std::cos (glibc fuses each pair into
/// one sincos call): the baseline of the inline kernel, in the same run.
template <class Scalar>
void BM_trigStd(benchmark::State& st) {
  const auto pool = makeInputPool<Scalar>();
  std::size_t i = 0;
  for (auto _ : st) {
    const JointVector<Scalar>& th = pool[i++ & kPoolMask].state.theta;
    Scalar v[6];
    for (int j = 0; j < kJoints; ++j) {
      v[2 * j] = std::sin(th(j));
      v[2 * j + 1] = std::cos(th(j));
    }
    benchmark::DoNotOptimize(v);
  }
}

template <class Scalar>
void BM_massMatrix(benchmark::State& st) {
  const Model<Scalar> model;
  const auto pool = makeInputPool<Scalar>();
  std::size_t i = 0;
  for (auto _ : st) {
    const JointMatrix<Scalar> M = massMatrix(model, Trig<Scalar>(pool[i++ & kPoolMask].state.theta));
    benchmark::DoNotOptimize(M);
  }
}

/// C + G: Coriolis, centrifugal, viscous and gravity torques, one Trig.
template <class Scalar>
void BM_coriolisPlusGravity(benchmark::State& st) {
  const Model<Scalar> model;
  const auto pool = makeInputPool<Scalar>();
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<Scalar>& s = pool[i++ & kPoolMask];
    const Trig<Scalar> t(s.state.theta);
    const JointVector<Scalar> cg = coriolisVector(model, t, s.state.omega) + gravityVector(model, t);
    benchmark::DoNotOptimize(cg);
  }
}

template <class Scalar>
void BM_forwardDynamics(benchmark::State& st) {
  const Model<Scalar> model;
  const auto pool = makeInputPool<Scalar>();
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<Scalar>& s = pool[i++ & kPoolMask];
    const JointVector<Scalar> a = forwardDynamics(model, s.state.theta, s.state.omega, s.u_Nm);
    benchmark::DoNotOptimize(a);
  }
}

template <class Scalar>
void BM_inverseDynamics(benchmark::State& st) {
  const Model<Scalar> model;
  const auto pool = makeInputPool<Scalar>();
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<Scalar>& s = pool[i++ & kPoolMask];
    const JointVector<Scalar> u = inverseDynamics(model, s.state.theta, s.state.omega, s.ref.alpha);
    benchmark::DoNotOptimize(u);
  }
}

/// R(th) for the flexors and extensors (Trig included).
template <class Scalar>
void BM_tendonMap(benchmark::State& st) {
  const Model<Scalar> model;
  const auto pool = makeInputPool<Scalar>();
  std::size_t i = 0;
  for (auto _ : st) {
    const TendonMap<Scalar> R = tendonMap(model, Trig<Scalar>(pool[i++ & kPoolMask].state.theta));
    benchmark::DoNotOptimize(R);
  }
}

/// The pull-only allocation alone, on precomputed maps. The torques have
/// random signs, so the flexor/extensor choice is unpredictable (a worst
/// case: in a smooth closed loop it rarely changes).
template <class Scalar>
void BM_allocateTendonForces(benchmark::State& st) {
  const Model<Scalar> model;
  const auto pool = makeInputPool<Scalar>();
  std::vector<TendonMap<Scalar>> maps;
  maps.reserve(kPoolSize);
  for (const InputSample<Scalar>& s : pool) maps.push_back(tendonMap(model, Trig<Scalar>(s.state.theta)));
  const AllocationOptions<Scalar> options;
  TendonForces<Scalar> forces;
  std::size_t i = 0;
  for (auto _ : st) {
    const std::size_t k = i++ & kPoolMask;
    const Status status = allocateTendonForces(maps[k], pool[k].u_Nm, options, forces);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(forces);
  }
}

/// Trig, R(th) and the allocation: what a firmware loop pays to turn a
/// torque into tendon forces.
template <class Scalar>
void BM_tendonMapAndAllocation(benchmark::State& st) {
  const Model<Scalar> model;
  const auto pool = makeInputPool<Scalar>();
  const AllocationOptions<Scalar> options;
  TendonForces<Scalar> forces;
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<Scalar>& s = pool[i++ & kPoolMask];
    const Status status =
        allocateTendonForces(tendonMap(model, Trig<Scalar>(s.state.theta)), s.u_Nm, options, forces);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(forces);
  }
}

/// SlidingModeController::step(): sigma, the filter and M(th) Gamma sigma
/// (paper eqs. (5), (15), (16)), with the safety checks.
template <class Scalar>
void BM_controllerStep(benchmark::State& st) {
  const auto pool = makeInputPool<Scalar>();
  SlidingModeController<Scalar> controller;
  controller.reset(pool[0].state.theta);
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<Scalar>& s = pool[i++ & kPoolMask];
    const JointVector<Scalar> u = controller.step(s.state, s.ref);
    benchmark::DoNotOptimize(u);
  }
  if (controller.faultCount() != 0) failBenchmark(st, "the controller faulted on the pool");
}

/// step() that also allocates the six tendon forces, sharing Trig between
/// M(th) and R(th).
template <class Scalar>
void BM_controllerStepWithForces(benchmark::State& st) {
  const auto pool = makeInputPool<Scalar>();
  SlidingModeController<Scalar> controller;
  controller.reset(pool[0].state.theta);
  TendonForces<Scalar> forces;
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<Scalar>& s = pool[i++ & kPoolMask];
    const JointVector<Scalar> u = controller.step(s.state, s.ref, forces);
    benchmark::DoNotOptimize(u);
    benchmark::DoNotOptimize(forces);
  }
  if (controller.faultCount() != 0) failBenchmark(st, "the controller faulted on the pool");
}

/// A sixth-order reference (spec 6) on [0, 0.96] s. Its coefficients are of
/// the default fit's size; the evaluation's cost does not depend on them.
template <class Scalar>
PolynomialReference<Scalar> makeReference() {
  PolynomialReference<Scalar> r;
  r.order = 6;
  r.t_begin_s = Scalar(0);
  r.t_end_s = Scalar(0.96);
  r.t_mid_s = Scalar(0.48);
  r.half_span_s = Scalar(0.48);
  const double c[kJoints][7] = {{0.62, 0.41, -0.12, 0.05, 0.03, -0.02, 0.01},
                                {0.85, 0.66, -0.21, 0.09, 0.04, -0.03, 0.02},
                                {0.47, 0.38, -0.15, 0.06, 0.02, -0.01, 0.01}};
  for (std::size_t i = 0; i < static_cast<std::size_t>(kJoints); ++i)
    for (std::size_t j = 0; j < 7; ++j) r.coeffs[i][j] = static_cast<Scalar>(c[i][j]);
  return r;
}

template <class Scalar>
void BM_referenceEvaluate(benchmark::State& st) {
  const PolynomialReference<Scalar> ref = makeReference<Scalar>();
  const auto pool = makeInputPool<Scalar>();
  std::size_t i = 0;
  for (auto _ : st) {
    const ReferenceSample<Scalar> r = ref.evaluate(pool[i++ & kPoolMask].t_s);
    benchmark::DoNotOptimize(r);
  }
}

BENCHMARK_TEMPLATE(BM_trig, double);
BENCHMARK_TEMPLATE(BM_trig, float);
BENCHMARK_TEMPLATE(BM_trigStd, double);
BENCHMARK_TEMPLATE(BM_trigStd, float);
BENCHMARK_TEMPLATE(BM_massMatrix, double);
BENCHMARK_TEMPLATE(BM_massMatrix, float);
BENCHMARK_TEMPLATE(BM_coriolisPlusGravity, double);
BENCHMARK_TEMPLATE(BM_coriolisPlusGravity, float);
BENCHMARK_TEMPLATE(BM_forwardDynamics, double);
BENCHMARK_TEMPLATE(BM_forwardDynamics, float);
BENCHMARK_TEMPLATE(BM_inverseDynamics, double);
BENCHMARK_TEMPLATE(BM_inverseDynamics, float);
BENCHMARK_TEMPLATE(BM_tendonMap, double);
BENCHMARK_TEMPLATE(BM_tendonMap, float);
BENCHMARK_TEMPLATE(BM_allocateTendonForces, double);
BENCHMARK_TEMPLATE(BM_allocateTendonForces, float);
BENCHMARK_TEMPLATE(BM_tendonMapAndAllocation, double);
BENCHMARK_TEMPLATE(BM_tendonMapAndAllocation, float);
BENCHMARK_TEMPLATE(BM_controllerStep, double);
BENCHMARK_TEMPLATE(BM_controllerStep, float);
BENCHMARK_TEMPLATE(BM_controllerStepWithForces, double);
BENCHMARK_TEMPLATE(BM_controllerStepWithForces, float);
BENCHMARK_TEMPLATE(BM_referenceEvaluate, double);
BENCHMARK_TEMPLATE(BM_referenceEvaluate, float);

// --calls=NAME: one function behind an out-of-line wrapper (callOnce*), so
// that callgrind attributes its instructions and counts its calls.
constexpr long kCalls = 100000;

template <class Scalar>
__attribute__((noinline)) JointVector<Scalar> callOnceStep(SlidingModeController<Scalar>& c,
                                                           const InputSample<Scalar>& s) {
  return c.step(s.state, s.ref);
}

template <class Scalar>
__attribute__((noinline)) JointVector<Scalar> callOnceForwardDynamics(const Model<Scalar>& m,
                                                                      const InputSample<Scalar>& s) {
  return forwardDynamics(m, s.state.theta, s.state.omega, s.u_Nm);
}

template <class Scalar>
__attribute__((noinline)) Trig<Scalar> callOnceTrig(const InputSample<Scalar>& s) {
  return Trig<Scalar>(s.state.theta);
}

template <class Scalar>
bool runCalls(const char* what) {
  const auto pool = makeInputPool<Scalar>();
  SlidingModeController<Scalar> c;
  c.reset(pool[0].state.theta);
  const Model<Scalar> m;
  Scalar sum = 0;
  for (long i = 0; i < kCalls; ++i) {
    const InputSample<Scalar>& s = pool[static_cast<std::size_t>(i) & kPoolMask];
    if (std::strcmp(what, "step") == 0) {
      sum += callOnceStep(c, s)(0);
    } else if (std::strcmp(what, "forwardDynamics") == 0) {
      sum += callOnceForwardDynamics(m, s)(0);
    } else if (std::strcmp(what, "trig") == 0) {
      sum += callOnceTrig(s).s123;
    } else {
      return false;
    }
  }
  benchmark::DoNotOptimize(sum);
  return c.faultCount() == 0;
}

/// Runs --calls=NAME/TYPE (NAME step, forwardDynamics or trig; TYPE
/// double or float); false for another name or a controller fault.
bool runCalls(const char* arg) {
  const char* slash = std::strchr(arg, '/');
  if (slash == nullptr) return false;
  const std::string name(arg, slash);
  if (std::strcmp(slash + 1, "double") == 0) return runCalls<double>(name.c_str());
  if (std::strcmp(slash + 1, "float") == 0) return runCalls<float>(name.c_str());
  return false;
}

}  // namespace
}  // namespace fingersmc::bench

int main(int argc, char** argv) {
  constexpr const char* kCallsFlag = "--calls=";
  if (argc == 2 && std::strncmp(argv[1], kCallsFlag, std::strlen(kCallsFlag)) == 0) {
    if (fingersmc::bench::runCalls(argv[1] + std::strlen(kCallsFlag))) return 0;
    std::fprintf(
        stderr,
        "fingersmc_bench_core: --calls=%s: expected step, forwardDynamics or trig, /double or /float\n",
        argv[1] + std::strlen(kCallsFlag));
    return 2;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  if (!fingersmc::bench::sinCosKernelAgrees()) return 1;
  fingersmc::bench::addBuildContext();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return fingersmc::bench::anyBenchmarkFailed() ? 1 : 0;
}
