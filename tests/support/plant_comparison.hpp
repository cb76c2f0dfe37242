// SPDX-License-Identifier: BSD-3-Clause
// What the tests of fingersmc's own ERK loop (fixed-step and adaptive)
// compare it with: a tight CVODE run, the plant inputs of that run
// replayed for event times, and the scenarios of every kind the sweep runs.
#pragma once

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "fingersmc/dynamics.hpp"
#include "fingersmc/sim/plant.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "fingersmc/tendons.hpp"
#include "paper_reference.hpp"

namespace fingersmc::test {

using sim::Integrator;
using sim::PlantOptions;
using sim::ScenarioOptions;
using sim::ScenarioResult;

/// Every angle within 1e-7 deg: sufficient for the sweep's criterion
/// (every run's maxima within 1e-7 deg of a tight run).
constexpr double kSweepBound_rad = 1e-7 * 3.14159265358979323846 / 180.0;

/// o with CVODE at rtol (atol rtol / 100).
inline ScenarioOptions tight(ScenarioOptions o, double rtol = 1e-12) {
  o.plant.integrator = Integrator::cvode;
  o.plant.rtol = rtol;
  o.plant.atol = rtol * 1e-2;
  return o;
}

/// The largest angle difference of two runs, over every row and joint [rad].
inline double maxAngleDifference(const ScenarioResult& a, const ScenarioResult& b) {
  REQUIRE(a.rows.size() == b.rows.size());
  double d = 0;
  for (std::size_t k = 0; k < a.rows.size(); ++k)
    d = std::max(d, (a.rows[k].theta - b.rows[k].theta).cwiseAbs().maxCoeff());
  return d;
}

/// The joint torques the plant received on each sample of a run (as
/// runScenario computes them: u, or R(th_k) F_k through the tendons).
inline std::vector<JointVector<double>> plantInputs(const ScenarioOptions& o, const ScenarioResult& r) {
  const fingersmc::Model<double> m(o.plant.params);
  std::vector<JointVector<double>> in;
  for (const sim::TraceRow& row : r.rows) {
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
inline std::vector<Event> eventTimes(const PlantOptions& po, const ScenarioResult& r,
                                     const std::vector<JointVector<double>>& inputs, double dt_s,
                                     long& root_events) {
  sim::Plant plant(po);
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

/// The stick-slip events of `candidate` against CVODE at rtol 1e-14, the
/// plant replayed with the inputs of the tight run `ref` of scenario `o`
/// (options `ref_o`): the same root count, each event of the same kind at
/// the same time (breakaways to 2e-12 s, stops to 1e-10 s: the sliding
/// PIP's stops are ill-conditioned), and events exactly when the fault is on.
inline void checkSameEvents(const ScenarioOptions& o, const ScenarioOptions& ref_o, const ScenarioResult& ref,
                            const PlantOptions& candidate) {
  const auto inputs = plantInputs(ref_o, ref);
  long ref_roots = 0, roots = 0;
  const auto e_ref = eventTimes(tight(o, 1e-14).plant, ref, inputs, o.dt_s, ref_roots);
  const auto e = eventTimes(candidate, ref, inputs, o.dt_s, roots);
  CHECK(roots == ref_roots);
  REQUIRE(e.size() == e_ref.size());
  for (std::size_t i = 0; i < e_ref.size(); ++i) {
    INFO("event " << i << " at t = " << e_ref[i].t_s << " s");
    CHECK(e[i].breakaway == e_ref[i].breakaway);
    CHECK(std::abs(e[i].t_s - e_ref[i].t_s) <= (e_ref[i].breakaway ? 2e-12 : 1e-10));
  }
  if (o.plant.fault.enabled) {
    CHECK(!e_ref.empty());
  } else {
    CHECK(e_ref.empty());
  }
}

/// The scenarios of the comparison: every kind the sweep runs (fault or
/// none, model error, sensor noise and delay, tendon force limits that
/// clip), set as finger_sweep's scenarioForRun sets them.
inline std::vector<std::pair<std::string, ScenarioOptions>> scenarios() {
  const ScenarioOptions paper = sim::defaultScenario(paperReference());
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

}  // namespace fingersmc::test
