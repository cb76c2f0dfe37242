// SPDX-License-Identifier: BSD-3-Clause
// fingersmc against Pinocchio and MuJoCo on the identical three-link finger,
// in one process. At start-up every peer must agree with
// fingersmc on M, C, G and the forward dynamics at many random states; a
// peer that disagrees is not timed, and the program exits non-zero.
//
//   fingersmc_bench_peers --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
//
// apps/benchmarks/ratios.py turns the JSON output into the ratio table of
// docs/performance.md.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_context.hpp"
#include "fingersmc/dynamics.hpp"
#include "input_pool.hpp"
#include "peer.hpp"

namespace fingersmc::bench {
namespace {

/// Relative difference |a - b| / max(|b|, floor), elementwise maximum.
template <class A, class B>
double relDiff(const A& a, const B& b, double floor) {
  return ((a - b).cwiseAbs().array() / b.cwiseAbs().array().max(floor)).maxCoeff();
}

/// Tolerance 1e-9 relative (with absolute floors of 1e-9 of each term's
/// typical size): both sides are double-precision evaluations of the same
/// equations by different algorithms (closed forms against recursive
/// spatial algebra), which agree to ~1e-14; 1e-9 leaves room for the
/// conditioning of M (about 1e4) and still catches any modelling
/// difference (a wrong inertia, axis or damping changes terms at 1e-3 or
/// more).
bool agrees(const Peer& peer, const Model<double>& model, int states) {
  std::string why;
  if (!peer.build(model, why)) {
    std::fprintf(stderr, "bench: %s: cannot build the finger: %s\n", peer.name, why.c_str());
    return false;
  }
  const auto pool = makeInputPool<double>(12345u);
  double worst[4] = {0, 0, 0, 0};
  const double tol = 1e-9;
  for (int k = 0; k < states; ++k) {
    const InputSample<double>& s = pool[static_cast<std::size_t>(k) & kPoolMask];
    const PeerTerms p = peer.terms(s.state.theta, s.state.omega, s.u_Nm);
    const Trig<double> t(s.state.theta);
    const JointMatrix<double> M = massMatrix(model, t);
    const JointVector<double> C = coriolisVector(model, t, s.state.omega);
    const JointVector<double> G = gravityVector(model, t);
    const JointVector<double> dd = forwardDynamics(model, s.state.theta, s.state.omega, s.u_Nm);
    const double e[4] = {relDiff(p.M, M, 1e-9 * M.cwiseAbs().maxCoeff()),
                         relDiff(p.C, C, 1e-9 * std::max(C.cwiseAbs().maxCoeff(), 1e-6)),
                         relDiff(p.G, G, 1e-9 * std::max(G.cwiseAbs().maxCoeff(), 1e-6)),
                         relDiff(p.dd, dd, 1e-9 * std::max(dd.cwiseAbs().maxCoeff(), 1.0))};
    for (int j = 0; j < 4; ++j) worst[j] = std::max(worst[j], e[j]);
  }
  std::printf("%s vs fingersmc at %d states: worst relative difference M %.2e, C %.2e, G %.2e, th'' %.2e\n",
              peer.name, states, worst[0], worst[1], worst[2], worst[3]);
  const bool ok = worst[0] <= tol && worst[1] <= tol && worst[2] <= tol && worst[3] <= tol;
  if (!ok)
    std::fprintf(stderr, "bench: %s disagrees with fingersmc (tolerance %.0e); not timing it\n", peer.name,
                 tol);
  return ok;
}

// fingersmc's side of each comparison, in the same process as the peers.

void BM_fingersmc_massMatrix(benchmark::State& st) {
  const Model<double> model;
  const auto pool = makeInputPool<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    const JointMatrix<double> M = massMatrix(model, Trig<double>(pool[i++ & kPoolMask].state.theta));
    benchmark::DoNotOptimize(M);
  }
}

/// C + G: the counterpart of Pinocchio's nonLinearEffects (plus viscous).
void BM_fingersmc_coriolisPlusGravity(benchmark::State& st) {
  const Model<double> model;
  const auto pool = makeInputPool<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<double>& s = pool[i++ & kPoolMask];
    const Trig<double> t(s.state.theta);
    const JointVector<double> cg = coriolisVector(model, t, s.state.omega) + gravityVector(model, t);
    benchmark::DoNotOptimize(cg);
  }
}

/// The counterpart of rnea.
void BM_fingersmc_inverseDynamics(benchmark::State& st) {
  const Model<double> model;
  const auto pool = makeInputPool<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<double>& s = pool[i++ & kPoolMask];
    const JointVector<double> u = inverseDynamics(model, s.state.theta, s.state.omega, s.ref.alpha);
    benchmark::DoNotOptimize(u);
  }
}

/// The counterpart of aba and mj_forward.
void BM_fingersmc_forwardDynamics(benchmark::State& st) {
  const Model<double> model;
  const auto pool = makeInputPool<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<double>& s = pool[i++ & kPoolMask];
    const JointVector<double> a = forwardDynamics(model, s.state.theta, s.state.omega, s.u_Nm);
    benchmark::DoNotOptimize(a);
  }
}

/// One classical RK4 step of 1 ms with u held: the counterpart of mj_step
/// with MuJoCo's RK4 integrator.
void BM_fingersmc_rk4Step(benchmark::State& st) {
  const Model<double> model;
  const auto pool = makeInputPool<double>();
  const double h = 1e-3;
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<double>& s = pool[i++ & kPoolMask];
    const JointVector<double>&th = s.state.theta, &om = s.state.omega, &u = s.u_Nm;
    const JointVector<double> a1 = forwardDynamics(model, th, om, u);
    const JointVector<double> v2 = om + 0.5 * h * a1;
    const JointVector<double> a2 = forwardDynamics(model, th + 0.5 * h * om, v2, u);
    const JointVector<double> v3 = om + 0.5 * h * a2;
    const JointVector<double> a3 = forwardDynamics(model, th + 0.5 * h * v2, v3, u);
    const JointVector<double> v4 = om + h * a3;
    const JointVector<double> a4 = forwardDynamics(model, th + h * v3, v4, u);
    const JointVector<double> th1 = th + (h / 6.0) * (om + 2.0 * v2 + 2.0 * v3 + v4);
    const JointVector<double> om1 = om + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
    benchmark::DoNotOptimize(th1);
    benchmark::DoNotOptimize(om1);
  }
}

}  // namespace
}  // namespace fingersmc::bench

int main(int argc, char** argv) {
  using namespace fingersmc::bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  addBuildContext();
  const fingersmc::Model<double> model;
  std::vector<Peer> peers;
#if defined(FINGERSMC_BENCH_HAVE_PINOCCHIO)
  peers.push_back(pinocchioPeer());
#endif
#if defined(FINGERSMC_BENCH_HAVE_MUJOCO)
  peers.push_back(mujocoPeer());
#endif
  if (peers.empty()) {
    std::fprintf(stderr, "bench: built without any peer (configure with -DFINGERSMC_BENCH_PEERS=ON)\n");
    return 2;
  }
  bool all_agree = true;
  std::vector<std::string> timed;
  for (const Peer& p : peers) {
    if (agrees(p, model, 1000)) {
      p.registerBenchmarks();
      timed.emplace_back(p.name);
    } else {
      all_agree = false;
    }
  }
  addPeerContext(timed);
  benchmark::RegisterBenchmark("BM_fingersmc_massMatrix", BM_fingersmc_massMatrix);
  benchmark::RegisterBenchmark("BM_fingersmc_coriolisPlusGravity", BM_fingersmc_coriolisPlusGravity);
  benchmark::RegisterBenchmark("BM_fingersmc_inverseDynamics", BM_fingersmc_inverseDynamics);
  benchmark::RegisterBenchmark("BM_fingersmc_forwardDynamics", BM_fingersmc_forwardDynamics);
  benchmark::RegisterBenchmark("BM_fingersmc_rk4Step", BM_fingersmc_rk4Step);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return all_agree ? 0 : 1;
}
