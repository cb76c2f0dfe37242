// SPDX-License-Identifier: BSD-3-Clause
// The controller's fault flag end to end through the simulator:
// a non-finite or absurd measurement in the closed loop raises the flag,
// the torque sent to the plant stays finite (the last good one is held),
// and the loop recovers when the measurements are good again.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "fingersmc/io/reference_csv.hpp"
#include "fingersmc/io/reference_fit.hpp"
#include "fingersmc/sim/plant.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "fingersmc/sliding_mode.hpp"

namespace {

using fingersmc::JointState;
using fingersmc::JointVector;
namespace sim = fingersmc::sim;

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

fingersmc::PolynomialReference<double> paperReference() {
  const auto data = fingersmc::io::readReferenceCsv(FINGERSMC_DATA_DIR "/index_finger_closing.csv");
  return fingersmc::io::fitReference(data).polynomial;
}

}  // namespace

TEST_CASE("a non-finite measurement in the closed loop raises the fault flag and holds a finite torque",
          "[reliability][fault]") {
  const auto reference = paperReference();
  sim::PlantOptions plant_options;
  plant_options.integrator = sim::Integrator::erk;
  sim::Plant plant(plant_options);
  fingersmc::SlidingModeController<double> controller;  // the paper's, spec 7
  const double dt = controller.options().dt_s;

  const auto ref0 = reference.evaluate(0.0);
  JointState<double> x0;
  x0.theta = ref0.theta;
  plant.reset(x0, 0.0);
  controller.reset(x0.theta);

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  // Samples where the sensor fails, and how: NaN angle (300..304), an
  // infinite rate (310), a negative infinite angle (311), an absurd angle
  // of 1e6 rad (320, finite but no posture).
  auto corrupt = [&](long k, JointState<double>& m) {
    if (k >= 300 && k < 305) m.theta(1) = nan;
    if (k == 310) m.omega(0) = inf;
    if (k == 311) m.theta(2) = -inf;
    if (k == 320) m.theta(0) = 1e6;
  };
  auto corrupted = [](long k) { return (k >= 300 && k < 305) || k == 310 || k == 311 || k == 320; };

  const long n = 960;  // spec 7: 0.96 s at 1 kHz
  JointVector<double> last_good_u = JointVector<double>::Zero();
  long faults = 0, wrong_flags = 0, non_finite_u = 0, not_held = 0;
  double max_err_before_deg = 0.0, max_err_after_deg = 0.0;
  for (long k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * dt;  // spec 7: t_k from the integer tick
    const auto ref = reference.evaluate(t);
    JointState<double> measured = plant.state();
    corrupt(k, measured);
    const JointVector<double> u = controller.step(measured, ref);
    if (controller.fault()) ++faults;
    if (controller.fault() != corrupted(k)) ++wrong_flags;
    if (!u.allFinite()) ++non_finite_u;
    if (corrupted(k) && u != last_good_u) ++not_held;
    if (!corrupted(k)) last_good_u = u;
    const double err = (ref.theta - plant.state().theta).cwiseAbs().maxCoeff() * kRadToDeg;
    if (k < 300) max_err_before_deg = std::max(max_err_before_deg, err);
    if (k >= 400) max_err_after_deg = std::max(max_err_after_deg, err);
    plant.advance(static_cast<double>(k + 1) * dt, u);  // throws on a non-finite u
  }
  CHECK(faults == 8);
  CHECK(controller.faultCount() == 8u);
  CHECK(wrong_flags == 0);
  CHECK(non_finite_u == 0);
  CHECK(not_held == 0);
  CHECK(plant.state().theta.allFinite());
  // Recovery: 80 ms after the last bad sample the error is back within the
  // paper's PIP/DIP bound of 0.8 deg (spec 7's run without sensor faults
  // peaks at 0.24 deg; 8 held samples must not leave the loop off track).
  CHECK(max_err_before_deg < 0.8);
  CHECK(max_err_after_deg < 0.8);
}

TEST_CASE(
    "absurd measurement noise through runScenario faults every step and never drives the plant "
    "with a non-finite torque",
    "[reliability][fault]") {
  sim::ScenarioOptions o = sim::defaultScenario(paperReference());
  o.duration_s = 0.1;
  o.plant.integrator = sim::Integrator::erk;
  // Noise of 1e308 rad: each measured angle is beyond 2 pi (absurd) or
  // overflows to +-inf (non-finite) -- both must fault.
  o.measurement.angle_noise_std_rad = 1e308;
  // Every sample faults; the run must go on to show that the plant is never
  // driven by a non-finite torque (the stop after too many faults is
  // tested with the divergence bounds).
  o.divergence.max_consecutive_faults = 0;
  REQUIRE(sim::ScenarioOptions::validate(o).ok());
  long rows = 0, non_finite = 0;
  const sim::ScenarioResult result = sim::runScenario(o, [&](const sim::TraceRow& r) {
    ++rows;
    if (!r.u.allFinite() || !r.theta.allFinite() || !r.omega.allFinite()) ++non_finite;
  });
  CHECK(rows == result.row_count);
  CHECK(non_finite == 0);
  // Every controller step faulted: N + 1 rows, one step per row.
  CHECK(static_cast<long>(result.controller_faults) == result.row_count);

  // Control: the same run with a perfect sensor never faults, so the count
  // above is the sensor's doing.
  o.measurement.angle_noise_std_rad = 0.0;
  const sim::ScenarioResult clean = sim::runScenario(o, [](const sim::TraceRow&) {});
  CHECK(clean.controller_faults == 0u);
}
