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
#include <variant>
#include <vector>

#include "fingersmc/dynamics.hpp"
#include "fingersmc/sim/plant.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "fingersmc/tendons.hpp"
#include "support/paper_reference.hpp"

namespace {

using fingersmc::JointState;
using fingersmc::JointVector;
using namespace fingersmc::sim;

using fingersmc::test::paperReference;

ScenarioOptions tight(ScenarioOptions o, double rtol = 1e-12) {
  o.plant.integrator = Integrator::cvode;
  o.plant.rtol = rtol;
  o.plant.atol = rtol * 1e-2;
  return o;
}

ScenarioOptions fixedErk(ScenarioOptions o, int steps) {
  o.plant.integrator = Integrator::erk;
  o.plant.erk_fixed_steps_per_sample = steps;
  return o;
}

double maxAngleDifference(const ScenarioResult& a, const ScenarioResult& b) {
  REQUIRE(a.rows.size() == b.rows.size());
  double d = 0;
  for (std::size_t k = 0; k < a.rows.size(); ++k)
    d = std::max(d, (a.rows[k].theta - b.rows[k].theta).cwiseAbs().maxCoeff());
  return d;
}

/// The joint torques the plant received on each sample of a run (as
/// runScenario computes them: u, or R(th_k) F_k through the tendons).
std::vector<JointVector<double>> plantInputs(const ScenarioOptions& o, const ScenarioResult& r) {
  const fingersmc::Model<double> m(o.plant.params);
  std::vector<JointVector<double>> in;
  for (const TraceRow& row : r.rows) {
    const fingersmc::Trig<double> trig(row.theta);
    in.push_back(o.drive_through_tendons ? fingersmc::tendonMap(m, trig).jointTorques(row.forces) : row.u);
  }
  return in;
}

/// One located event: its time and whether it was a breakaway (the stuck
/// PIP starting to slide) rather than a stop of the sliding PIP.
struct Event {
  double t_s;
  bool breakaway;
};

/// The events of a plant driven by `inputs` from the run's start (the
/// last event of each sample: samples have at most one here).
std::vector<Event> eventTimes(const PlantOptions& po, const ScenarioResult& r,
                              const std::vector<JointVector<double>>& inputs, double dt_s,
                              long& root_events) {
  Plant plant(po);
  JointState<double> x0;
  x0.theta = r.rows.front().theta;
  plant.reset(x0, 0.0);
  std::vector<Event> times;
  long seen = 0, slips = 0;
  for (std::size_t k = 0; k + 1 < r.rows.size(); ++k) {
    plant.advance(static_cast<double>(k + 1) * dt_s, inputs[k]);
    if (plant.stats().root_events != seen) {
      REQUIRE(plant.stats().root_events == seen + 1);  // one per sample, so lastEventTime() sees each
      seen = plant.stats().root_events;
      times.push_back({plant.lastEventTime(), plant.stats().slip_events > slips});
    }
    slips = plant.stats().slip_events;
  }
  root_events = plant.stats().root_events;
  return times;
}

/// The scenarios of the comparison: every kind the sweep runs (fault or
/// none, model error, sensor noise and delay, tendon force limits that
/// clip), set as finger_sweep's scenarioForRun sets them.
std::vector<std::pair<std::string, ScenarioOptions>> scenarios() {
  const ScenarioOptions paper = defaultScenario(paperReference());
  std::vector<std::pair<std::string, ScenarioOptions>> s;
  s.emplace_back("paper scenario", paper);
  ScenarioOptions o = paper;
  o.plant.fault.enabled = false;
  s.emplace_back("no fault", o);
  o = paper;
  o.model_scale = 1.3;  // the controller's masses and inertias 30 % high
  o.plant.fault.mu_Nm = 2e-3;
  s.emplace_back("model mismatch, stronger fault", o);
  o = paper;
  o.drive_through_tendons = true;  // below the peak forces of the paper run
  o.allocation.max_flexor_N = fingersmc::TendonVector<double>(1.2, 0.2, 0.06);
  s.emplace_back("tendon force limits", o);
  o = paper;
  o.measurement.angle_noise_std_rad = 1e-4;   // no quantization: a 1e-10 rad difference
  o.measurement.rate_noise_std_rad_s = 1e-2;  // could flip a rounding and so u
  o.measurement.seed = 2007;
  s.emplace_back("sensor noise", o);
  o = paper;  // as a sweep run: its own perturbed model, equal limits on every tendon
  fingersmc::Params<double> model = o.plant.params;
  model.mass_kg = model.mass_kg.cwiseProduct(fingersmc::JointVector<double>(1.2, 0.85, 1.1));
  model.viscous_Nms *= 1.3;
  o.controller_model_from_plant = false;
  std::visit([&model](auto& own) { own.model = model; }, o.controller);
  o.allocation.max_flexor_N.setConstant(1.0);
  o.allocation.max_extensor_N.setConstant(1.0);
  o.drive_through_tendons = true;
  o.plant.fault.time_s = 0.3217;  // inside a sample
  s.emplace_back("sweep-style model error, force limits, fault inside a sample", o);
  return s;
}

constexpr int kSteps = 16;
/// The sweep's criterion for fixed steps is every run's maxima within
/// 1e-7 deg of a tight run; every angle within 1e-7 deg is sufficient.
constexpr double kSweepBound_rad = 1e-7 * 3.14159265358979323846 / 180.0;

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

    const auto inputs = plantInputs(ref_o, ref);
    long ref_roots = 0, fixed_roots = 0;
    const auto e_ref = eventTimes(tight(o, 1e-14).plant, ref, inputs, o.dt_s, ref_roots);
    const auto e_fixed = eventTimes(fixedErk(o, kSteps).plant, ref, inputs, o.dt_s, fixed_roots);
    CHECK(fixed_roots == ref_roots);
    REQUIRE(e_fixed.size() == e_ref.size());
    for (std::size_t i = 0; i < e_ref.size(); ++i) {
      INFO("event " << i << " at t = " << e_ref[i].t_s << " s");
      CHECK(e_fixed[i].breakaway == e_ref[i].breakaway);
      CHECK(std::abs(e_fixed[i].t_s - e_ref[i].t_s) <= (e_ref[i].breakaway ? 2e-12 : 1e-10));
    }
    if (o.plant.fault.enabled) {
      CHECK(!e_ref.empty());
    } else {
      CHECK(e_ref.empty());
    }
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
