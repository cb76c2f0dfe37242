// SPDX-License-Identifier: BSD-3-Clause
// Energy balance of the dynamics (spec 3): along a tight fixed-step RK4
// integration of forwardDynamics, written here, the total energy
// T + V changes by exactly the work of the inputs minus the viscous loss:
//   E(t) - E(0) = u . (th(t) - th(0)) - int sum_i b_i th_i'^2 dt
// for a constant u. An error in M, C or G breaks the balance.
#include <catch2/catch.hpp>
#include <cmath>

#include "fingersmc/dynamics.hpp"

namespace {

using fingersmc::JointVector;
using fingersmc::Model;
using fingersmc::Params;
using Vec = JointVector<double>;

constexpr double kDeg = 3.14159265358979323846 / 180.0;

/// The integrated state: angles, rates and the dissipated work W [J].
struct State {
  Vec th, w;
  double dissipated_J;
};

struct Derivative {
  Vec dth, dw;
  double power_W;
};

/// Classical RK4 with a fixed step; `accel(th, w)` gives th''.
template <class Accel>
State rk4(const Model<double>& model, State x, double dt_s, int steps, Accel accel) {
  const Vec& b = model.params().viscous_Nms;
  const auto f = [&](const State& s) {
    return Derivative{s.w, accel(s.th, s.w), (b.array() * s.w.array() * s.w.array()).sum()};
  };
  const auto add = [](const State& s, const Derivative& d, double h) {
    return State{s.th + h * d.dth, s.w + h * d.dw, s.dissipated_J + h * d.power_W};
  };
  for (int n = 0; n < steps; ++n) {
    const Derivative k1 = f(x);
    const Derivative k2 = f(add(x, k1, 0.5 * dt_s));
    const Derivative k3 = f(add(x, k2, 0.5 * dt_s));
    const Derivative k4 = f(add(x, k3, dt_s));
    x.th += dt_s / 6.0 * (k1.dth + 2.0 * k2.dth + 2.0 * k3.dth + k4.dth);
    x.w += dt_s / 6.0 * (k1.dw + 2.0 * k2.dw + 2.0 * k3.dw + k4.dw);
    x.dissipated_J += dt_s / 6.0 * (k1.power_W + 2.0 * k2.power_W + 2.0 * k3.power_W + k4.power_W);
  }
  return x;
}

double energy(const Model<double>& model, const State& x) {
  return fingersmc::kineticEnergy(model, x.th, x.w) + fingersmc::potentialEnergy(model, x.th);
}

/// A start that swings every joint through large angles: (30, 45, 20) deg,
/// rates (5, -8, 12) rad/s.
State start() { return State{Vec(30 * kDeg, 45 * kDeg, 20 * kDeg), Vec(5.0, -8.0, 12.0), 0.0}; }

// 0.3 s in steps of 10 us. Measured with Table 1: the energy error is
// ~3e-14 of the start's kinetic energy without friction and ~2e-10 with it
// (and 16 times that at 20 us, RK4's h^4: truncation, not a model error).
constexpr double kDt = 1e-5;
constexpr int kSteps = 30000;

/// The energy scale of a run: the kinetic energy at the start.
double scale(const Model<double>& model) { return fingersmc::kineticEnergy(model, start().th, start().w); }

}  // namespace

TEST_CASE("without input and friction the total energy is conserved") {
  Params<double> p;
  p.viscous_Nms.setZero();
  const Model<double> model(p);
  const auto accel = [&](const Vec& th, const Vec& w) {
    return fingersmc::forwardDynamics(model, th, w, Vec::Zero());
  };
  const State x0 = start();
  const State x1 = rk4(model, x0, kDt, kSteps, accel);
  // The run moves: the finger is not resting at an equilibrium.
  REQUIRE((x1.th - x0.th).norm() > 0.1);
  // Tolerance 1e-11 of the start's kinetic energy: the measured drift at
  // this step is ~3e-14 (see kDt); a missing Coriolis term drifts by ~0.3
  // of it (next test).
  CHECK(std::abs(energy(model, x1) - energy(model, x0)) < 1e-11 * scale(model));
  CHECK(x1.dissipated_J == 0.0);
}

TEST_CASE("the energy balance detects a dynamics without its Coriolis terms") {
  // The same run with C dropped from th'' = M^-1 (u - C - G): the test above
  // must be able to fail, so here the balance must break by far more than
  // its tolerance.
  Params<double> p;
  p.viscous_Nms.setZero();
  const Model<double> model(p);
  const auto wrong = [&](const Vec& th, const Vec&) {
    const fingersmc::Trig<double> t(th);
    return fingersmc::solveSpd3(fingersmc::massMatrix(model, t), Vec(-fingersmc::gravityVector(model, t)));
  };
  const State x0 = start();
  const State x1 = rk4(model, x0, kDt, kSteps, wrong);
  // Measured: ~0.34 of the energy scale, 1e10 times the tolerance above.
  CHECK(std::abs(energy(model, x1) - energy(model, x0)) > 1e-2 * scale(model));
}

TEST_CASE("with viscous friction the energy lost equals the dissipated work") {
  Params<double> p;
  p.viscous_Nms = Vec(1e-4, 2e-4, 5e-5);  // unequal, so a swapped b_i shows
  const Model<double> model(p);
  const auto accel = [&](const Vec& th, const Vec& w) {
    return fingersmc::forwardDynamics(model, th, w, Vec::Zero());
  };
  const State x0 = start();
  const State x1 = rk4(model, x0, kDt, kSteps, accel);
  const double lost = energy(model, x0) - energy(model, x1);
  // Friction takes a good part of the energy: the check is not trivial.
  REQUIRE(x1.dissipated_J > 0.1 * scale(model));
  // Tolerance 1e-9 of the energy scale: W is integrated by the same RK4
  // alongside the state, measured error ~1.2e-10 (see kDt).
  CHECK(std::abs(lost - x1.dissipated_J) < 1e-9 * scale(model));
}

TEST_CASE("with a constant input torque the energy gained equals the input work minus the loss") {
  const Model<double> model;        // Table 1 friction
  const Vec u(2e-3, -1e-3, 4e-4);   // [N m], of the order of the gravity torques
  const Vec tau_d(0.0, 2e-4, 0.0);  // a constant disturbance does work too
  const auto accel = [&](const Vec& th, const Vec& w) {
    return fingersmc::forwardDynamics(model, th, w, u, tau_d);
  };
  const State x0 = start();
  const State x1 = rk4(model, x0, kDt, kSteps, accel);
  // A constant torque's work is u . (th(t) - th(0)), exactly.
  const double input = (u + tau_d).dot(x1.th - x0.th);
  REQUIRE(std::abs(input) > 0.1 * scale(model));
  const double gained = energy(model, x1) - energy(model, x0);
  // Tolerance 1e-9 of the energy scale, measured error ~2e-10 (see kDt).
  CHECK(std::abs(gained - (input - x1.dissipated_J)) < 1e-9 * scale(model));
}
