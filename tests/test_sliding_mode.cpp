// SPDX-License-Identifier: BSD-3-Clause
// The paper's sliding-mode controller (spec 5, 7) in closed loop: the
// sampled loop's dynamics and stability, the spec 7 maxima, its control
// law at every sample, float against double, a model mismatch and the
// tendon-force step, against the RK4 test plant (tests/support), which is
// independent of fingersmc::sim.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "fingersmc/sliding_mode.hpp"
#include "support/closed_loop.hpp"

using namespace fingersmc;
using namespace fingersmc::test;
using V3 = JointVector<double>;
using M3 = JointMatrix<double>;
using Smc = SlidingModeController<double>;
using Plant = Rk4Plant;

namespace {

// The paper scenario (spec 7): th(0) = th_r(0), th'(0) = 0.
template <class Controller>
Trace runDefault(Controller& c, double mu_Nm = 5e-4, const Plant* custom = nullptr) {
  Plant plant = custom ? *custom : Plant{};
  plant.mu_Nm = mu_Nm;
  return runLoop(c, plant, defaultRef(), paperReference().evaluate(0.0).theta, V3::Zero(), kSamples);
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

constexpr double kDeg = Constants<double>::deg_to_rad;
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
  for (const V3& pose : {V3(paperReference().evaluate(0.0).theta), kMidPose}) {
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
  const Trace tr = runLoop(c, plant, defaultRef(), paperReference().evaluate(0.0).theta, V3::Zero(), 1500);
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
  const V3 th0 = paperReference().evaluate(0.0).theta;
  c.reset(th0);
  CHECK(c.u().isZero(0.0));  // cold start
  JointState<double> x;
  x.theta = th0;
  const auto r = paperReference().evaluate(0.0);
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
    const V3 uf = cf.step(x, td.ref[k].cast<float>()).cast<double>();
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
  const V3 th0 = paperReference().evaluate(0.0).theta;
  a.reset(th0);
  b.reset(th0);
  JointState<double> x;
  x.theta = th0;
  for (int k = 0; k < 20; ++k) {
    const auto r = paperReference().evaluate(k * kDt);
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