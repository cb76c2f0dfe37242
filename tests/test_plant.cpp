// SPDX-License-Identifier: BSD-3-Clause
// Tests of the SUNDIALS plant (sim/plant.hpp): against an independent
// fixed-step RK4 of the same sampled loop written here, ERK against CVODE,
// stick-slip of the PIP fault (spec 3, paper eq. (17)), the energy balance
// with the fault, and the failure paths.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "fingersmc/dynamics.hpp"
#include "fingersmc/sim/plant.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "support/paper_reference.hpp"

namespace {

using fingersmc::JointState;
using fingersmc::JointVector;
using fingersmc::Model;
using fingersmc::Params;
using fingersmc::Trig;
using namespace fingersmc::sim;
using Vec = JointVector<double>;

using fingersmc::test::paperReference;

/// The closed loop of spec 5 and 7 with the plant integrated by classic
/// RK4 at a fixed step (substeps per sample), written here from
/// forwardDynamics() alone: no SUNDIALS, no Plant, no runScenario. The
/// optional fault is the tanh model (a smooth right-hand side, so RK4's
/// order holds).
std::vector<JointState<double>> rk4Loop(const ScenarioOptions& o, int substeps) {
  fingersmc::SlidingModeController<double>::Options so =
      std::get<fingersmc::SlidingModeController<double>::Options>(o.controller);
  so.dt_s = o.dt_s;
  so.model = o.plant.params;
  fingersmc::SlidingModeController<double> ctrl(so);
  const Model<double> plant(o.plant.params);
  const auto& f = o.plant.fault;
  JointState<double> x;
  x.theta = o.reference.evaluate(0.0).theta;
  ctrl.reset(x.theta);
  const long n = sampleCount(o);
  std::vector<JointState<double>> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  const double h = o.dt_s / substeps;
  for (long k = 0; k <= n; ++k) {
    out.push_back(x);
    if (k == n) break;
    const double t_k = static_cast<double>(k) * o.dt_s;
    const Vec u = ctrl.step(x, o.reference.evaluate(t_k));
    const bool fault_on = f.enabled && t_k >= f.time_s;  // t_fault is a sample time in these tests
    auto deriv = [&](const Vec& th, const Vec& w, Vec& dth, Vec& dw) {
      Vec tau = Vec::Zero();
      if (fault_on) tau(1) = -f.mu_Nm * std::tanh(w(1) / f.tanh_rate_scale_rad_s);
      dth = w;
      dw = fingersmc::forwardDynamics(plant, th, w, u, tau);
    };
    for (int s = 0; s < substeps; ++s) {
      Vec k1t, k1w, k2t, k2w, k3t, k3w, k4t, k4w;
      deriv(x.theta, x.omega, k1t, k1w);
      deriv(x.theta + 0.5 * h * k1t, x.omega + 0.5 * h * k1w, k2t, k2w);
      deriv(x.theta + 0.5 * h * k2t, x.omega + 0.5 * h * k2w, k3t, k3w);
      deriv(x.theta + h * k3t, x.omega + h * k3w, k4t, k4w);
      x.theta += h / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t);
      x.omega += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
    }
  }
  return out;
}

double maxAngleDifference(const ScenarioResult& r, const std::vector<JointState<double>>& ref) {
  REQUIRE(r.rows.size() == ref.size());
  double d = 0;
  for (std::size_t k = 0; k < ref.size(); ++k)
    d = std::max(d, (r.rows[k].theta - ref[k].theta).cwiseAbs().maxCoeff());
  return d;
}

double maxAngleDifference(const ScenarioResult& a, const ScenarioResult& b) {
  REQUIRE(a.rows.size() == b.rows.size());
  double d = 0;
  for (std::size_t k = 0; k < a.rows.size(); ++k)
    d = std::max(d, (a.rows[k].theta - b.rows[k].theta).cwiseAbs().maxCoeff());
  return d;
}

/// Mechanical energy T + V of the plant (spec 3), from dynamics.hpp.
double mechanicalEnergy(const Model<double>& m, const JointState<double>& x) {
  return fingersmc::kineticEnergy(m, x.theta, x.omega) + fingersmc::potentialEnergy(m, x.theta);
}

/// A plant at rest in a bent posture, the fault on from t = 0.
PlantOptions faultFromStart(double mu_Nm) {
  PlantOptions p;
  p.fault.enabled = true;
  p.fault.time_s = 0.0;
  p.fault.mu_Nm = mu_Nm;
  return p;
}

const Vec kPosture(0.3, 0.5, 0.4);

Vec gravityAt(const Params<double>& p, const Vec& theta) {
  return fingersmc::gravityVector(Model<double>(p), Trig<double>(theta));
}

}  // namespace

TEST_CASE("CVODE plant matches a tight fixed-step RK4 of the same sampled loop without the fault") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.plant.fault.enabled = false;
  const ScenarioResult r = runScenario(o);
  // 200 RK4 substeps per sample (5 us; the fastest plant mode, about
  // -3600 1/s, gives lambda h = 0.018): its own error is far below 1e-10 rad.
  const auto ref = rk4Loop(o, 200);
  // Tolerance 1e-8 rad: the default CVODE tolerances (rtol 1e-8, atol
  // 1e-10) reach about 1e-9 rad on this loop; 1e-8 leaves a factor 10 and
  // is still 10^4 below the tracking errors (about 1e-3 rad) under test.
  CHECK(maxAngleDifference(r, ref) < 1e-8);
}

TEST_CASE("CVODE plant matches a tight fixed-step RK4 of the same sampled loop with the tanh fault") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.plant.fault.model = FrictionModel::tanh;
  // A rate scale of 0.05 rad/s keeps the friction slope mu/scale (1e-2
  // N m s, 100 times the viscous b) within RK4's stability at 5 us.
  o.plant.fault.tanh_rate_scale_rad_s = 0.05;
  const ScenarioResult r = runScenario(o);
  const auto ref = rk4Loop(o, 200);
  // Same 1e-8 rad as without the fault: the friction is smooth here.
  CHECK(maxAngleDifference(r, ref) < 1e-8);
  // The fault acted: a fault-free run differs by far more than the tolerance.
  o.plant.fault.enabled = false;
  CHECK(maxAngleDifference(runScenario(o), ref) > 1e-5);
}

TEST_CASE("ERK and CVODE plants agree on the paper scenario with stick-slip") {
  ScenarioOptions o = defaultScenario(paperReference());
  const ScenarioResult cv = runScenario(o);
  o.plant.integrator = Integrator::erk;
  const ScenarioResult erk = runScenario(o);
  // Both at rtol 1e-8: each within about 1e-9 rad of a tight run, so 1e-8 rad.
  CHECK(maxAngleDifference(cv, erk) < 1e-8);
  // Both located the same stick and slip events.
  CHECK(cv.stats.stick_events == erk.stats.stick_events);
  CHECK(cv.stats.slip_events == erk.stats.slip_events);
  CHECK(cv.stats.stick_events >= 1);
}

TEST_CASE("fixed-step ERK takes exactly N steps per sample and converges at fifth order") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.plant.rtol = 1e-12;  // the reference: CVODE, tight
  o.plant.atol = 1e-14;
  const ScenarioResult tight = runScenario(o);
  o.plant.integrator = Integrator::erk;
  double err_prev = 0.0;
  for (int n : {4, 8}) {
    o.plant.erk_fixed_steps_per_sample = n;
    const ScenarioResult r = runScenario(o);
    const double err = maxAngleDifference(tight, r);
    // Every sample takes n steps; only the segments cut by the fault's
    // onset and the stick/slip events add a step each (a handful).
    CHECK(r.stats.steps >= n * r.stats.samples);
    CHECK(r.stats.steps <= n * r.stats.samples + n * (r.stats.root_events + 2));
    CHECK(r.stats.error_test_failures == 0);
    // The same stick and slip events as the adaptive plants.
    CHECK(r.stats.stick_events == tight.stats.stick_events);
    CHECK(r.stats.slip_events == tight.stats.slip_events);
    if (n == 8) {
      // Measured 3.1e-10 rad (docs/performance.md): within the 1e-9 rad
      // accuracy asked of the fixed-step integrator against the adaptive
      // reference, with a factor 3 of margin.
      CHECK(err < 1e-9);
      // Halving the step divides a fifth-order method's error by about
      // 2^5..2^6 (measured 61 from 4 to 8 steps): at least 16, so a
      // lower-order error (a wrong stage or a lost step) fails.
      CHECK(err_prev / err > 16.0);
    }
    err_prev = err;
  }
}

TEST_CASE("CVODE BDF/Newton agrees with Adams/functional on the paper scenario") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.duration_s = 0.6;  // through the fault and the first stick
  const ScenarioResult adams = runScenario(o);
  o.plant.cvode_method = CvodeMethod::bdf_newton;
  const ScenarioResult bdf = runScenario(o);
  // Same 1e-8 rad as the other integrator comparisons.
  CHECK(maxAngleDifference(adams, bdf) < 1e-8);
  CHECK(bdf.stats.jacobian_evals > 0);
}

TEST_CASE("a stuck PIP keeps its rate exactly zero while the other joints move", "[stick]") {
  for (Integrator integ : {Integrator::cvode, Integrator::erk, Integrator::etd}) {
    PlantOptions po = faultFromStart(2e-2);  // mu far above any torque below
    po.integrator = integ;
    Plant plant(po);
    JointState<double> x0;
    x0.theta = kPosture;
    plant.reset(x0, 0.0);
    // Gravity compensation plus a flexing torque on MCP and DIP: they move,
    // the PIP's holding torque stays far within mu.
    const Vec u = gravityAt(po.params, kPosture) + Vec(2e-4, 0.0, 5e-5);
    for (int k = 1; k <= 200; ++k) {
      plant.advance(k * 1e-3, u);
      REQUIRE(plant.stuck());
      REQUIRE(plant.state().omega(1) == 0.0);  // exactly, not approximately (spec 3)
      REQUIRE(plant.state().theta(1) == kPosture(1));
      REQUIRE(std::abs(plant.faultTorque()) <= po.fault.mu_Nm);
    }
    CHECK(std::abs(plant.state().theta(0) - kPosture(0)) > 1e-2);  // MCP moved more than 0.5 deg
    CHECK(plant.stats().stick_events == 1);
    CHECK(plant.stats().slip_events == 0);
    CHECK(plant.stats().root_events == 0);
    // No step-size collapse: a stuck sample needs few steps (50 is 5 times
    // the worst seen).
    CHECK(plant.stats().max_steps_in_sample < 50);
  }
}

TEST_CASE("a stuck PIP breaks away when the holding torque exceeds mu, towards the sign of -f", "[stick]") {
  const double mu = 1e-3;
  for (Integrator integ : {Integrator::cvode, Integrator::erk, Integrator::etd}) {
    PlantOptions po = faultFromStart(mu);
    po.integrator = integ;
    Plant plant(po);
    JointState<double> x0;
    x0.theta = kPosture;
    plant.reset(x0, 0.0);
    const Vec g = gravityAt(po.params, kPosture);
    // Ramp the PIP torque by 1e-5 N m per sample on top of gravity: the
    // holding torque f = -(push) grows in magnitude until |f| = mu.
    int slip_sample = -1;
    for (int k = 1; k <= 300; ++k) {
      const Vec u = g + Vec(0.0, 1e-5 * k, 0.0);
      const double f_before = plant.faultTorque(u);
      plant.advance(k * 1e-3, u);
      if (slip_sample < 0 && !plant.stuck()) {
        slip_sample = k;
        // The pushing torque is positive: f < 0 and the joint flexes (th2' > 0).
        CHECK(plant.state().omega(1) > 0.0);
        // Just before the sample the holding torque was within mu.
        CHECK(std::abs(f_before) <= mu);
      }
    }
    REQUIRE(slip_sample > 0);
    // Push needed: u_2 - G_2 of about mu scaled by the coupling; the ramp
    // of 1e-5 per sample reaches |f| = 1e-3 after 50 to 200 samples.
    CHECK(slip_sample > 20);
    CHECK(slip_sample < 250);
    CHECK(plant.stats().slip_events == 1);
    // Once sliding with a growing push, no further stop (finite, small count).
    CHECK(plant.stats().root_events <= 2);
    CHECK(plant.faultTorque() == Approx(-mu));  // sliding in + : friction -mu (eq. (17))
  }
}

TEST_CASE("stick-slip in the closed loop with a large mu: few events and no step collapse", "[stick]") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.plant.fault.mu_Nm = 3e-3;
  for (Integrator integ : {Integrator::cvode, Integrator::erk, Integrator::etd}) {
    o.plant.integrator = integ;
    const ScenarioResult r = runScenario(o);
    // The PIP sticks at least once and the events stay few: a chattering
    // implementation would need thousands.
    CHECK(r.stats.stick_events >= 1);
    CHECK(r.stats.root_events < 40);
    CHECK(r.stats.max_steps_in_sample < 200);
    // While the trace shows a stuck PIP (holding torque strictly within mu,
    // not +-mu) its rate is exactly zero.
    long stuck_rows = 0;
    for (const TraceRow& row : r.rows) {
      if (row.t_s >= o.plant.fault.time_s &&
          std::abs(row.tau_fault_2_Nm) < o.plant.fault.mu_Nm * (1 - 1e-12) && row.omega(1) == 0.0)
        ++stuck_rows;
      if (row.t_s >= o.plant.fault.time_s && std::abs(row.tau_fault_2_Nm) < o.plant.fault.mu_Nm * (1 - 1e-12))
        CHECK(row.omega(1) == 0.0);
    }
    CHECK(stuck_rows > 5);
  }
}

TEST_CASE("energy balance with the fault: change of T + V equals input work + fault work - viscous loss") {
  for (Integrator integ : {Integrator::cvode, Integrator::erk, Integrator::etd}) {
    PlantOptions po = faultFromStart(4e-4);
    po.integrator = integ;
    po.etd_steps_per_sample = 16;  // ETD has no tolerance: steps for the 1e-9 below
    po.energy_accounting = true;
    po.rtol = 1e-10;
    po.atol = 1e-13;
    Plant plant(po);
    const Model<double> model(po.params);
    JointState<double> x0;
    x0.theta = kPosture;
    plant.reset(x0, 0.0);
    const double e0 = mechanicalEnergy(model, x0);
    const Vec g = gravityAt(po.params, kPosture);
    // A sampled oscillating PIP torque of amplitude above mu makes the
    // joint stick and slip again and again; MCP and DIP are pushed too.
    for (int k = 0; k < 400; ++k) {
      const double s = std::sin(2 * 3.14159265358979 * 5.0 * k * 1e-3);
      plant.advance((k + 1) * 1e-3, g + Vec(3e-4 * s, 1.5e-3 * s, 1e-4 * s));
    }
    const EnergyAccount w = plant.energy();
    const double de = mechanicalEnergy(model, plant.state()) - e0;
    const double balance = w.input_work_J + w.fault_work_J - w.viscous_loss_J;
    CHECK(plant.stats().stick_events >= 2);
    CHECK(plant.stats().slip_events >= 2);
    CHECK(w.fault_work_J < 0.0);  // friction only dissipates
    CHECK(w.viscous_loss_J > 0.0);
    // Tolerance 1e-9 of the largest work term: the integrals carry the
    // integrator's rtol 1e-10; a wrong holding torque or a missed event
    // leaves an imbalance of the order of the fault work (~1e-2 of it).
    const double scale = std::max({std::abs(w.input_work_J), std::abs(w.fault_work_J), w.viscous_loss_J});
    INFO("imbalance " << std::abs(de - balance) << " J of work scale " << scale << " J");
    CHECK(std::abs(de - balance) < 1e-9 * scale + 1e-15);
    CHECK(std::abs(w.fault_work_J) > 1e-3 * scale);  // the fault's share is not negligible
  }
}

TEST_CASE("the fault switches on exactly at t_fault, also inside a sample interval") {
  PlantOptions po;
  po.fault.time_s = 0.0105;  // between samples 10 and 11
  po.fault.mu_Nm = 1e-3;
  Plant plant(po);
  JointState<double> x0;
  x0.theta = kPosture;
  plant.reset(x0, 0.0);
  const Vec u = gravityAt(po.params, kPosture) + Vec(0.0, 2e-4, 0.0);  // flexes the PIP
  for (int k = 1; k <= 10; ++k) {
    plant.advance(k * 1e-3, u);
    CHECK(plant.faultTorque() == 0.0);
    CHECK(plant.phase() == PipPhase::no_fault);
  }
  plant.advance(0.011, u);
  CHECK(plant.time() == 0.011);  // exactly the sample time
  // From t_fault the flexing PIP slides against the friction: -mu (eq. (17)).
  REQUIRE(plant.phase() == PipPhase::sliding);
  CHECK(plant.state().omega(1) > 0.0);
  CHECK(plant.faultTorque() == -po.fault.mu_Nm);
  // The push of 2e-4 N m is within mu = 1e-3: the PIP stops and sticks soon.
  int k = 12;
  for (; k <= 100 && !plant.stuck(); ++k) plant.advance(k * 1e-3, u);
  CHECK(plant.stuck());
  CHECK(k < 40);
  CHECK(plant.state().omega(1) == 0.0);
  CHECK(plant.stats().stick_events == 1);
  CHECK(plant.stats().root_events == 1);
}

TEST_CASE("an integrator failure is a SimulationError naming the flag, the time and the state") {
  ScenarioOptions o = defaultScenario(paperReference());
  o.plant.max_steps_per_sample = 1;
  try {
    (void)runScenario(o);
    FAIL("expected a SimulationError");
  } catch (const SimulationError& e) {
    const std::string msg = e.what();
    CHECK(e.flagName() == "CV_TOO_MUCH_WORK");
    CHECK(msg.find("CV_TOO_MUCH_WORK") != std::string::npos);
    CHECK(msg.find("t = ") != std::string::npos);
    CHECK(msg.find("theta = [") != std::string::npos);
    CHECK(e.time_s() >= 0.0);
    CHECK(e.time_s() < 1e-3);
  }
  o.plant.integrator = Integrator::erk;
  try {
    (void)runScenario(o);
    FAIL("expected a SimulationError");
  } catch (const SimulationError& e) {
    CHECK(e.flagName() == "RK_TOO_MUCH_WORK");
    CHECK(std::string(e.what()).find("adaptive Dormand-Prince ERK") != std::string::npos);
  }
}

TEST_CASE("a diverging plant is a SimulationError, never a silently wrong trace") {
  // A plant input of 1e6 N m makes the state overflow within a sample.
  Plant plant(PlantOptions{});
  plant.reset(JointState<double>{}, 0.0);
  CHECK_THROWS_AS(plant.advance(1e-3, Vec::Constant(1e300)), SimulationError);
}

TEST_CASE("plant options are validated field by field") {
  PlantOptions p;
  p.rtol = 0.0;
  p.atol = -1.0;
  p.max_steps_per_sample = 0;
  p.fault.mu_Nm = -1.0;
  p.fault.tanh_rate_scale_rad_s = 0.0;
  p.params.mass_kg(1) = -1.0;
  const auto r = PlantOptions::validate(p);
  const std::string text = describe(r);
  for (const char* field : {"rtol", "atol", "max_steps_per_sample", "fault.mu_Nm",
                            "fault.tanh_rate_scale_rad_s", "params.mass_kg[1]"}) {
    CHECK(text.find(field) != std::string::npos);
  }
  CHECK(r.total() == 6);
  CHECK_THROWS_AS(Plant(p), std::invalid_argument);
  // Fixed ERK steps: a whole number within its bound, and for ERK only.
  PlantOptions f;
  f.erk_fixed_steps_per_sample = 8;  // with the default CVODE integrator
  CHECK(describe(PlantOptions::validate(f)).find("erk_fixed_steps_per_sample") != std::string::npos);
  f.integrator = Integrator::erk;
  CHECK(PlantOptions::validate(f).ok());
  f.erk_fixed_steps_per_sample = -1;
  CHECK(PlantOptions::validate(f).total() == 1);
  f.max_steps_per_sample = 100;
  f.erk_fixed_steps_per_sample = 101;
  CHECK(PlantOptions::validate(f).total() == 1);
  CHECK(PlantOptions::validate(PlantOptions{}).ok());
  Plant ok(PlantOptions{});
  ok.reset(JointState<double>{}, 0.0);
  CHECK_THROWS_AS(ok.advance(0.0, Vec::Zero()), std::invalid_argument);  // not after time()
  CHECK_THROWS_AS(ok.advance(1e-3, Vec::Constant(NAN)), std::invalid_argument);
}
