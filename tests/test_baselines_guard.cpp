// SPDX-License-Identifier: BSD-3-Clause
// The baselines (model-based SMC, computed torque, PID) at the interface
// they share with the paper's controller: the guard against bad input,
// the validation of their options, the output limits, and float against
// double over a whole run of the RK4 test plant (tests/support).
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

TEMPLATE_PRODUCT_TEST_CASE("baselines hold the last output and raise fault() on NaN, inf or an absurd state",
                           "", (ModelSlidingModeController, ComputedTorqueController, PidController),
                           (float, double)) {
  using C = TestType;
  using S = typename std::decay_t<decltype(C().u())>::Scalar;
  using V = JointVector<S>;
  C c, twin;
  const auto ref = paperReference().cast<S>();
  JointState<S> x;
  x.theta = ref.evaluate(S(0)).theta;
  c.reset(x.theta);
  twin.reset(x.theta);
  for (int k = 0; k < 5; ++k) {
    x.theta += V::Constant(S(1e-4));
    (void)c.step(x, ref.evaluate(S(k) * S(1e-3)));
    (void)twin.step(x, ref.evaluate(S(k) * S(1e-3)));
  }
  const V held = c.u();
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  const ReferenceSample<S> r5 = ref.evaluate(S(5e-3));
  std::uint32_t faults = 0;
  for (int which = 0; which < 6; ++which) {
    JointState<S> bx = x;
    ReferenceSample<S> br = r5;
    switch (which) {
      case 0:
        bx.theta(1) = nan;
        break;
      case 1:
        bx.omega(2) = inf;
        break;
      case 2:
        bx.theta(0) = S(100);
        break;  // beyond 2 pi
      case 3:
        bx.omega(1) = S(-1e4);
        break;  // beyond 1000 rad/s
      case 4:
        br.alpha(0) = nan;
        break;
      default:
        br.omega(2) = -inf;
        break;
    }
    INFO("case " << which);
    const V u = c.step(bx, br);
    ++faults;
    CHECK(u.allFinite());
    CHECK(u == held);
    CHECK(c.fault());
    CHECK(c.status() == Status::non_finite);
    CHECK(c.faultCount() == faults);
    TendonForces<S> f;
    (void)c.step(bx, br, f);
    ++faults;
    CHECK(c.allocationStatus() == Status::non_finite);
    CHECK(f.flexor.allFinite());
  }
  // Recovery: the state (PID integral included) was left untouched.
  const V u = c.step(x, r5);
  CHECK_FALSE(c.fault());
  CHECK(u == twin.step(x, r5));
  CHECK(c.tick() == twin.tick() + 2 * 6);
}

TEST_CASE("baseline options validation names each bad field") {
  {
    using O = ModelSlidingModeController<double>::Options;
    CHECK(ModelSlidingModeController<double>::validate(O{}).ok());
    O o;
    o.lambda_per_s(0) = 0.0;
    o.gamma_per_s(1) = -5.0;
    o.boundary_layer_rad_s(2) = 0.0;
    o.dt_s = std::nan("");
    o.model.length_m(1) = 0.0;
    const ValidationReport r = ModelSlidingModeController<double>::validate(o);
    REQUIRE(r.total() == 5);
    CHECK(std::string(r[0].field) == "lambda_per_s");
    CHECK(r[0].index == 0);
    CHECK(std::string(r[1].field) == "gamma_per_s");
    CHECK(r[1].index == 1);
    CHECK(std::string(r[2].field) == "boundary_layer_rad_s");
    CHECK(r[2].index == 2);
    CHECK(std::string(r[3].field) == "dt_s");
    CHECK(std::string(r[4].field) == "length_m");
    O inf_layer;
    inf_layer.boundary_layer_rad_s.setConstant(std::numeric_limits<double>::infinity());
    CHECK(ModelSlidingModeController<double>::validate(inf_layer).ok());
  }
  {
    using O = ComputedTorqueController<double>::Options;
    CHECK(ComputedTorqueController<double>::validate(O{}).ok());
    O o;
    o.kp_per_s2(2) = 0.0;
    o.kd_per_s(0) = HUGE_VAL;
    o.safety.max_abs_angle_rad = -1.0;
    const ValidationReport r = ComputedTorqueController<double>::validate(o);
    REQUIRE(r.total() == 3);
    CHECK(std::string(r[0].field) == "kd_per_s");  // joint 0 first
    CHECK(r[0].index == 0);
    CHECK(std::string(r[1].field) == "kp_per_s2");
    CHECK(r[1].index == 2);
    CHECK(std::string(r[2].field) == "max_abs_angle_rad");
  }
  {
    using O = PidController<double>::Options;
    CHECK(PidController<double>::validate(O{}).ok());
    O o;
    o.kp_Nm_per_rad(1) = -1.0;
    o.ki_Nm_per_rad_s(2) = std::nan("");
    o.kd_Nms_per_rad(0) = -1e-3;
    o.integral_limit_Nm(1) = -1.0;
    o.allocation.max_flexor_N(0) = 0.0;
    const ValidationReport r = PidController<double>::validate(o);
    REQUIRE(r.total() == 5);
    CHECK(std::string(r[0].field) == "kd_Nms_per_rad");  // joint 0 first
    CHECK(std::string(r[1].field) == "kp_Nm_per_rad");
    CHECK(r[1].index == 1);
    CHECK(std::string(r[2].field) == "integral_limit_Nm");
    CHECK(std::string(r[3].field) == "ki_Nm_per_rad_s");
    CHECK(r[3].index == 2);
    CHECK(std::string(r[4].field) == "max_flexor_N");
    // Zero gains are valid (a P or PD controller).
    O pd;
    pd.ki_Nm_per_rad_s.setZero();
    CHECK(PidController<double>::validate(pd).ok());
    // Invalid options fault with zero output.
    PidController<double> c(o);
    c.reset(V3::Zero());
    JointState<double> x;
    ReferenceSample<double> ref;
    CHECK(c.step(x, ref).isZero(0.0));
    CHECK(c.status() == Status::invalid_argument);
  }
}

TEMPLATE_TEST_CASE("baseline output limits clamp and report clipped", "", ModelSlidingModeController<double>,
                   ComputedTorqueController<double>, PidController<double>) {
  typename TestType::Options o;
  o.safety.max_abs_torque_Nm = V3(5e-3, 1e-3, 1.5e-4);
  TestType c(o);
  const V3 th0 = paperReference().evaluate(0.0).theta;
  c.reset(th0);
  JointState<double> x;
  x.theta = th0;
  ReferenceSample<double> r;
  r.theta = th0 + V3(0.1, -0.1, 0.1);
  const V3 u = c.step(x, r);
  CHECK(c.status() == Status::clipped);
  CHECK((u.cwiseAbs() - o.safety.max_abs_torque_Nm).maxCoeff() <= 0.0);
  CHECK((u.cwiseAbs().array() == o.safety.max_abs_torque_Nm.array()).any());
  r.theta = th0;
  TestType free_c(o);
  free_c.reset(th0);
  (void)free_c.step(x, r);
  CHECK(free_c.status() == Status::ok);  // gravity alone is within the limits
}

TEMPLATE_PRODUCT_TEST_CASE("baselines in float agree with double over a whole run", "",
                           (ModelSlidingModeController, ComputedTorqueController, PidController), (float)) {
  using Cf = TestType;
  // The double controller closes the loop; the float one is fed the same
  // states. u is O(1e-2) N m; float cancels angles of O(1) rad into errors
  // of 1e-3 rad (three digits lost), hence 1e-3 of max |u|.
  auto check = [](auto& cd, Cf& cf) {
    const Trace td = run(cd, 5e-4);
    cf.reset(td.theta[0].template cast<float>());
    double u_max = 0.0, diff = 0.0;
    for (std::size_t k = 0; k < td.u.size(); ++k) {
      JointState<float> x;
      x.theta = td.theta[k].template cast<float>();
      x.omega = td.omega[k].template cast<float>();
      const V3 uf = cf.step(x, td.ref[k].template cast<float>()).template cast<double>();
      u_max = std::max(u_max, td.u[k].cwiseAbs().maxCoeff());
      diff = std::max(diff, (uf - td.u[k]).cwiseAbs().maxCoeff());
    }
    CHECK(diff < 1e-3 * u_max);
    CHECK(cf.faultCount() == 0);
  };
  Cf cf;
  if constexpr (std::is_same_v<Cf, ModelSlidingModeController<float> >) {
    ModelSlidingModeController<double> cd;
    check(cd, cf);
  } else if constexpr (std::is_same_v<Cf, ComputedTorqueController<float> >) {
    ComputedTorqueController<double> cd;
    check(cd, cf);
  } else {
    PidController<double> cd;
    check(cd, cf);
  }
}

TEMPLATE_TEST_CASE("baselines start their held output at the gravity torque of theta0", "",
                   ModelSlidingModeController<double>, ComputedTorqueController<double>,
                   PidController<double>) {
  // What a fault at the first step holds: the finger holding itself against
  // gravity, G(theta0) of the controller's own model (zero when theta0 is
  // not finite, where G cannot be evaluated).
  typename TestType::Options o;
  o.model.mass_kg *= 1.5;  // not the default model, so G must come from o.model
  TestType c(o);
  const V3 th0(0.4, 0.6, 0.3);
  c.reset(th0);
  const V3 g = gravityVector(Model<double>(o.model), Trig<double>(th0));
  CHECK(g.cwiseAbs().minCoeff() > 1e-5);
  CHECK(c.u() == g);
  CHECK(c.uEqHat() == g);
  c.reset(V3(0.4, std::numeric_limits<double>::quiet_NaN(), 0.3));
  CHECK(c.u().isZero(0.0));
  CHECK(c.uEqHat().isZero(0.0));
}

TEST_CASE("optional limits of every controller are described alike") {
  // Each kind of field has one rule and one text (status.hpp), whichever
  // controller or nested options it belongs to.
  ModelSlidingModeController<double>::Options m;
  m.boundary_layer_rad_s(0) = 0.0;
  m.safety.max_abs_torque_Nm(1) = -1.0;
  m.allocation.max_flexor_N(2) = 0.0;
  const ValidationReport rm = ModelSlidingModeController<double>::validate(m);
  REQUIRE(rm.total() == 3);
  for (int i = 0; i < 3; ++i) CHECK(std::string(rm[i].problem) == "must be positive (infinity for no limit)");
  PidController<double>::Options p;
  p.integral_limit_Nm(0) = -1.0;
  const ValidationReport rp = PidController<double>::validate(p);
  REQUIRE(rp.total() == 1);
  CHECK(std::string(rp[0].problem) == "must not be negative (infinity for no limit)");
  // A zero integral limit is valid: it turns the integral off.
  p.integral_limit_Nm.setZero();
  CHECK(PidController<double>::validate(p).ok());
}
