// SPDX-License-Identifier: BSD-3-Clause
// The exponential integrator of fingersmc (Integrator::etd: ETDRK4 with
// PlantOptions::etd_steps_per_sample fixed steps) against CVODE at rtol
// 1e-12 on every kind of scenario the sweep runs (the scenarios and the
// event replay of test_plant_erk_fixed.cpp), its fourth order, its cost in
// right-hand sides, the energy balance, and a finger so viscous that an
// explicit method of the same step diverges. The bounds and their reasons
// are above each test.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "support/plant_comparison.hpp"

namespace {

using fingersmc::JointState;
using fingersmc::JointVector;
using namespace fingersmc::sim;
using namespace fingersmc::test;

ScenarioOptions etd(ScenarioOptions o, int steps) {
  o.plant.integrator = Integrator::etd;
  o.plant.etd_steps_per_sample = steps;
  return o;
}

}  // namespace

// The bounds: 3 steps (the default), the sweep's 1e-7 deg (measured at most
// 1.2e-9 rad, with model mismatch and the stronger fault; 3.4e-10 rad on
// the paper scenario); 8 steps, 1e-10 rad (measured at most 4.5e-11 rad).
// Events: the same stick and slip counts as CVODE at rtol 1e-12; the
// times of a replay of its inputs against CVODE at rtol 1e-14 within the
// bounds of the ERK loops (breakaways 2e-12 s, stops 1e-10 s) at 32
// steps. The event time follows the error of th2', which converges at
// fourth order like the angles but from a larger constant: the worst stop
// is 4.0e-9 s off at 8 steps, 2.4e-10 s at 16 and 6.8e-12 s at 32
// (docs/performance.md, "The exponential integrator").
TEST_CASE("ETD matches CVODE on every scenario kind, events included") {
  for (const auto& [name, o] : scenarios()) {
    INFO(name);
    const ScenarioOptions ref_o = tight(o);
    const ScenarioResult ref = runScenario(ref_o);
    const ScenarioResult r = runScenario(etd(o, 3));
    CHECK(maxAngleDifference(ref, r) < kSweepBound_rad);
    CHECK(r.stats.adaptive_segments == 0);  // fingers that track: ETD throughout
    CHECK(r.stats.stick_events == ref.stats.stick_events);
    CHECK(r.stats.slip_events == ref.stats.slip_events);
    if (o.drive_through_tendons) CHECK(r.clipped_samples > 0);
    const ScenarioResult r8 = runScenario(etd(o, 8));
    CHECK(maxAngleDifference(ref, r8) < 1e-10);
    CHECK(r8.stats.stick_events == ref.stats.stick_events);
    CHECK(r8.stats.slip_events == ref.stats.slip_events);

    checkSameEvents(o, ref_o, ref, etd(o, 32).plant);
  }
}

TEST_CASE("ETD converges at fourth order, four right-hand sides per step, N steps per sample") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.plant.fault.enabled = false;
  const ScenarioResult ref = runScenario(tight(o));
  const ScenarioResult r2 = runScenario(etd(o, 2));
  const ScenarioResult r4 = runScenario(etd(o, 4));
  CHECK(r2.stats.steps == 2 * r2.stats.samples);
  CHECK(r4.stats.steps == 4 * r4.stats.samples);
  CHECK(r4.stats.rhs_evals == 4 * r4.stats.steps);  // no FSAL: N at the step's end is the next one's first
  CHECK(r4.stats.error_test_failures == 0);
  const double e2 = maxAngleDifference(ref, r2);
  const double e4 = maxAngleDifference(ref, r4);
  // Halving the step divides a fourth-order error by about 2^4 (measured
  // 15.8): more than 11, so a third-order method (8) fails.
  CHECK(e2 / e4 > 11.0);
}

// A finger thrown at 200-300 rad/s, as one that has lost its track under a
// strong fault: the Coriolis terms, which ETD takes explicitly, then
// change faster than the viscous mode decays, and the stepper hands the
// run to the adaptive Dormand-Prince loop. Against CVODE at rtol 1e-12
// after 20 samples: within 1e-9 rad, the default rtol's accuracy
// (measured 3.0e-11 rad; ETD's 3 steps per sample regardless were 2.6e-5
// rad off). The hand-over lasts the run: two seconds later, with the
// finger down to a few rad/s, the samples are still adaptive steps
// (Dormand-Prince: 6 right-hand sides per step, ETD 4). A reset gives the
// run back to ETD: the same run afterwards equals a fresh plant's to the
// bit.
TEST_CASE("ETD hands a flailing finger to the adaptive loop for the rest of the run") {
  PlantOptions po;
  po.fault.enabled = false;
  JointState<double> x0;
  x0.theta = JointVector<double>(0.3, 0.5, 0.4);
  x0.omega = JointVector<double>(300.0, -200.0, 250.0);
  const JointVector<double> u(1e-3, -5e-4, 2e-4);
  PlantOptions ref_o = po;
  ref_o.rtol = 1e-12;
  ref_o.atol = 1e-14;
  Plant ref(ref_o);
  ref.reset(x0, 0.0);
  PlantOptions etd_o = po;
  etd_o.integrator = Integrator::etd;
  Plant plant(etd_o);
  plant.reset(x0, 0.0);
  for (int k = 1; k <= 20; ++k) {
    ref.advance(k * 1e-3, u);
    plant.advance(k * 1e-3, u);
  }
  CHECK((ref.state().theta - plant.state().theta).cwiseAbs().maxCoeff() < 1e-9);
  // Two seconds on, the finger has slowed to the speeds of tracking.
  int k = 20;
  while (k < 2000) plant.advance(++k * 1e-3, u);
  CHECK(plant.state().omega.cwiseAbs().maxCoeff() < 2.0);
  const SolverStats before = plant.stats();
  for (int i = 0; i < 5; ++i) plant.advance(++k * 1e-3, u);
  const long steps = plant.stats().steps - before.steps;
  const long rhs = plant.stats().rhs_evals - before.rhs_evals;
  CHECK(steps > 0);
  CHECK(rhs >= 6 * steps);                        // still the adaptive loop
  CHECK(plant.stats().adaptive_segments > 1900);  // one per sample, but for the first few

  // After a reset: the run of a fresh plant, to the bit, on ETD's steps.
  JointState<double> rest;
  rest.theta = JointVector<double>(0.3, 0.5, 0.4);
  Plant fresh(etd_o);
  fresh.reset(rest, 0.0);
  plant.reset(rest, 0.0);
  for (int k = 1; k <= 20; ++k) {
    fresh.advance(k * 1e-3, u);
    plant.advance(k * 1e-3, u);
  }
  CHECK(plant.state().theta == fresh.state().theta);
  CHECK(plant.state().omega == fresh.state().omega);
  CHECK(plant.stats().steps == 3 * plant.stats().samples);
  CHECK(plant.stats().rhs_evals == 4 * plant.stats().steps);
  CHECK(plant.stats().adaptive_segments == 0);
}

// Without the hand-over, the plant stops at the first fast segment with a
// flag its caller can act on (finger_sweep redoes such a run), and a reset
// makes it usable again, on ETD's steps.
TEST_CASE("ETD without the hand-over stops at the first fast segment") {
  PlantOptions o;
  o.fault.enabled = false;
  o.integrator = Integrator::etd;
  o.etd_hand_over = false;
  const JointVector<double> u(1e-3, -5e-4, 2e-4);
  JointState<double> rest;
  rest.theta = JointVector<double>(0.3, 0.5, 0.4);
  Plant plant(o);
  plant.reset(rest, 0.0);
  for (int k = 1; k <= 5; ++k) plant.advance(k * 1e-3, u);  // a slow finger: ETD as usual
  JointState<double> fast = plant.state();
  fast.omega = JointVector<double>(300.0, -200.0, 250.0);
  plant.reset(fast, 5e-3);
  std::string flag;
  double t_fail = -1.0;
  try {
    plant.advance(6e-3, u);
  } catch (const SimulationError& e) {
    flag = e.flagName();
    t_fail = e.time_s();
  }
  CHECK(flag == "ETD_FAST_FINGER");
  CHECK(t_fail == 5e-3);  // the start of the segment it refused
  plant.reset(rest, 0.0);
  PlantOptions hand_over = o;
  hand_over.etd_hand_over = true;
  Plant fresh(hand_over);
  fresh.reset(rest, 0.0);
  for (int k = 1; k <= 20; ++k) {
    fresh.advance(k * 1e-3, u);
    plant.advance(k * 1e-3, u);
  }
  CHECK(plant.state().theta == fresh.state().theta);
  CHECK(plant.state().omega == fresh.state().omega);
  CHECK(plant.stats().adaptive_segments == 0);
}

// A finger 100 times as viscous as the paper's: the fast mode at about
// -3.6e5 1/s, 120 times the step of 3 per sample. The exponential step
// stays within 1e-8 rad of CVODE's BDF at rtol 1e-12 (measured 2.7e-9
// rad), while Dormand-Prince with 4 steps of the same kind leaves its
// stability region: a wrong linear part (a phi-function, the constrained
// A, the split) would behave as the explicit method does.
TEST_CASE("ETD: a finger 100 times as viscous, where explicit steps of the same length diverge") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.plant.params.viscous_Nms *= 100.0;
  o.duration_s = 0.3;
  ScenarioOptions ref_o = tight(o);
  ref_o.plant.cvode_method = CvodeMethod::bdf_newton;
  const ScenarioResult ref = runScenario(ref_o);
  const ScenarioResult r = runScenario(etd(o, 3));
  CHECK(maxAngleDifference(ref, r) < 1e-8);
  ScenarioOptions erk = o;
  erk.plant.integrator = Integrator::erk;
  erk.plant.erk_fixed_steps_per_sample = 4;
  bool diverged = false;
  try {
    diverged = !(maxAngleDifference(ref, runScenario(erk)) < 1.0);
  } catch (const SimulationError&) {
    diverged = true;
  }
  CHECK(diverged);
}
