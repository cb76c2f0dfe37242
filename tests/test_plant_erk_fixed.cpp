// SPDX-License-Identifier: BSD-3-Clause
// The fixed-step Dormand-Prince loop of fingersmc (Integrator::erk with
// PlantOptions::erk_fixed_steps_per_sample = N > 0) against CVODE on
// every kind of scenario the sweep runs: with the fault (also switching on
// inside a sample), without it, with model error, sensor noise and tendon
// force limits that clip. The closed-loop angles are compared row by row
// with CVODE at rtol 1e-12; the stick/slip event times by replaying that
// run's plant inputs into a plant of each integrator (the same inputs, so
// the events are comparable one by one), against CVODE at its tightest,
// rtol 1e-14. The bounds and their reasons are above the first test.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "support/plant_comparison.hpp"

namespace {

using fingersmc::JointState;
using fingersmc::JointVector;
using namespace fingersmc::sim;
using namespace fingersmc::test;

ScenarioOptions fixedErk(ScenarioOptions o, int steps) {
  o.plant.integrator = Integrator::erk;
  o.plant.erk_fixed_steps_per_sample = steps;
  return o;
}

constexpr int kSteps = 16;

}  // namespace

// The bounds: 16 steps, 1e-9 rad (the accuracy class of the adaptive
// integrators at their default rtol; measured at most 3.8e-11 rad over
// these scenarios). 10 steps, the sweep's 1e-7 deg (measured at most
// 9.5e-10 rad); 7 steps meet it except with the sweep-style force limits
// and model error (8.6e-9 rad there, CVODE at rtol 1e-8 1.2e-8 rad:
// docs/performance.md). Events: the same stick and slip counts as CVODE
// at rtol 1e-12; the times of a replay of that run's inputs against CVODE
// at rtol 1e-14: breakaways within 2e-12 s (well conditioned; measured
// 8.4e-13 s), stops of the sliding PIP within 1e-10 s (ill-conditioned:
// th2'' is small where th2' reaches zero, and CVODE at rtol 1e-12 is
// itself 1.1e-10 s away; measured at most 4.7e-11 s). A step is 6e-5 s,
// so an event placed at a step's end, or found one step late, fails.
TEST_CASE("fixed-step ERK matches CVODE on every scenario kind, events included") {
  for (const auto& [name, o] : scenarios()) {
    INFO(name);
    const ScenarioOptions ref_o = tight(o);
    const ScenarioResult ref = runScenario(ref_o);
    const ScenarioResult r = runScenario(fixedErk(o, kSteps));
    CHECK(maxAngleDifference(ref, r) < 1e-9);
    // Every sample takes N steps; the segments cut by t_fault and by the
    // events add one each.
    CHECK(r.stats.steps >= kSteps * r.stats.samples);
    CHECK(r.stats.steps <= kSteps * r.stats.samples + r.stats.root_events + 2);
    CHECK(r.stats.error_test_failures == 0);
    CHECK(r.stats.stick_events == ref.stats.stick_events);
    CHECK(r.stats.slip_events == ref.stats.slip_events);
    if (o.drive_through_tendons) CHECK(r.clipped_samples > 0);
    const ScenarioResult r10 = runScenario(fixedErk(o, 10));
    CHECK(maxAngleDifference(ref, r10) < kSweepBound_rad);
    CHECK(r10.stats.stick_events == ref.stats.stick_events);
    CHECK(r10.stats.slip_events == ref.stats.slip_events);

    checkSameEvents(o, ref_o, ref, fixedErk(o, kSteps).plant);
  }
}

TEST_CASE("fixed-step ERK converges at fifth order and takes exactly N steps per sample without events") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.plant.fault.enabled = false;
  const ScenarioResult ref = runScenario(tight(o));
  const ScenarioResult r4 = runScenario(fixedErk(o, 4));
  const ScenarioResult r8 = runScenario(fixedErk(o, 8));
  CHECK(r4.stats.steps == 4 * r4.stats.samples);
  CHECK(r8.stats.steps == 8 * r8.stats.samples);
  // Dormand-Prince 5(4) is FSAL: 6 right-hand sides per step, 7 on the
  // first step of each sample (the plant restarts there).
  CHECK(r8.stats.rhs_evals == 6 * r8.stats.steps + r8.stats.samples);
  const double e4 = maxAngleDifference(ref, r4);
  const double e8 = maxAngleDifference(ref, r8);
  // Halving the step divides a fifth-order error by about 2^5: at least
  // 16, so a lower-order method (a wrong coefficient, a lost stage) fails.
  CHECK(e4 / e8 > 16.0);
}

TEST_CASE("fixed-step ERK: the stuck PIP keeps th2' exactly 0 and breaks away as CVODE does") {
  PlantOptions po;
  po.fault.time_s = 0.0;
  po.fault.mu_Nm = 2e-2;
  for (int steps : {-1, 8}) {  // -1: CVODE
    po.integrator = steps > 0 ? Integrator::erk : Integrator::cvode;
    po.erk_fixed_steps_per_sample = std::max(steps, 0);
    Plant plant(po);
    JointState<double> x;
    x.theta = JointVector<double>(0.3, 0.5, 0.4);
    plant.reset(x, 0.0);
    const JointVector<double> g =
        fingersmc::gravityVector(fingersmc::Model<double>(po.params), fingersmc::Trig<double>(x.theta));
    for (int k = 1; k <= 50; ++k) {
      plant.advance(k * 1e-3, g + JointVector<double>(2e-4, 1e-4, 5e-5));
      REQUIRE(plant.stuck());
      CHECK(plant.state().omega(1) == 0.0);
    }
    // A torque ramp on the PIP: the holding torque reaches mu inside a sample.
    bool slid = false;
    for (int k = 51; k <= 400 && !slid; ++k) {
      plant.advance(k * 1e-3, g + JointVector<double>(2e-4, 1e-4 + 1e-4 * (k - 50), 5e-5));
      slid = plant.phase() == PipPhase::sliding;
    }
    CHECK(slid);
    CHECK(plant.stats().slip_events == 1);
  }
}

TEST_CASE("fixed-step ERK: a diverging plant is a SimulationError; bad step counts are refused") {
  PlantOptions po;
  po.integrator = Integrator::erk;
  po.erk_fixed_steps_per_sample = 8;
  Plant plant(po);
  plant.reset(JointState<double>{}, 0.0);
  CHECK_THROWS_AS(plant.advance(1e-3, JointVector<double>::Constant(1e300)), SimulationError);
  for (int bad : {-1, 100001}) {
    po.erk_fixed_steps_per_sample = bad;
    CHECK(describe(PlantOptions::validate(po)).find("erk_fixed_steps_per_sample") != std::string::npos);
  }
  po.erk_fixed_steps_per_sample = 8;
  CHECK(PlantOptions::validate(po).ok());
  po.max_steps_per_sample = 7;  // fewer than the 8 steps of every sample
  CHECK(describe(PlantOptions::validate(po)).find("erk_fixed_steps_per_sample") != std::string::npos);
}
