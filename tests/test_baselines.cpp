// SPDX-License-Identifier: BSD-3-Clause
// The baselines (model-based SMC, computed torque, PID) in closed loop on
// the interface of the paper's controller: their tracking, their control
// laws at every sample and the comparison with the paper's SMC under the
// fault and a model mismatch, against the RK4 test plant (tests/support).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "fingersmc/computed_torque.hpp"
#include "fingersmc/model_sliding_mode.hpp"
#include "fingersmc/pid.hpp"
#include "fingersmc/sliding_mode.hpp"
#include "support/closed_loop.hpp"

using namespace fingersmc;
using namespace fingersmc::test;
using V3 = JointVector<double>;

namespace {

Params<double> heavierFinger() {
  // 30% more mass and inertia, 3x the joint friction (a worn finger).
  Params<double> p;
  p.mass_kg *= 1.3;
  p.inertia_kgm2 *= 1.3;
  p.viscous_Nms *= 3.0;
  return p;
}

}  // namespace

TEST_CASE("model-based SMC and computed torque track the default reference with a perfect model") {
  ModelSlidingModeController<double> smc;
  ComputedTorqueController<double> ct;
  const Trace ts = run(smc, 0.0), tc = run(ct, 0.0);
  // Their maxima (0.004 / 0.120 / 0.090 deg) come from the start transient
  // (the fit starts at 61 deg/s on PIP while the finger rests); 0.15 deg
  // is above it and below the paper controller's 0.083 / 0.147 + margin.
  CHECK(ts.maxAbsError().maxCoeff() * kRadToDeg < 0.15);
  CHECK(tc.maxAbsError().maxCoeff() * kRadToDeg < 0.15);
  // After the transient (from 0.2 s) only the sampling is left: u held for
  // 1 ms while the fast, friction-dominated DIP (b / J = 3000 1/s) moves,
  // 0.003 / 0.010 / 0.029 deg. 0.05 deg bounds it.
  CHECK(ts.maxAbsError(200).maxCoeff() * kRadToDeg < 0.05);
  CHECK(tc.maxAbsError(200).maxCoeff() * kRadToDeg < 0.05);
  // Once the reference rests (after 0.96 s) a perfect model converges:
  // 1e-10 deg at 1.4..1.5 s; 1e-6 deg leaves room for round-off only.
  ModelSlidingModeController<double> smc2;
  ComputedTorqueController<double> ct2;
  CHECK(run(smc2, 0.0, 1500).maxAbsError(1400).maxCoeff() * kRadToDeg < 1e-6);
  CHECK(run(ct2, 0.0, 1500).maxAbsError(1400).maxCoeff() * kRadToDeg < 1e-6);
  CHECK(smc.faultCount() == 0);
  CHECK(ct.faultCount() == 0);
}

TEST_CASE("PID with gravity feed-forward tracks the default reference at 1 kHz") {
  PidController<double> pid;
  const Trace tr = run(pid, 0.0);
  // The default gains give 0.046 / 0.158 / 0.233 deg (pid.hpp); 0.3 deg
  // bounds them with room for round-off but fails a detuned or unstable
  // loop (gains x1.5 diverge, x0.5 give 0.12 / 0.30 / 0.54 deg).
  const V3 max_deg = tr.maxAbsError() * kRadToDeg;
  CHECK(max_deg.maxCoeff() < 0.3);
  CHECK(pid.faultCount() == 0);
  // Tracking converges once the reference rests (after 0.96 s).
  PidController<double> pid2;
  const Trace tail = run(pid2, 0.0, 1500);
  CHECK(tail.maxAbsError(1400).maxCoeff() * kRadToDeg < 1e-3);
}

TEST_CASE("the paper's SMC rejects the fault and a model mismatch better than the baselines") {
  // The paper's argument (section 3): the filter estimates u_eq including
  // the unknown friction; computing it from a model cannot. Maxima [deg]
  // measured with this loop, fault mu = 5e-4 N m (spec 7):
  //   paper SMC 0.062/0.188/0.238, model SMC and CT 0.56/2.35/3.55,
  //   PID 0.046/0.80/0.23.
  SlidingModeController<double> smc;
  ModelSlidingModeController<double> msmc;
  ComputedTorqueController<double> ct;
  PidController<double> pid;
  const double smc_pip = run(smc, 5e-4).maxAbsError()(1);
  CHECK(run(msmc, 5e-4).maxAbsError()(1) > 5 * smc_pip);
  CHECK(run(ct, 5e-4).maxAbsError()(1) > 5 * smc_pip);
  CHECK(run(pid, 5e-4).maxAbsError()(1) > 2 * smc_pip);
  // With the heavier finger (controllers keep the nominal model) the worst
  // joint errors: paper SMC 0.31 deg, PID 0.77, CT 15, model SMC 28.
  const Params<double> heavy = heavierFinger();
  const double smc_worst = run(smc, 5e-4, kSamples, heavy).maxAbsError().maxCoeff();
  CHECK(smc_worst * kRadToDeg < 0.5);
  CHECK(run(pid, 5e-4, kSamples, heavy).maxAbsError().maxCoeff() > 2 * smc_worst);
  CHECK(run(ct, 5e-4, kSamples, heavy).maxAbsError().maxCoeff() > 10 * smc_worst);
  CHECK(run(msmc, 5e-4, kSamples, heavy).maxAbsError().maxCoeff() > 10 * smc_worst);
}

TEST_CASE("model-based SMC follows eqs. (12) and (14) and equals computed torque without a layer") {
  ModelSlidingModeController<double>::Options o;
  ModelSlidingModeController<double> c(o);
  const Trace tr = run(c, 5e-4);
  const Model<double> m;
  for (std::size_t k = 0; k < tr.u.size(); ++k) {
    const Trig<double> t(tr.theta[k]);
    const JointMatrix<double> M = massMatrix(m, t);
    const V3 e = tr.ref[k].theta - tr.theta[k], de = tr.ref[k].omega - tr.omega[k];
    const V3 sigma = o.lambda_per_s.cwiseProduct(e) + de;
    const V3 u_eq = M * (tr.ref[k].alpha + o.lambda_per_s.cwiseProduct(de)) +
                    coriolisVector(m, t, tr.omega[k]) + gravityVector(m, t);
    V3 sat = sigma;
    for (int i = 0; i < 3; ++i)
      sat(i) = std::max(-o.boundary_layer_rad_s(i), std::min(o.boundary_layer_rad_s(i), sigma(i)));
    const V3 u = u_eq + M * o.gamma_per_s.cwiseProduct(sat);
    // Torques of O(1e-2) N m and sigma of O(1) rad/s: a few ulp.
    CHECK((tr.sigma[k] - sigma).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((tr.u_eq_hat[k] - u_eq).cwiseAbs().maxCoeff() < 1e-15);
    CHECK((tr.u[k] - u).cwiseAbs().maxCoeff() < 1e-15);
  }
  // Without the layer, u = M (th_r'' + (Lambda + Gamma) e' + Lambda Gamma e)
  // + C + G: computed torque with Kp = Lambda Gamma, Kd = Lambda + Gamma,
  // its defaults. Two implementations, one law: equal to round-off.
  ModelSlidingModeController<double>::Options ol;
  ol.boundary_layer_rad_s.setConstant(std::numeric_limits<double>::infinity());
  ModelSlidingModeController<double> a(ol);
  ComputedTorqueController<double> b;
  CHECK(b.options().kp_per_s2 == ol.lambda_per_s.cwiseProduct(ol.gamma_per_s));
  CHECK(b.options().kd_per_s == ol.lambda_per_s + ol.gamma_per_s);
  a.reset(tr.theta[0]);
  b.reset(tr.theta[0]);
  for (std::size_t k = 0; k < tr.u.size(); k += 7) {
    JointState<double> x;
    x.theta = tr.theta[k];
    x.omega = tr.omega[k] + V3(0.5, -0.3, 0.2);  // some error in rate too
    const V3 ua = a.step(x, tr.ref[k]), ub = b.step(x, tr.ref[k]);
    CHECK((ua - ub).cwiseAbs().maxCoeff() < 1e-15 + 1e-12 * ub.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("model-based SMC caps the reaching term at the boundary layer") {
  ModelSlidingModeController<double>::Options o;
  o.boundary_layer_rad_s = V3(0.5, 1.0, 2.0);
  ModelSlidingModeController<double> c(o);
  const V3 th0(0.3, 0.4, 0.2);
  c.reset(th0);
  JointState<double> x;
  x.theta = th0;
  ReferenceSample<double> r;
  r.theta = th0 + V3(0.2, -0.2, 0.0);  // sigma = (10, -10, 0) rad/s: out of the layer on two joints
  r.omega = V3(0.0, 0.0, 1.0);         // sigma_3 = 1: inside its layer of 2
  const V3 u = c.step(x, r);
  const Model<double> m;
  const JointMatrix<double> M = massMatrix(m, Trig<double>(th0));
  const V3 expect = c.uEqHat() + M * o.gamma_per_s.cwiseProduct(V3(0.5, -1.0, 1.0));
  CHECK((u - expect).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(c.sigma().isApprox(V3(10.0, -10.0, 1.0), 1e-12));
}

TEST_CASE("computed torque follows its law at every sample") {
  ComputedTorqueController<double>::Options o;
  o.kp_per_s2 = V3(4e3, 9e3, 1.6e4);
  o.kd_per_s = V3(130, 190, 250);
  ComputedTorqueController<double> c(o);
  const Trace tr = run(c, 5e-4);
  const Model<double> m;
  for (std::size_t k = 0; k < tr.u.size(); ++k) {
    const Trig<double> t(tr.theta[k]);
    const V3 pd = o.kd_per_s.cwiseProduct(tr.ref[k].omega - tr.omega[k]) +
                  o.kp_per_s2.cwiseProduct(tr.ref[k].theta - tr.theta[k]);
    const V3 ff =
        massMatrix(m, t) * tr.ref[k].alpha + coriolisVector(m, t, tr.omega[k]) + gravityVector(m, t);
    CHECK((tr.sigma[k] - pd).cwiseAbs().maxCoeff() < 1e-9);  // O(1e3) rad/s^2
    CHECK((tr.u_eq_hat[k] - ff).cwiseAbs().maxCoeff() < 1e-15);
    CHECK((tr.u[k] - (ff + massMatrix(m, t) * pd)).cwiseAbs().maxCoeff() < 1e-15);
  }
}

TEST_CASE("PID follows its law with the integral and gravity feed-forward") {
  PidController<double>::Options o;
  PidController<double> c(o);
  const Trace tr = run(c, 5e-4);
  const Model<double> m;
  V3 integral = V3::Zero();
  for (std::size_t k = 0; k < tr.u.size(); ++k) {
    const V3 e = tr.ref[k].theta - tr.theta[k], de = tr.ref[k].omega - tr.omega[k];
    integral += o.dt_s * o.ki_Nm_per_rad_s.cwiseProduct(e);  // the limit is never reached here
    const V3 u = o.kp_Nm_per_rad.cwiseProduct(e) + integral + o.kd_Nms_per_rad.cwiseProduct(de) +
                 gravityVector(m, Trig<double>(tr.theta[k]));
    // Torques O(1e-2) N m; the integral sums 960 terms: 1e-16 N m.
    CHECK((tr.u[k] - u).cwiseAbs().maxCoeff() < 1e-16);
  }
  CHECK((c.integral().array().abs() < o.integral_limit_Nm.array()).all());
}

TEST_CASE("PID integral is clamped (anti-windup) and stops winding at an output limit") {
  PidController<double>::Options o;
  o.integral_limit_Nm = V3(1e-3, 2e-4, 5e-5);
  PidController<double> c(o);
  c.reset(V3::Zero());
  JointState<double> x;  // held at 0, the reference at +0.1 rad: constant error
  ReferenceSample<double> r;
  r.theta = V3(0.1, -0.1, 0.1);
  for (int k = 0; k < 2000; ++k) (void)c.step(x, r);
  // Ki e t = 7.5 * 0.1 * 2 s = 1.5 N m would be reached without the clamp.
  CHECK(c.integral() == V3(1e-3, -2e-4, 5e-5));
  // The error reverses: the integral unwinds from the limit at once (a
  // clamped state, not a wound-up one).
  r.theta = -r.theta;
  (void)c.step(x, r);
  CHECK(c.integral()(0) == Approx(1e-3 - 1e-3 * 7.5 * 0.1).epsilon(1e-12));

  // With an output limit active, the integral of the clipped joint holds.
  PidController<double>::Options lo;
  lo.safety.max_abs_torque_Nm = V3(1e-3, 1.0, 1.0);
  PidController<double> d(lo);
  d.reset(V3::Zero());
  r.theta = V3(0.1, 0.0, 0.0);  // Kp e = 0.015 N m > 1e-3 on MCP at once
  (void)d.step(x, r);
  CHECK(d.status() == Status::clipped);
  CHECK(d.u()(0) == 1e-3);
  CHECK(d.integral()(0) == 0.0);
  for (int k = 0; k < 100; ++k) (void)d.step(x, r);
  CHECK(d.integral()(0) == 0.0);
  // An error of the other sign unwinds (integrates) at once.
  r.theta = V3(-0.001, 0.0, 0.0);
  (void)d.step(x, r);
  CHECK(d.integral()(0) < 0.0);
}

TEST_CASE("PID without feed-forward outputs only its feedback") {
  PidController<double>::Options o;
  o.gravity_feedforward = false;
  PidController<double> c(o);
  c.reset(V3(0.2, 0.2, 0.2));
  CHECK(c.u().isZero(0.0));
  JointState<double> x;
  x.theta = V3(0.2, 0.2, 0.2);
  ReferenceSample<double> r;
  r.theta = x.theta;
  CHECK(c.step(x, r).isZero(0.0));
  CHECK(c.uEqHat().isZero(0.0));
}
