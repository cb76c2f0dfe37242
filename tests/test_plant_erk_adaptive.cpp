// SPDX-License-Identifier: BSD-3-Clause
// The adaptive Dormand-Prince loop of fingersmc (Integrator::erk with
// PlantOptions::erk_fixed_steps_per_sample = 0) against CVODE at rtol
// 1e-12 on every kind of scenario the sweep runs (the scenarios and the
// event replay of test_plant_erk_fixed.cpp), the error falling with rtol,
// and the step carried from one sample to the next. The bounds and their
// reasons are above each test.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "support/plant_comparison.hpp"

namespace {

using fingersmc::JointState;
using fingersmc::JointVector;
using namespace fingersmc::sim;
using namespace fingersmc::test;

ScenarioOptions adaptiveErk(ScenarioOptions o, double rtol, bool carry_step = true) {
  o.plant.integrator = Integrator::erk;
  o.plant.erk_fixed_steps_per_sample = 0;
  o.plant.rtol = rtol;
  o.plant.erk_step_hint = carry_step;
  return o;
}

}  // namespace

// The bounds: at rtol 1e-10 every angle within 1e-10 rad of CVODE at rtol
// 1e-12 (measured at most 6.5e-11 rad over these scenarios); at rtol 1e-9
// (the sweep's setting) within the sweep's 1e-7 deg (measured 1.8e-10 rad).
// Events: the same stick and slip counts as the tight run; the times of a
// replay of its inputs against CVODE at rtol 1e-14 within the bounds of
// the fixed-step loop (breakaways 2e-12 s, stops of the sliding PIP 1e-10
// s, ill-conditioned as there; the replays here have stops only, measured
// at most 1.3e-11 s at rtol 1e-10): the event is located on the step's
// discrete solution in either mode, so only the step's own error enters,
// and a step is about 1e-4 s, so an event placed at a step's end fails.
TEST_CASE("adaptive ERK matches CVODE on every scenario kind, events included") {
  for (const auto& [name, o] : scenarios()) {
    INFO(name);
    const ScenarioOptions ref_o = tight(o);
    const ScenarioResult ref = runScenario(ref_o);
    const ScenarioResult r = runScenario(adaptiveErk(o, 1e-10));
    CHECK(maxAngleDifference(ref, r) < 1e-10);
    CHECK(r.stats.stick_events == ref.stats.stick_events);
    CHECK(r.stats.slip_events == ref.stats.slip_events);
    if (o.drive_through_tendons) CHECK(r.clipped_samples > 0);
    const ScenarioResult r9 = runScenario(adaptiveErk(o, 1e-9));
    CHECK(maxAngleDifference(ref, r9) < kSweepBound_rad);
    CHECK(r9.stats.stick_events == ref.stats.stick_events);
    CHECK(r9.stats.slip_events == ref.stats.slip_events);

    checkSameEvents(o, ref_o, ref, adaptiveErk(o, 1e-10).plant);
  }
}

// Tolerance proportionality: the global error of an error-per-step
// controller falls about in proportion to rtol. Two decades of rtol must
// give at least one decade of error (measured 110x and 16x on the paper
// scenario), so an estimate that does not measure the step's error (a
// wrong weight, a stage left out, the norm without rtol) fails.
TEST_CASE("adaptive ERK: the error falls with rtol") {
  ScenarioOptions o = defaultScenario(paperReference());
  const ScenarioResult ref = runScenario(tight(o));
  const double e6 = maxAngleDifference(ref, runScenario(adaptiveErk(o, 1e-6)));
  const double e8 = maxAngleDifference(ref, runScenario(adaptiveErk(o, 1e-8)));
  const double e10 = maxAngleDifference(ref, runScenario(adaptiveErk(o, 1e-10)));
  CHECK(e6 / e8 > 10.0);
  CHECK(e8 / e10 > 10.0);
  CHECK(e6 < 1e-7);
  CHECK(e10 < 1e-10);
}

// The step carries over: each segment starts with the step the controller
// proposed after the first step of the last one, capped to the sample.
// The input's jump at a sample excites the fast viscous mode, so the step
// a sample ends with is too long for the next start (carried instead, it
// was rejected at nearly every sample: 951 rejections on the fault-free
// run), and a restart from a first guess at every sample (the carry
// switched off, as ARKODE restarted) is rejected more often still (1349);
// the step after the last start is rejected almost never (3 at rtol 1e-8),
// at nearly equal accepted steps (8451, 8469). Fewer than 1/20 of the
// fresh restart's rejections, and at most 90 % of its right-hand sides
// (measured 86 %; the end-of-sample carry gave 96 %), so a carry lost in
// restart() or taken from the segment's end fails. FSAL: exactly six
// right-hand sides per step tried, plus one at every restart (the input
// changes there), so a lost FSAL stage fails.
TEST_CASE("adaptive ERK carries its step from sample to sample, FSAL kept") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.plant.fault.enabled = false;
  const SolverStats s = runScenario(adaptiveErk(o, 1e-8)).stats;
  const SolverStats fresh = runScenario(adaptiveErk(o, 1e-8, false)).stats;
  CHECK(s.rhs_evals == 6 * (s.steps + s.error_test_failures) + s.restarts);
  CHECK(fresh.rhs_evals == 6 * (fresh.steps + fresh.error_test_failures) + fresh.restarts);
  CHECK(20 * s.error_test_failures < fresh.error_test_failures);
  CHECK(s.steps <= fresh.steps + fresh.steps / 100);
  CHECK(10 * s.rhs_evals <= 9 * fresh.rhs_evals);
}

// The stuck phase and the breakaway under a torque ramp (the holding
// torque reaches mu with a jump of the input, at a sample): on the same
// sample as CVODE at rtol 1e-14.
TEST_CASE("adaptive ERK: the stuck PIP keeps th2' exactly 0 and breaks away when CVODE does") {
  double t_slide[2] = {0.0, 0.0};
  for (int i = 0; i < 2; ++i) {
    PlantOptions po;
    po.fault.time_s = 0.0;
    po.fault.mu_Nm = 2e-2;
    po.integrator = i == 0 ? Integrator::cvode : Integrator::erk;
    po.rtol = i == 0 ? 1e-14 : 1e-10;
    po.atol = po.rtol * 1e-2;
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
    for (int k = 51; k <= 400 && plant.phase() != PipPhase::sliding; ++k)
      plant.advance(k * 1e-3, g + JointVector<double>(2e-4, 1e-4 + 1e-4 * (k - 50), 5e-5));
    CHECK(plant.phase() == PipPhase::sliding);
    CHECK(plant.stats().slip_events == 1);
    t_slide[i] = plant.time();
  }
  CHECK(t_slide[1] == t_slide[0]);
}

TEST_CASE("adaptive ERK: a diverging plant and too little work allowed are SimulationErrors") {
  PlantOptions po;
  po.integrator = Integrator::erk;
  Plant plant(po);
  plant.reset(JointState<double>{}, 0.0);
  CHECK_THROWS_AS(plant.advance(1e-3, JointVector<double>::Constant(1e300)), SimulationError);
  po.max_steps_per_sample = 2;
  Plant short_of_steps(po);
  short_of_steps.reset(JointState<double>{}, 0.0);
  try {
    short_of_steps.advance(1e-3, JointVector<double>::Constant(1e-2));
    FAIL("expected a SimulationError");
  } catch (const SimulationError& e) {
    CHECK(e.flagName() == "RK_TOO_MUCH_WORK");
  }
}
