// SPDX-License-Identifier: BSD-3-Clause
// The baselines (model-based SMC, computed torque, PID) on the interface of
// the paper's controller, against a perfect-model plant integrated inside
// the test by a fixed-step RK4. Built twice: normally, and with
// FINGERSMC_TEST_NO_MALLOC (Eigen's malloc guard armed, NDEBUG off, a
// counting operator new) for the no-heap check of all four controllers.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <string>
#include <vector>

#include "fingersmc/computed_torque.hpp"
#include "fingersmc/model_sliding_mode.hpp"
#include "fingersmc/pid.hpp"
#include "fingersmc/sliding_mode.hpp"

using namespace fingersmc;
using V3 = JointVector<double>;

#ifdef FINGERSMC_TEST_NO_MALLOC
// ---------------------------------------------------------------------------
// No heap in step(): Eigen's guard (EIGEN_RUNTIME_NO_MALLOC makes any Eigen
// heap allocation assert while set_is_malloc_allowed(false)) and a count of
// every operator new in the process.
#if !defined(EIGEN_RUNTIME_NO_MALLOC) || defined(NDEBUG)
#error "this test needs EIGEN_RUNTIME_NO_MALLOC and assertions (NDEBUG undefined)"
#endif

#include "counting_new.hpp"

TEMPLATE_PRODUCT_TEST_CASE("step() allocates nothing", "",
                           (SlidingModeController, ModelSlidingModeController, ComputedTorqueController,
                            PidController),
                           (float, double)) {
  using C = TestType;
  using S = typename std::decay_t<decltype(C().u())>::Scalar;
  using V = JointVector<S>;
  typename C::Options o;
  o.safety.max_abs_torque_Nm = V::Constant(S(4e-3));  // exercise the clamp path too
  C c(o);
  const V th0(S(0.2), S(0.3), S(0.1));
  JointState<S> x;
  x.theta = th0;
  ReferenceSample<S> r;
  TendonForces<S> f;
  S sum = S(0);
  const int before = heapcheck::news.load();
  heapcheck::armed = true;
  Eigen::internal::set_is_malloc_allowed(false);
  c.reset(th0);
  for (int k = 0; k < 200; ++k) {
    const S t = S(k) * S(1e-3);
    using std::sin;
    r.theta = th0 + V::Constant(S(0.3) * sin(S(6) * t));
    r.omega = V::Constant(S(1.8) * std::cos(S(6) * t));
    r.alpha = V::Constant(S(-10.8) * sin(S(6) * t));
    sum += c.step(x, r).sum();
    sum += c.step(x, r, f).sum() + f.flexor.sum();
    x.theta += S(1e-3) * V::Constant(S(1));
  }
  x.theta(1) = std::numeric_limits<S>::quiet_NaN();  // the fault path too
  sum += c.step(x, r, f).sum();
  const bool valid = C::validate(o).ok();
  Eigen::internal::set_is_malloc_allowed(true);
  heapcheck::armed = false;
  CHECK(heapcheck::news.load() == before);  // no operator new while the guard was on
  CHECK(valid);
  CHECK(std::isfinite(static_cast<double>(sum)));
  CHECK(c.fault());
}

TEST_CASE("the counting operator new and Eigen's guard do detect an allocation") {
  // The check above cannot pass vacuously: a heap allocation is seen.
  const int before = heapcheck::news.load();
  heapcheck::armed = true;
  auto* p = new std::vector<int>(10);
  heapcheck::armed = false;
  delete p;
  CHECK(heapcheck::news.load() > before);
  // Eigen counts through the same switch; a dynamic matrix would assert
  // with the guard off, so only the flag's state is checked here.
  Eigen::internal::set_is_malloc_allowed(false);
  CHECK_FALSE(Eigen::internal::is_malloc_allowed());
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(Eigen::internal::is_malloc_allowed());
}

#else  // the behaviour tests
// ---------------------------------------------------------------------------
#include "fingersmc/io/reference_fit.hpp"

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kDt = 1e-3;     // spec 7
constexpr int kSamples = 960;    // 0.96 s
constexpr int kFaultTick = 500;  // t_fault = 0.5 s

// Eq. (1) with u held over each sample; the PIP Coulomb fault approximated
// by -mu tanh(th2' / 1e-3 rad/s) (as in test_sliding_mode.cpp).
struct Plant {
  Model<double> model{};
  double mu_Nm = 0.0;
  void advance(bool fault_on, V3& th, V3& w, const V3& u) const {
    constexpr int kSub = 200;
    const double h = kDt / kSub;
    auto acc = [&](const V3& q, const V3& dq) {
      V3 tau = V3::Zero();
      if (fault_on) tau(1) = -mu_Nm * std::tanh(dq(1) / 1e-3);
      return forwardDynamics(model, q, dq, u, tau);
    };
    for (int i = 0; i < kSub; ++i) {
      const V3 k1q = w, k1w = acc(th, w);
      const V3 k2q = w + 0.5 * h * k1w, k2w = acc(th + 0.5 * h * k1q, w + 0.5 * h * k1w);
      const V3 k3q = w + 0.5 * h * k2w, k3w = acc(th + 0.5 * h * k2q, w + 0.5 * h * k2w);
      const V3 k4q = w + h * k3w, k4w = acc(th + h * k3q, w + h * k3w);
      th += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
      w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
    }
  }
};

const PolynomialReference<double>& defaultReference() {
  static const PolynomialReference<double> p =
      io::fitReference(
          io::readReferenceCsv(std::string(FINGERSMC_SOURCE_DIR) + "/data/index_finger_closing.csv"))
          .polynomial;
  return p;
}

struct Trace {
  std::vector<V3> e, u, u_eq, sigma, theta, omega;
  std::vector<ReferenceSample<double> > ref;
  V3 maxAbsError(std::size_t from = 0, std::size_t to = ~std::size_t(0)) const {
    V3 m = V3::Zero();
    for (std::size_t k = from; k < to && k < e.size(); ++k) m = m.cwiseMax(e[k].cwiseAbs());
    return m;
  }
};

// The paper scenario (spec 7) for any controller of the common interface.
template <class Controller>
Trace run(Controller& c, double mu_Nm, int samples = kSamples, const Params<double>& plant_params = {}) {
  Plant plant;
  plant.model = Model<double>(plant_params);
  plant.mu_Nm = mu_Nm;
  V3 th = defaultReference().evaluate(0.0).theta, w = V3::Zero();
  c.reset(th);
  Trace tr;
  for (int k = 0; k <= samples; ++k) {
    const ReferenceSample<double> r = defaultReference().evaluate(k * kDt);
    JointState<double> x;
    x.theta = th;
    x.omega = w;
    const V3 u = c.step(x, r);
    tr.e.push_back(r.theta - th);
    tr.u.push_back(u);
    tr.u_eq.push_back(c.uEqHat());
    tr.sigma.push_back(c.sigma());
    tr.theta.push_back(th);
    tr.omega.push_back(w);
    tr.ref.push_back(r);
    if (k < samples) plant.advance(mu_Nm > 0.0 && k >= kFaultTick, th, w, u);
  }
  return tr;
}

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
    CHECK((tr.u_eq[k] - u_eq).cwiseAbs().maxCoeff() < 1e-15);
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
    CHECK((tr.u_eq[k] - ff).cwiseAbs().maxCoeff() < 1e-15);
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

TEMPLATE_PRODUCT_TEST_CASE("baselines hold the last output and raise fault() on NaN, inf or an absurd state",
                           "", (ModelSlidingModeController, ComputedTorqueController, PidController),
                           (float, double)) {
  using C = TestType;
  using S = typename std::decay_t<decltype(C().u())>::Scalar;
  using V = JointVector<S>;
  C c, twin;
  const auto ref = defaultReference().cast<S>();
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
  const V3 th0 = defaultReference().evaluate(0.0).theta;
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
      ReferenceSample<float> r;
      r.theta = td.ref[k].theta.template cast<float>();
      r.omega = td.ref[k].omega.template cast<float>();
      r.alpha = td.ref[k].alpha.template cast<float>();
      const V3 uf = cf.step(x, r).template cast<double>();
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

#endif  // FINGERSMC_TEST_NO_MALLOC
