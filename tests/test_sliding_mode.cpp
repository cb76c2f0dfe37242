// SPDX-License-Identifier: BSD-3-Clause
// The paper's sliding-mode controller (spec 5, 7) against a perfect-model
// plant integrated inside the test by a fixed-step RK4 (200 substeps per
// 1 ms sample), independent of fingersmc::sim.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <string>
#include <type_traits>
#include <unsupported/Eigen/MatrixFunctions>
#include <vector>

#include "fingersmc/io/reference_fit.hpp"
#include "fingersmc/sliding_mode.hpp"

using namespace fingersmc;
using V3 = JointVector<double>;
using M3 = JointMatrix<double>;
using Smc = SlidingModeController<double>;

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
constexpr double kDt = 1e-3;     // spec 7
constexpr int kSamples = 960;    // 0.96 s, the last data sample
constexpr int kFaultTick = 500;  // t_fault = 0.5 s (spec 7)

// The plant of eq. (1), integrated with u held over each sample (spec 5).
// The PIP Coulomb fault (spec 3) is approximated by a smooth
// -mu tanh(th2' / eps): with eps = 1e-3 rad/s the maxima below differ from
// eps = 1e-2 rad/s by under 1e-4 deg, and h = 5 us keeps RK4 stable on it.
struct Plant {
  Model<double> model{};
  double mu_Nm = 0.0;
  double eps_rad_s = 1e-3;
  int substeps = 200;

  void advance(bool fault_on, V3& th, V3& w, const V3& u) const {
    const double h = kDt / substeps;
    auto acc = [&](const V3& q, const V3& dq) {
      V3 tau = V3::Zero();
      if (fault_on) tau(1) = -mu_Nm * std::tanh(dq(1) / eps_rad_s);
      return forwardDynamics(model, q, dq, u, tau);
    };
    for (int i = 0; i < substeps; ++i) {
      const V3 k1q = w, k1w = acc(th, w);
      const V3 k2q = w + 0.5 * h * k1w, k2w = acc(th + 0.5 * h * k1q, w + 0.5 * h * k1w);
      const V3 k3q = w + 0.5 * h * k2w, k3w = acc(th + 0.5 * h * k2q, w + 0.5 * h * k2w);
      const V3 k4q = w + h * k3w, k4w = acc(th + h * k3q, w + h * k3w);
      th += h / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
      w += h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w);
    }
  }
};

struct Trace {
  std::vector<V3> e, sigma, u, u_eq_hat, theta, omega;
  std::vector<ReferenceSample<double>> ref;
  V3 maxAbsError() const {
    V3 m = V3::Zero();
    for (const V3& x : e) m = m.cwiseMax(x.cwiseAbs());
    return m;
  }
  V3 maxAbsError(std::size_t from, std::size_t to) const {
    V3 m = V3::Zero();
    for (std::size_t k = from; k < to && k < e.size(); ++k) m = m.cwiseMax(e[k].cwiseAbs());
    return m;
  }
};

const PolynomialReference<double>& defaultReference() {
  static const PolynomialReference<double> p =
      io::fitReference(
          io::readReferenceCsv(std::string(FINGERSMC_SOURCE_DIR) + "/data/index_finger_closing.csv"))
          .polynomial;
  return p;
}

// Closed loop: sample k at t_k = k dt (spec 7), the controller in scalar S
// (state and reference rounded to S), the plant in double.
template <class Controller, class RefFn>
Trace runLoop(Controller& c, const Plant& plant, RefFn reference, V3 th, V3 w, int samples,
              int fault_tick = kFaultTick) {
  using S = typename std::decay_t<decltype(c.u())>::Scalar;
  Trace tr;
  c.reset(th.cast<S>());
  for (int k = 0; k <= samples; ++k) {
    const ReferenceSample<double> r = reference(k);
    JointState<S> x;
    x.theta = th.cast<S>();
    x.omega = w.cast<S>();
    ReferenceSample<S> rs;
    rs.theta = r.theta.cast<S>();
    rs.omega = r.omega.cast<S>();
    rs.alpha = r.alpha.cast<S>();
    const V3 u = c.step(x, rs).template cast<double>();
    tr.e.push_back(r.theta - th);
    tr.sigma.push_back(c.sigma().template cast<double>());
    tr.u.push_back(u);
    tr.u_eq_hat.push_back(c.uEqHat().template cast<double>());
    tr.theta.push_back(th);
    tr.omega.push_back(w);
    tr.ref.push_back(r);
    if (k < samples) plant.advance(plant.mu_Nm > 0.0 && k >= fault_tick, th, w, u);
  }
  return tr;
}

auto defaultRef() {
  return [](int k) { return defaultReference().evaluate(k * kDt); };
}

// The paper scenario (spec 7): th(0) = th_r(0), th'(0) = 0.
template <class Controller>
Trace runDefault(Controller& c, double mu_Nm = 5e-4, const Plant* custom = nullptr) {
  Plant plant = custom ? *custom : Plant{};
  plant.mu_Nm = mu_Nm;
  return runLoop(c, plant, defaultRef(), defaultReference().evaluate(0.0).theta, V3::Zero(), kSamples);
}

// The sampled loop of spec 5 linearized about a rest pose th_r (constant
// reference): e'' = M^-1 (G_r - u) - M^-1 K e - M^-1 B e', K = dG/dth,
// B the viscous friction, discretized exactly for a ZOH by the matrix
// exponential; filter and control law as spec 5 writes them. The state is
// (e, e', u_eq_hat_{k-1} - G_r, u_{k-1} - G_r).
struct LinearizedLoop {
  Eigen::Matrix<double, 12, 12> T;
  Eigen::Matrix<double, 3, 12> sigma_row;

  LinearizedLoop(const V3& th_r, const V3& lambda, const V3& gamma, double dt, double tau) {
    const Model<double> m;
    const M3 M = massMatrix(m, Trig<double>(th_r));
    const M3 Mi = M.inverse();
    M3 K;
    const double h = 1e-6;  // central differences of G: error ~ h^2 G''' ~ 1e-14
    for (int j = 0; j < 3; ++j) {
      V3 a = th_r, b = th_r;
      a(j) += h;
      b(j) -= h;
      K.col(j) = (gravityVector(m, Trig<double>(a)) - gravityVector(m, Trig<double>(b))) / (2 * h);
    }
    Eigen::Matrix<double, 9, 9> aug = Eigen::Matrix<double, 9, 9>::Zero();
    aug.block<3, 3>(0, 3).setIdentity();
    aug.block<3, 3>(3, 0) = -Mi * K;
    aug.block<3, 3>(3, 3) = -Mi * M3(m.params().viscous_Nms.asDiagonal());
    aug.block<3, 3>(3, 6) = -Mi;
    const Eigen::Matrix<double, 9, 9> E = (aug * dt).exp();
    const double p = std::exp(-dt / tau);
    Eigen::Matrix<double, 3, 6> S;
    S << M3(lambda.asDiagonal()), M3::Identity();
    Eigen::Matrix<double, 3, 12> filt = Eigen::Matrix<double, 3, 12>::Zero();
    filt.block<3, 3>(0, 6) = p * M3::Identity();  // spec 5 filter
    filt.block<3, 3>(0, 9) = (1 - p) * M3::Identity();
    Eigen::Matrix<double, 3, 12> control = filt;  // eq. (16)
    control.block<3, 6>(0, 0) += M * gamma.asDiagonal() * S;
    T.setZero();
    T.block<6, 12>(0, 0) = E.block<6, 3>(0, 6) * control;
    T.block<6, 6>(0, 0) += E.block<6, 6>(0, 0);
    T.block<3, 12>(6, 0) = filt;
    T.block<3, 12>(9, 0) = control;
    sigma_row.setZero();
    sigma_row.block<3, 6>(0, 0) = S;
  }
  double spectralRadius() const { return T.eigenvalues().cwiseAbs().maxCoeff(); }
};

constexpr double kDeg = 3.14159265358979323846 / 180.0;
const V3 kMidPose(46.8 * kDeg, 73.8 * kDeg, 45.1 * kDeg);  // the default reference at 0.5 s

}  // namespace

TEST_CASE("sigma follows the linearized sampled loop of spec 5 and decays") {
  const Smc::Options o;
  Smc c(o);
  const V3 e0(1e-4, -2e-4, 1.5e-4);  // small, so the linearization holds
  const V3 th0 = kMidPose - e0;
  Plant plant;
  ReferenceSample<double> hold;
  hold.theta = kMidPose;
  const Trace tr = runLoop(
      c, plant, [&](int) { return hold; }, th0, V3::Zero(), 400);

  const LinearizedLoop lin(kMidPose, o.lambda_per_s, o.gamma_per_s, o.dt_s, o.filter_tau_s);
  // Initial state: e0, e'0 = 0, and the gravity start G(th(0)) - G(th_r)
  // for both filter states (spec 7).
  const Model<double> m;
  const V3 dG = gravityVector(m, Trig<double>(th0)) - gravityVector(m, Trig<double>(kMidPose));
  Eigen::Matrix<double, 12, 1> z;
  z << e0, V3::Zero(), dG, dG;
  double sigma_max = 0.0;
  for (const V3& s : tr.sigma) sigma_max = std::max(sigma_max, s.cwiseAbs().maxCoeff());
  for (int k = 0; k <= 400; ++k) {
    const V3 predicted = lin.sigma_row * z;
    // Second-order terms (Coriolis, M(th) and G(th) beyond linear) are
    // O(|e0|) = 2e-4 relative to the first-order ones: 1e-3 of max |sigma|.
    INFO("k = " << k);
    CHECK((tr.sigma[static_cast<std::size_t>(k)] - predicted).cwiseAbs().maxCoeff() < 1e-3 * sigma_max);
    z = lin.T * z;
  }
  // It decays: the slowest mode has |z| = 0.982^k; after 0.4 s sigma and e
  // are below 1% of their start.
  CHECK(tr.sigma.back().cwiseAbs().maxCoeff() < 1e-2 * sigma_max);
  CHECK(tr.e.back().cwiseAbs().maxCoeff() < 1e-2 * e0.cwiseAbs().maxCoeff());
}

TEST_CASE("sampled loop is stable with Lambda 50 and unstable with Lambda 100 at 1 kHz (spec 7)") {
  const Smc::Options o;
  for (const V3& pose : {V3(defaultReference().evaluate(0.0).theta), kMidPose}) {
    // The linearized loop: spectral radius 0.980..0.982 for Lambda = 50,
    // 1.003..1.005 for 100. The margins 0.99 and 1.001 are a tenth of the
    // distance to 1, far above the round-off of a 12x12 eigenvalue problem.
    CHECK(LinearizedLoop(pose, V3::Constant(50), o.gamma_per_s, 1e-3, 1e-3).spectralRadius() < 0.99);
    CHECK(LinearizedLoop(pose, V3::Constant(100), o.gamma_per_s, 1e-3, 1e-3).spectralRadius() > 1.001);
  }
  // Spec 7: with Lambda = 50 the sampled loop is stable up to about 1.66 ms.
  CHECK(LinearizedLoop(kMidPose, V3::Constant(50), o.gamma_per_s, 1.6e-3, 1e-3).spectralRadius() < 1.0);
  CHECK(LinearizedLoop(kMidPose, V3::Constant(50), o.gamma_per_s, 1.7e-3, 1e-3).spectralRadius() > 1.0);

  // The nonlinear loop on the default reference (fault-free) shows it.
  Smc::Options o100;
  o100.lambda_per_s.setConstant(100);
  Smc c50(o), c100(o100);
  const Trace t50 = runDefault(c50, 0.0);
  const Trace t100 = runDefault(c100, 0.0);
  // Lambda = 50: the fault-free maxima are 0.052/0.083/0.147 deg.
  CHECK(t50.maxAbsError().maxCoeff() * kRadToDeg < 0.2);
  // Lambda = 100: the MCP error grows (0.37 deg at 0.5 s, 3 deg at 0.9 s)
  // instead of settling; a growth of 3x between the two windows and 1 deg
  // are far from what a stable loop does (t50 stays under 0.06 deg there).
  const double early = t100.maxAbsError(400, 500)(0), late = t100.maxAbsError(860, 961)(0);
  CHECK(late > 3.0 * early);
  CHECK(late * kRadToDeg > 1.0);
  CHECK(t50.maxAbsError(860, 961)(0) * kRadToDeg < 0.06);
}

TEST_CASE("default closed loop with the PIP fault gives the spec 7 maxima") {
  Smc c;
  const Trace tr = runDefault(c, 5e-4);
  const V3 max_deg = tr.maxAbsError() * kRadToDeg;
  // Spec 7: about 0.062 / 0.188 / 0.238 deg from an independent
  // implementation (this loop gives 0.0624 / 0.1884 / 0.2375). 1e-3 deg is
  // half a unit in the spec's last digit plus the tanh smoothing's 1e-4.
  CHECK(max_deg(0) == Approx(0.062).margin(1e-3));
  CHECK(max_deg(1) == Approx(0.188).margin(1e-3));
  CHECK(max_deg(2) == Approx(0.238).margin(1e-3));
  CHECK(c.faultCount() == 0);

  // Without the fault the PIP error is well under half (0.083 deg).
  Smc clean;
  const Trace tc = runDefault(clean, 0.0);
  CHECK(tc.maxAbsError()(1) * kRadToDeg < 0.1);
  CHECK(clean.faultCount() == 0);
}

TEST_CASE("tracking converges once the default reference comes to rest") {
  // Run on past the last sample (0.96 s) to 1.5 s: the reference holds the
  // end value (spec 6), and the error must die out. The velocity step of
  // the reference at 0.96 s excites the loop; 0.44 s later (the slowest
  // mode decays as 0.982^k, 0.982^440 = 3e-4) 3e-5 deg is left, against
  // 0.07 deg near 0.9 s: 1e-3 deg fails any loop that does not settle.
  Smc c;
  Plant plant;
  const Trace tr = runLoop(c, plant, defaultRef(), defaultReference().evaluate(0.0).theta, V3::Zero(), 1500);
  CHECK(tr.maxAbsError(1400, 1501).maxCoeff() * kRadToDeg < 1e-3);
  CHECK(tr.sigma.back().cwiseAbs().maxCoeff() < 1e-4);
}

TEST_CASE("a stronger PIP fault gives the paper's PIP error (spec 7)") {
  Smc c;
  const Trace tr = runDefault(c, 2e-3);
  // Spec 7: with mu = 2e-3 N m the PIP error is about 0.77 deg; 0.02 deg
  // covers the spec's two digits and the tanh smoothing.
  CHECK(tr.maxAbsError()(1) * kRadToDeg == Approx(0.77).margin(0.02));
}

TEST_CASE("u_eq_hat and u follow eqs. (15) and (16) at every sample") {
  Smc::Options o;
  o.filter_tau_s = 2e-3;  // not the default, so p differs from exp(-1)
  Smc c(o);
  const Trace tr = runDefault(c, 5e-4);
  const double p = std::exp(-o.dt_s / o.filter_tau_s);
  const Model<double> m;
  // u_{-1} = u_eq_hat_{-1} = G(th(0)) (spec 7, gravity start).
  V3 u_prev = gravityVector(m, Trig<double>(tr.theta[0]));
  V3 uh_prev = u_prev;
  for (std::size_t k = 0; k < tr.u.size(); ++k) {
    const V3 sigma =
        o.lambda_per_s.cwiseProduct(tr.ref[k].theta - tr.theta[k]) + (tr.ref[k].omega - tr.omega[k]);
    const V3 uh = p * uh_prev + (1 - p) * u_prev;
    const V3 u = uh + massMatrix(m, Trig<double>(tr.theta[k])) * o.gamma_per_s.cwiseProduct(sigma);
    // Round-off of a few operations on O(1e-3) N m torques: 1e-15 N m.
    CHECK((tr.sigma[k] - sigma).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((tr.u_eq_hat[k] - uh).cwiseAbs().maxCoeff() < 1e-15);
    CHECK((tr.u[k] - u).cwiseAbs().maxCoeff() < 1e-15);
    u_prev = tr.u[k];  // the recursion is fed with the controller's own u
    uh_prev = tr.u_eq_hat[k];
  }
}

TEST_CASE("backward-Euler and cold-start options change the filter as documented") {
  Smc::Options o;
  o.discretization = FilterDiscretization::backward_euler;
  o.filter_start = FilterStart::zero;
  Smc c(o);
  CHECK(c.filterPole() == Approx(0.5));  // T / (T + dt), T = dt
  const V3 th0 = defaultReference().evaluate(0.0).theta;
  c.reset(th0);
  CHECK(c.u().isZero(0.0));  // cold start
  JointState<double> x;
  x.theta = th0;
  const auto r = defaultReference().evaluate(0.0);
  const V3 u = c.step(x, r);
  // Cold start: u_eq_hat_0 = 0, so u_0 = M Gamma sigma_0 alone.
  CHECK(c.uEqHat().isZero(0.0));
  const Model<double> m;
  const V3 expect = massMatrix(m, Trig<double>(th0)) * o.gamma_per_s.cwiseProduct(r.omega);
  CHECK((u - expect).cwiseAbs().maxCoeff() < 1e-15);
  Smc g;  // default: gravity start
  g.reset(th0);
  CHECK((g.u() - gravityVector(m, Trig<double>(th0))).cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("float and double step() agree over a whole run") {
  Smc cd;
  const Trace td = runDefault(cd, 5e-4);
  // (a) The same measured states fed to a float controller: its output
  // follows the double one within float round-off. u is O(5e-3) N m; the
  // filter (|p| < 1) forgets old rounding, so 1e-5 of max |u| holds.
  SlidingModeController<float> cf;
  cf.reset(td.theta[0].cast<float>());
  double u_max = 0.0, diff = 0.0;
  for (std::size_t k = 0; k < td.u.size(); ++k) {
    JointState<float> x;
    x.theta = td.theta[k].cast<float>();
    x.omega = td.omega[k].cast<float>();
    ReferenceSample<float> r;
    r.theta = td.ref[k].theta.cast<float>();
    r.omega = td.ref[k].omega.cast<float>();
    r.alpha = td.ref[k].alpha.cast<float>();
    const V3 uf = cf.step(x, r).cast<double>();
    u_max = std::max(u_max, td.u[k].cwiseAbs().maxCoeff());
    diff = std::max(diff, (uf - td.u[k]).cwiseAbs().maxCoeff());
  }
  // sigma = Lambda e + e' cancels angles of O(1) rad to errors of 1e-3
  // rad: float loses three digits there, hence 1e-3 of max |u|.
  CHECK(diff < 1e-3 * u_max);
  // (b) A float controller closing the loop tracks as the double one: the
  // maxima agree within 0.005 deg (float angle resolution is 1e-5 deg near
  // 1.7 rad; the loop amplifies it through Lambda and Gamma).
  SlidingModeController<float> cf2;
  const Trace tf = runDefault(cf2, 5e-4);
  CHECK(((tf.maxAbsError() - td.maxAbsError()) * kRadToDeg).cwiseAbs().maxCoeff() < 5e-3);
  CHECK(cf2.faultCount() == 0);
}

TEMPLATE_TEST_CASE("fed NaN, inf or an absurd state step() holds the last output and raises fault()", "",
                   float, double) {
  using S = TestType;
  using V = JointVector<S>;
  SlidingModeController<S> c, twin;
  const auto ref = defaultReference().cast<S>();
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
  const V3 th0 = defaultReference().evaluate(0.0).theta;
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

TEST_CASE("controller model may differ from the plant (mismatch study)") {
  // The plant is 30% heavier and has 3x the friction of the controller's
  // model; the SMC does not compute u_eq from the model, so it still tracks.
  Plant heavy;
  Params<double> pp;
  pp.mass_kg *= 1.3;
  pp.inertia_kgm2 *= 1.3;
  pp.viscous_Nms *= 3.0;
  heavy.model = Model<double>(pp);
  Smc nominal;
  const Trace tm = runDefault(nominal, 5e-4, &heavy);
  Smc perfect;
  const Trace tp = runDefault(perfect, 5e-4);
  // It differs from the matched run, and stays within 2x of it (SMC
  // robustness; the mismatched maxima are 0.07/0.21/0.27 deg here).
  CHECK((tm.maxAbsError() - tp.maxAbsError()).cwiseAbs().maxCoeff() > 1e-6);
  CHECK((tm.maxAbsError().array() < 2.0 * tp.maxAbsError().array()).all());

  // The controller's own model sets M in eq. (16) and the gravity start.
  Smc::Options o;
  o.model = pp;
  Smc c(o);
  const V3 th0(0.2, 0.3, 0.1);
  c.reset(th0);
  CHECK((c.u() - gravityVector(Model<double>(pp), Trig<double>(th0))).cwiseAbs().maxCoeff() == 0.0);
  JointState<double> x;
  x.theta = th0;
  ReferenceSample<double> r;
  r.omega = V3(1, 1, 1);
  r.theta = th0;
  const V3 u = c.step(x, r);
  const V3 uh = c.uEqHat();
  const V3 expect = uh + massMatrix(Model<double>(pp), Trig<double>(th0)) * o.gamma_per_s;
  CHECK((u - expect).cwiseAbs().maxCoeff() < 1e-15);
}

TEST_CASE("the tendon-force step returns the same torque and forces that produce it") {
  Smc a, b;
  const V3 th0 = defaultReference().evaluate(0.0).theta;
  a.reset(th0);
  b.reset(th0);
  JointState<double> x;
  x.theta = th0;
  for (int k = 0; k < 20; ++k) {
    const auto r = defaultReference().evaluate(k * kDt);
    TendonForces<double> f;
    const V3 ua = a.step(x, r, f);
    const V3 ub = b.step(x, r);
    CHECK(ua == ub);
    CHECK(a.allocationStatus() == Status::ok);
    CHECK((f.flexor.array() >= 0.0).all());
    CHECK((f.extensor.array() >= 0.0).all());
    // R(th) F reproduces u (spec 4), to round-off of forces near 1 N.
    const TendonMap<double> R = tendonMap(a.model(), Trig<double>(x.theta));
    const V3 back = R.flexor * f.flexor + R.extensor * f.extensor;
    CHECK((back - ua).cwiseAbs().maxCoeff() < 1e-15);
    x.theta += V3::Constant(1e-3);
  }
}
