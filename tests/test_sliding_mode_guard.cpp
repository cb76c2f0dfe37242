// SPDX-License-Identifier: BSD-3-Clause
// The paper's sliding-mode controller (spec 5) at its interface: the
// guard against NaN, infinite or absurd input, the integer tick count,
// the validation of its options and the output limits.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "fingersmc/sliding_mode.hpp"
#include "support/paper_reference.hpp"

using namespace fingersmc;
using namespace fingersmc::test;
using V3 = JointVector<double>;
using Smc = SlidingModeController<double>;

TEMPLATE_TEST_CASE("fed NaN, inf or an absurd state step() holds the last output and raises fault()", "",
                   float, double) {
  using S = TestType;
  using V = JointVector<S>;
  SlidingModeController<S> c, twin;
  const auto ref = paperReference().cast<S>();
  JointState<S> x;
  x.theta = ref.evaluate(S(0)).theta;
  c.reset(x.theta);
  twin.reset(x.theta);
  const S nan = std::numeric_limits<S>::quiet_NaN(), inf = std::numeric_limits<S>::infinity();
  // A few good steps first, so that the held output is not the start value.
  for (int k = 0; k < 5; ++k) {
    x.theta += V::Constant(S(1e-4));
    (void)c.step(x, ref.evaluate(S(k) * S(1e-3)));
    (void)twin.step(x, ref.evaluate(S(k) * S(1e-3)));
  }
  const V held = c.u(), held_hat = c.uEqHat();
  struct Bad {
    const char* what;
    JointState<S> x;
    ReferenceSample<S> r;
  };
  std::vector<Bad> bad;
  const ReferenceSample<S> r5 = ref.evaluate(S(5e-3));
  auto with = [&](const char* what, auto edit) {
    Bad b{what, x, r5};
    edit(b);
    bad.push_back(b);
  };
  with("NaN angle", [&](Bad& b) { b.x.theta(1) = nan; });
  with("inf rate", [&](Bad& b) { b.x.omega(2) = inf; });
  with("-inf angle", [&](Bad& b) { b.x.theta(0) = -inf; });
  with("absurd angle", [&](Bad& b) { b.x.theta(0) = S(100); });  // > 2 pi
  with("absurd rate", [&](Bad& b) { b.x.omega(1) = S(1e4); });   // > 1000 rad/s
  with("NaN reference", [&](Bad& b) { b.r.alpha(2) = nan; });
  with("inf reference", [&](Bad& b) { b.r.theta(0) = inf; });
  std::uint32_t faults = 0;
  for (const Bad& b : bad) {
    INFO(b.what);
    const V u = c.step(b.x, b.r);
    ++faults;
    CHECK(u.allFinite());
    CHECK(u == held);  // held exactly
    CHECK(c.uEqHat() == held_hat);
    CHECK(c.fault());
    CHECK(c.status() == Status::non_finite);
    CHECK(c.faultCount() == faults);
    TendonForces<S> f;
    (void)c.step(b.x, b.r, f);
    ++faults;
    CHECK(c.allocationStatus() == Status::non_finite);
    CHECK(f.flexor.allFinite());
    CHECK(f.extensor.allFinite());
  }
  // The next good sample clears the flag and gives exactly what a
  // controller that never saw the bad samples gives (the filter was left
  // untouched).
  const V u = c.step(x, r5);
  CHECK_FALSE(c.fault());
  CHECK(c.status() == Status::ok);
  CHECK(u == twin.step(x, r5));
  CHECK(c.faultCount() == faults);  // counted since reset()
}

TEST_CASE("ticks are integers: tick() counts every step and reset() restarts it") {
  static_assert(std::is_integral_v<decltype(Smc().tick())>, "ticks are an integer count (spec 7)");
  Smc c;
  c.reset(V3::Constant(0.1));
  CHECK(c.tick() == 0);
  JointState<double> x;
  x.theta = V3::Constant(0.1);
  ReferenceSample<double> r;
  r.theta = x.theta;
  for (int k = 0; k < 1000; ++k) (void)c.step(x, r);
  JointState<double> bad = x;
  bad.theta(0) = std::nan("");
  (void)c.step(bad, r);  // a faulted step is a sample too
  CHECK(c.tick() == 1001);
  // t_k = k dt from the tick is exact where accumulated time is not: the
  // reason the loop must not add dt (spec 7).
  double accumulated = 0.0;
  for (int k = 0; k < 1000; ++k) accumulated += 1e-3;
  CHECK(static_cast<double>(1000) * 1e-3 == 1.0);
  CHECK(accumulated != 1.0);
  c.reset(x.theta);
  CHECK(c.tick() == 0);
  CHECK(c.faultCount() == 0);
  CHECK_FALSE(c.fault());
}

TEST_CASE("options validation names each bad field") {
  CHECK(Smc::validate(Smc::Options{}).ok());
  struct Case {
    const char* field;
    int index;
    void (*edit)(Smc::Options&);
  };
  const Case cases[] = {
      {"lambda_per_s", 1, [](Smc::Options& o) { o.lambda_per_s(1) = 0.0; }},
      {"lambda_per_s", 2, [](Smc::Options& o) { o.lambda_per_s(2) = std::nan(""); }},
      {"gamma_per_s", 0, [](Smc::Options& o) { o.gamma_per_s(0) = -1.0; }},
      {"gamma_per_s", 2, [](Smc::Options& o) { o.gamma_per_s(2) = HUGE_VAL; }},
      {"dt_s", -1, [](Smc::Options& o) { o.dt_s = 0.0; }},
      {"dt_s", -1, [](Smc::Options& o) { o.dt_s = -1e-3; }},
      {"filter_tau_s", -1, [](Smc::Options& o) { o.filter_tau_s = -1e-3; }},
      {"mass_kg", 0, [](Smc::Options& o) { o.model.mass_kg(0) = -0.01; }},
      {"max_abs_rate_rad_s", -1, [](Smc::Options& o) { o.safety.max_abs_rate_rad_s = 0.0; }},
      {"max_abs_torque_Nm", 1, [](Smc::Options& o) { o.safety.max_abs_torque_Nm(1) = 0.0; }},
      {"pretension_N", -1, [](Smc::Options& o) { o.allocation.pretension_N = -1.0; }},
  };
  for (const Case& cs : cases) {
    INFO(cs.field << "[" << cs.index << "]");
    Smc::Options o;
    cs.edit(o);
    const ValidationReport r = Smc::validate(o);
    REQUIRE(r.total() == 1);  // exactly this field, nothing else
    CHECK(std::string(r[0].field) == cs.field);
    CHECK(r[0].index == cs.index);
    // A controller built from bad options faults at once with zero output.
    Smc c(o);
    c.reset(V3::Constant(0.2));
    JointState<double> x;
    x.theta = V3::Constant(0.2);
    ReferenceSample<double> ref;
    ref.theta = V3::Constant(0.3);
    CHECK(c.step(x, ref).isZero(0.0));
    CHECK(c.fault());
    CHECK(c.status() == Status::invalid_argument);
  }
  // Several bad fields are all reported.
  Smc::Options o;
  o.dt_s = 0.0;
  o.lambda_per_s.setConstant(-1.0);
  CHECK(Smc::validate(o).total() == 4);
}

TEST_CASE("output limits clamp the torque and report clipped") {
  Smc::Options o;
  // Above the gravity torques at th0 (3.5e-3, 5.0e-4, 5.7e-5 N m), below
  // the demand of the step below (1.33e-2, 2.03e-3, 2.98e-4 N m).
  o.safety.max_abs_torque_Nm = V3(5e-3, 1e-3, 1.5e-4);
  Smc c(o), unlimited;
  const V3 th0 = paperReference().evaluate(0.0).theta;
  c.reset(th0);
  unlimited.reset(th0);
  JointState<double> x;
  x.theta = th0;
  ReferenceSample<double> r;
  r.theta = th0 + V3(0.1, -0.1, 0.1);  // a large error: |sigma| = 5 rad/s
  const V3 u = c.step(x, r);
  const V3 demand = unlimited.step(x, r);
  CHECK(c.status() == Status::clipped);
  CHECK(unlimited.status() == Status::ok);
  CHECK_FALSE(c.fault());
  // Each component is exactly at its limit with the sign of the demand.
  for (int i = 0; i < 3; ++i) {
    REQUIRE(std::abs(demand(i)) > o.safety.max_abs_torque_Nm(i));
    CHECK(u(i) == std::copysign(o.safety.max_abs_torque_Nm(i), demand(i)));
  }
  // The filter is fed the torque actually applied (the clamped one).
  const V3 uh0 = c.uEqHat();
  r.theta = th0;
  (void)c.step(x, r);
  CHECK((c.uEqHat() - (c.filterPole() * uh0 + (1 - c.filterPole()) * u)).cwiseAbs().maxCoeff() < 1e-18);
  // Within the limits the status is ok again.
  Smc free_c(o);
  free_c.reset(th0);
  r.theta = th0;
  (void)free_c.step(x, r);
  CHECK(free_c.status() == Status::ok);
}

namespace {

// What step() computes, written with the Eigen expressions of eqs. (5),
// (15), (16) and the guard's checks: the reference that step()'s SIMD-lane
// code (joint_lanes.hpp) must equal bit for bit.
template <class S>
struct EigenStep {
  using V = JointVector<S>;
  V u_eq_hat, u;
  bool fault = false;
  Status status = Status::ok;

  void step(const typename SlidingModeController<S>::Options& o, const Model<S>& model, S pole,
            const JointState<S>& x, const ReferenceSample<S>& r) {
    const bool plausible = (x.theta.cwiseAbs().array() <= o.safety.max_abs_angle_rad).all() &&
                           (x.omega.cwiseAbs().array() <= o.safety.max_abs_rate_rad_s).all() &&
                           r.theta.allFinite() && r.omega.allFinite() && r.alpha.allFinite();
    fault = !plausible;
    if (fault) return;
    const V sigma = o.lambda_per_s.cwiseProduct(r.theta - x.theta) + (r.omega - x.omega);
    const V eq = pole * u_eq_hat + (S(1) - pole) * u;
    V v = eq + massMatrix(model, RelativeTrig<S>(x.theta)) * o.gamma_per_s.cwiseProduct(sigma);
    if (!v.allFinite()) {
      fault = true;
      return;
    }
    const V lim = o.safety.max_abs_torque_Nm;
    const V clamped = v.cwiseMin(lim).cwiseMax(-lim);
    status = (clamped.array() != v.array()).any() ? Status::clipped : Status::ok;
    u_eq_hat = eq;
    u = clamped;
  }
};

template <class S>
bool sameBits(const JointVector<S>& a, const JointVector<S>& b) {
  for (int i = 0; i < 3; ++i)
    if (!(a(i) == b(i) && std::signbit(a(i)) == std::signbit(b(i)))) return false;
  return true;
}

}  // namespace

TEMPLATE_TEST_CASE("step() equals the Eigen expressions of eqs. (5), (15), (16) and the guard bit for bit",
                   "", float, double) {
  using S = TestType;
  using V = JointVector<S>;
  typename SlidingModeController<S>::Options o;
  o.safety.max_abs_torque_Nm = V(S(8e-3), S(2e-3), S(4e-4));  // active on part of the samples
  SlidingModeController<S> c(o);
  const V th0(S(0.3), S(0.5), S(0.4));
  c.reset(th0);
  EigenStep<S> e{c.uEqHat(), c.u()};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-0.3, 1.7), rate(-10.0, 10.0), near(-1.0, 1.0), pick(0.0, 1.0);
  const S bad[] = {std::numeric_limits<S>::quiet_NaN(),
                   std::numeric_limits<S>::infinity(),
                   -std::numeric_limits<S>::infinity(),
                   S(7),
                   S(-2000),
                   S(0)};
  int clipped = 0, faults = 0;
  for (int k = 0; k < 20000; ++k) {
    JointState<S> x;
    ReferenceSample<S> r;
    for (int i = 0; i < 3; ++i) {
      x.theta(i) = static_cast<S>(angle(rng));
      x.omega(i) = static_cast<S>(rate(rng));
      r.theta(i) = x.theta(i) + static_cast<S>(0.05 * near(rng));
      r.omega(i) = x.omega(i) + static_cast<S>(0.5 * near(rng));
      r.alpha(i) = static_cast<S>(50.0 * near(rng));
    }
    if (pick(rng) < 0.1) {  // one bad value in one of the fifteen inputs
      S* fields[] = {x.theta.data(), x.omega.data(), r.theta.data(), r.omega.data(), r.alpha.data()};
      fields[std::size_t(pick(rng) * 5)][std::size_t(pick(rng) * 3)] = bad[std::size_t(pick(rng) * 6)];
    }
    const V u = c.step(x, r);
    e.step(o, c.model(), c.filterPole(), x, r);
    REQUIRE(c.fault() == e.fault);
    faults += e.fault;
    if (e.fault) continue;
    REQUIRE(c.status() == e.status);
    clipped += e.status == Status::clipped;
    REQUIRE(sameBits(u, e.u));
    REQUIRE(sameBits(c.uEqHat(), e.u_eq_hat));
  }
  // Both branches of the guard and of the clamp were taken.
  CHECK(faults > 500);
  CHECK(clipped > 500);
  CHECK(clipped < 19000);
}
