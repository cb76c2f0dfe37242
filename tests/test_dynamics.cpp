// SPDX-License-Identifier: BSD-3-Clause
// Tests of dynamics.hpp (spec 3, paper eq. (1)) against an independent
// Lagrangian written in this file from the energies of spec 3 alone: the
// centres of mass are spelled out here, their velocities come from
// complex-step differentiation, and M, C, G are recovered by finite
// differences of T, V and the Rayleigh function. Nothing here reuses the
// closed forms of dynamics.hpp or the constants of model.hpp.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <complex>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "fingersmc/dynamics.hpp"

namespace {

using fingersmc::JointMatrix;
using fingersmc::JointVector;
using fingersmc::Model;
using fingersmc::Params;
using fingersmc::Trig;
using Vec = JointVector<double>;
using Mat = JointMatrix<double>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// ---- the independent Lagrangian (spec 3) ---------------------------------

/// Centres of mass of spec 3, p_c1 = a e1, p_c2 = L1 e1 + b e12,
/// p_c3 = L1 e1 + L2 e12 + c e123, for a real or complex angle type.
template <class T>
std::array<std::array<T, 2>, 3> comPositions(const Params<double>& p, const std::array<T, 3>& th) {
  using std::cos;
  using std::sin;
  const T t1 = th[0], t12 = th[0] + th[1], t123 = th[0] + th[1] + th[2];
  const double L1 = p.length_m(0), L2 = p.length_m(1);
  const double a = p.com_m(0), b = p.com_m(1), c = p.com_m(2);
  std::array<std::array<T, 2>, 3> r;
  r[0] = {a * cos(t1), a * sin(t1)};
  r[1] = {L1 * cos(t1) + b * cos(t12), L1 * sin(t1) + b * sin(t12)};
  r[2] = {L1 * cos(t1) + L2 * cos(t12) + c * cos(t123), L1 * sin(t1) + L2 * sin(t12) + c * sin(t123)};
  return r;
}

/// T = sum 1/2 M_i |p_ci'|^2 + 1/2 I_i w_i^2 (spec 3). The velocity
/// p_ci' = d/ds p_ci(th + s th') at s = 0 by complex step (Im f(x + ih)/h):
/// exact to round-off, no subtractive cancellation.
double kineticLagrangian(const Params<double>& p, const Vec& th, const Vec& w) {
  const double h = 1e-30;
  std::array<std::complex<double>, 3> z;
  for (int i = 0; i < 3; ++i) z[static_cast<std::size_t>(i)] = {th(i), h * w(i)};
  const auto pc = comPositions(p, z);
  const double rate[3] = {w(0), w(0) + w(1), w(0) + w(1) + w(2)};  // spec 3, absolute link rates
  double T = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double vx = pc[i][0].imag() / h, vy = pc[i][1].imag() / h;
    const int k = static_cast<int>(i);
    T += 0.5 * p.mass_kg(k) * (vx * vx + vy * vy) + 0.5 * p.inertia_kgm2(k) * rate[i] * rate[i];
  }
  return T;
}

/// V = -sum M_i g . p_ci (spec 3).
double potentialLagrangian(const Params<double>& p, const Vec& th) {
  const auto pc = comPositions(p, std::array<double, 3>{th(0), th(1), th(2)});
  double V = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    V -= p.mass_kg(static_cast<int>(i)) * (p.gravity_mps2(0) * pc[i][0] + p.gravity_mps2(1) * pc[i][1]);
  }
  return V;
}

/// Rayleigh dissipation D = 1/2 sum b_i th_i'^2 (viscous friction on the
/// relative joint rates, spec 2).
double rayleigh(const Params<double>& p, const Vec& w) {
  return 0.5 * (p.viscous_Nms.array() * w.array() * w.array()).sum();
}

/// Mass matrix as the Hessian of T in th'. T is a quadratic form in th', so
/// the second difference with unit step is exact (up to round-off):
/// M_ij = (T(e_i + e_j) - T(e_i - e_j)) / 2.
Mat massFromEnergy(const Params<double>& p, const Vec& th) {
  Mat M;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Vec ei = Vec::Unit(i), ej = Vec::Unit(j);
      M(i, j) = 0.5 * (kineticLagrangian(p, th, ei + ej) - kineticLagrangian(p, th, ei - ej));
    }
  return M;
}

/// dT/dth' by the central difference with unit step: exact for a quadratic.
Vec momentum(const Params<double>& p, const Vec& th, const Vec& w) {
  Vec r;
  for (int i = 0; i < 3; ++i)
    r(i) = 0.5 * (kineticLagrangian(p, th, w + Vec::Unit(i)) - kineticLagrangian(p, th, w - Vec::Unit(i)));
  return r;
}

/// Five-point central difference f'(0) ~ (f(-2h) - 8f(-h) + 8f(h) - f(2h)) / 12h,
/// error O(h^4).
/// The result is evaluated here (no Eigen expression outlives the values).
template <class F>
auto fivePoint(F f, double h) -> decltype(f(0.0)) {
  const decltype(f(0.0)) r = (f(-2 * h) - 8.0 * f(-h) + 8.0 * f(h) - f(2 * h)) / (12.0 * h);
  return r;
}

/// The generalized force Q = d/dt dT/dth' - dT/dth + dD/dth' along the motion
/// th(t) = th0 + t w0 + t^2/2 a0 at t = 0 (Lagrange's equations with
/// Rayleigh dissipation). By spec 3 it must equal M a0 + C(th0, w0).
Vec lagrangeForce(const Params<double>& p, const Vec& th0, const Vec& w0, const Vec& a0) {
  const double h = 1e-4;  // [s] and [rad]; five-point error ~ h^4, round-off ~ eps/h
  const Vec ddt = fivePoint(
      [&](double t) -> Vec { return momentum(p, th0 + t * w0 + 0.5 * t * t * a0, w0 + t * a0); }, h);
  Vec dTdth, dDdw;
  for (int i = 0; i < 3; ++i) {
    dTdth(i) = fivePoint([&](double s) { return kineticLagrangian(p, th0 + s * Vec::Unit(i), w0); }, h);
    dDdw(i) = 0.5 * (rayleigh(p, w0 + Vec::Unit(i)) - rayleigh(p, w0 - Vec::Unit(i)));  // exact: quadratic
  }
  return ddt - dTdth + dDdw;
}

/// G = dV/dth by five-point differences.
Vec gravityFromEnergy(const Params<double>& p, const Vec& th) {
  Vec G;
  for (int i = 0; i < 3; ++i)
    G(i) = fivePoint([&](double s) { return potentialLagrangian(p, th + s * Vec::Unit(i)); }, 1e-4);
  return G;
}

// ---- random configurations -----------------------------------------------

/// Joint angles across the anatomical ranges (MCP 0-90, PIP 0-110, DIP 0-80
/// deg) widened by 45 deg on both sides, or anywhere on the circle.
struct Sampler {
  std::mt19937 rng{20070601u};  // fixed seed: reproducible failures
  Vec angles() {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double lo[3] = {-45.0, -45.0, -45.0}, hi[3] = {135.0, 155.0, 125.0};
    Vec th;
    for (int i = 0; i < 3; ++i) th(i) = (lo[i] + (hi[i] - lo[i]) * u(rng)) * kDeg;
    return th;
  }
  Vec anywhere() {
    std::uniform_real_distribution<double> u(-kPi, kPi);
    return Vec(u(rng), u(rng), u(rng));
  }
  /// Rates up to 20 rad/s (a fast finger closes in about 0.1 s).
  Vec rates() {
    std::uniform_real_distribution<double> u(-20.0, 20.0);
    return Vec(u(rng), u(rng), u(rng));
  }
  Vec accelerations() {
    std::uniform_real_distribution<double> u(-500.0, 500.0);
    return Vec(u(rng), u(rng), u(rng));
  }
};

double relErr(const Mat& a, const Mat& b) { return (a - b).norm() / b.norm(); }
double relErr(const Vec& a, const Vec& b) { return (a - b).norm() / b.norm(); }

}  // namespace

TEST_CASE("mass matrix is symmetric positive definite across and beyond the joint ranges") {
  const Model<double> model;
  Sampler s;
  for (int n = 0; n < 2000; ++n) {
    const Vec th = n % 2 ? s.angles() : s.anywhere();
    const Mat M = fingersmc::massMatrix(model, Trig<double>(th));
    INFO("theta [deg] = " << (th / kDeg).transpose());
    // Symmetry is exact by construction: M(i,j) and M(j,i) are the same number.
    CHECK((M - M.transpose()).cwiseAbs().maxCoeff() == 0.0);
    // Positive definite: the smallest eigenvalue is bounded away from zero.
    // Its physical lower bound is the distal link's own inertia scaled by the
    // chain; we ask for at least 1e-3 of the smallest diagonal entry, which is
    // far above the eigen-solver's round-off (~1e-16 of the largest).
    const Eigen::SelfAdjointEigenSolver<Mat> eig(M);
    CHECK(eig.eigenvalues().minCoeff() > 1e-3 * M.diagonal().minCoeff());
    CHECK(fingersmc::Ldlt3<double>(M).positive());
  }
}

TEST_CASE("mass matrix equals the Hessian of the kinetic energy in the joint rates") {
  const Model<double> model;
  Sampler s;
  for (int n = 0; n < 200; ++n) {
    const Vec th = n % 2 ? s.angles() : s.anywhere();
    INFO("theta [deg] = " << (th / kDeg).transpose());
    // Tolerance 1e-12 relative: the unit-step second difference of a
    // quadratic is exact, leaving only round-off of a sum of ~10 terms.
    CHECK(relErr(fingersmc::massMatrix(model, Trig<double>(th)), massFromEnergy(model.params(), th)) < 1e-12);
  }
}

TEST_CASE("Coriolis, centrifugal and viscous terms equal Lagrange's equations of the energies") {
  const Model<double> model;
  Sampler s;
  for (int n = 0; n < 200; ++n) {
    const Vec th = n % 2 ? s.angles() : s.anywhere();
    const Vec w = s.rates();
    const Trig<double> t(th);
    INFO("theta [deg] = " << (th / kDeg).transpose() << ", omega [rad/s] = " << w.transpose());
    // With th'' = 0 Lagrange's equations give C alone. Tolerance 1e-8
    // relative: the five-point differences with h = 1e-4 err by ~h^4 = 1e-16
    // in truncation and ~eps T / h ~ 1e-12 of |C| in round-off; a wrong sign
    // or factor in one Coriolis term changes C by O(1).
    const Vec C = fingersmc::coriolisVector(model, t, w);
    CHECK(relErr(C, lagrangeForce(model.params(), th, w, Vec::Zero())) < 1e-8);
    // The friction part alone is b .* th' (Rayleigh function).
    CHECK(relErr(Vec(C - fingersmc::coriolisCentrifugal(model, t, w)),
                 Vec(model.params().viscous_Nms.cwiseProduct(w))) < 1e-15);
    // And along an accelerating motion the whole left side M th'' + C.
    const Vec a = s.accelerations();
    const Vec lhs = fingersmc::massMatrix(model, t) * a + C;
    CHECK(relErr(lhs, lagrangeForce(model.params(), th, w, a)) < 1e-8);
  }
}

TEST_CASE("Coriolis terms without friction are quadratic in the rates and vanish at rest") {
  const Model<double> model;
  Sampler s;
  for (int n = 0; n < 100; ++n) {
    const Vec th = s.angles(), w = s.rates();
    const Trig<double> t(th);
    const Vec c1 = fingersmc::coriolisCentrifugal(model, t, w);
    // c(th, k w) = k^2 c(th, w): tolerance 1e-14 relative (round-off only).
    CHECK(relErr(Vec(fingersmc::coriolisCentrifugal(model, t, Vec(3.0 * w))), Vec(9.0 * c1)) < 1e-14);
    CHECK(fingersmc::coriolisCentrifugal(model, t, Vec::Zero()).norm() == 0.0);
  }
}

TEST_CASE("gravity vector equals the gradient of the potential energy for any gravity direction") {
  Sampler s;
  std::uniform_real_distribution<double> dir(-kPi, kPi);
  for (int n = 0; n < 200; ++n) {
    Params<double> p;
    const double phi = dir(s.rng);
    p.gravity_mps2 = 9.81 * fingersmc::Vector2<double>(std::cos(phi), std::sin(phi));
    const Model<double> model(p);
    const Vec th = n % 2 ? s.angles() : s.anywhere();
    INFO("theta [deg] = " << (th / kDeg).transpose() << ", gravity angle [deg] = " << phi / kDeg);
    const Vec G = fingersmc::gravityVector(model, Trig<double>(th));
    // Tolerance 1e-9 of |G|: five-point truncation ~ h^4 V ~ 1e-16 and
    // round-off ~ eps V / h ~ 1e-12 of |G|, except where G is near zero, so
    // the scale is the largest torque any direction could give (sum of
    // first moments times g), about 3.7e-3 N m.
    const double scale = 9.81 * (p.mass_kg(0) * p.com_m(0) + p.mass_kg(1) * (p.length_m(0) + p.com_m(1)) +
                                 p.mass_kg(2) * (p.length_m(0) + p.length_m(1) + p.com_m(2)));
    CHECK((G - gravityFromEnergy(p, th)).norm() < 1e-9 * scale);
    // The potential energy of dynamics.hpp is the same function (to round-off).
    CHECK(std::abs(fingersmc::potentialEnergy(model, th) - potentialLagrangian(p, th)) < 1e-15 * scale);
  }
}

TEST_CASE("gravity along the straight finger gives no torque; gravity across it gives the hand values") {
  Params<double> p;
  p.gravity_mps2 = fingersmc::Vector2<double>(9.81, 0.0);  // along +x, the metacarpal
  const Vec zero = Vec::Zero();
  // Every centre of mass lies on the x axis at th = 0: gravity along x has
  // no lever arm. Tolerance 1e-20 N m: the products with sin(0) = 0 vanish
  // exactly, so only exact zeros are expected.
  CHECK(fingersmc::gravityVector(Model<double>(p), Trig<double>(zero)).cwiseAbs().maxCoeff() < 1e-20);
  p.gravity_mps2 = fingersmc::Vector2<double>(-9.81, 0.0);
  CHECK(fingersmc::gravityVector(Model<double>(p), Trig<double>(zero)).cwiseAbs().maxCoeff() < 1e-20);
  // Gravity along +x with the finger at th = (90, 0, 0) deg: the finger points
  // along +y and a flexion dth_1 moves a point at distance d from the MCP by
  // dx = -d dth_1, so G_1 = dV/dth_1 = g sum M_k d_1k > 0 (gravity extends
  // the finger); the same sums as G(0) under the default gravity (0, -9.81).
  p.gravity_mps2 = fingersmc::Vector2<double>(9.81, 0.0);
  const Vec th90(90 * kDeg, 0, 0);
  const Vec G90 = fingersmc::gravityVector(Model<double>(p), Trig<double>(th90));
  // Tolerance 1e-12 relative: exact decimals against round-off (see the
  // hand values of G(0) in the test below).
  CHECK(G90(0) == Approx(3.5808462e-3).epsilon(1e-12));
  CHECK(G90(1) == Approx(5.583852e-4).epsilon(1e-12));
  CHECK(G90(2) == Approx(6.6708e-5).epsilon(1e-12));
}

TEST_CASE("hand-checked mass matrix, gravity and energies of the straight finger at th = 0") {
  const Model<double> model;  // Table 1, g = (0, -9.81)
  const Trig<double> t(Vec::Zero());
  // At th = 0 all links lie on the x axis, so a unit rate of joint i moves
  // the centre of mass of link k >= i along y at d_ik, its distance from
  // joint i, and every link k >= i turns at unit rate:
  //   M_ij = sum_{k >= max(i,j)} (M_k d_ik d_jk + I_k).
  // Joints at x = 0, L1 = 0.038, L1 + L2 = 0.059; centres of mass at
  // x = a = 0.0165, L1 + b = 0.0471, L1 + L2 + c = 0.0658.
  //   M33 = I3 + M3 c^2 = 2.3656e-8 + 0.001 * 0.0068^2 = 6.9896e-8
  //   M23 = I3 + M3 c (L2 + c) = 2.3656e-8 + 0.001 * 0.0068 * 0.0278 = 2.12696e-7
  //   M13 = I3 + M3 c (L1 + L2 + c) = 2.3656e-8 + 0.001 * 0.0068 * 0.0658 = 4.71096e-7
  //   M22 = I2 + M2 b^2 + I3 + M3 (L2 + c)^2
  //       = 1.3303e-7 + 2.64992e-7 + 2.3656e-8 + 7.7284e-7 = 1.194518e-6
  //   M12 = I2 + M2 b (L1 + b) + I3 + M3 (L2 + c)(L1 + L2 + c)
  //       = 1.3303e-7 + 1.371552e-6 + 2.3656e-8 + 1.82924e-6 = 3.357478e-6
  //   M11 = I1 + M1 a^2 + I2 + M2 (L1 + b)^2 + I3 + M3 (L1 + L2 + c)^2
  //       = 1.1291e-6 + 2.45025e-6 + 1.3303e-7 + 7.098912e-6 + 2.3656e-8
  //         + 4.32964e-6 = 1.5164588e-5
  Mat expected;
  expected << 1.5164588e-5, 3.357478e-6, 4.71096e-7,  //
      3.357478e-6, 1.194518e-6, 2.12696e-7,           //
      4.71096e-7, 2.12696e-7, 6.9896e-8;
  // Tolerance 1e-12 relative per entry: the hand values are exact decimals,
  // the code's only error is round-off.
  const Mat M = fingersmc::massMatrix(model, t);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) CHECK(M(i, j) == Approx(expected(i, j)).epsilon(1e-12));
  // G_i = dV/dth_i = g sum_{k >= i} M_k d_ik (a flexion lifts the links
  // against gravity along -y):
  //   G3 = 9.81 * 0.001 * 0.0068 = 6.6708e-5
  //   G2 = 9.81 * (0.0032 * 0.0091 + 0.001 * 0.0278) = 9.81 * 5.692e-5 = 5.583852e-4
  //   G1 = 9.81 * (0.009 * 0.0165 + 0.0032 * 0.0471 + 0.001 * 0.0658)
  //      = 9.81 * 3.6502e-4 = 3.5808462e-3
  const Vec G = fingersmc::gravityVector(model, t);
  CHECK(G(0) == Approx(3.5808462e-3).epsilon(1e-12));
  CHECK(G(1) == Approx(5.583852e-4).epsilon(1e-12));
  CHECK(G(2) == Approx(6.6708e-5).epsilon(1e-12));
  // V(0) = 0: every centre of mass at height y = 0. T = 1/2 M11 for a unit MCP rate.
  CHECK(fingersmc::potentialEnergy(model, Vec::Zero()) == 0.0);
  CHECK(fingersmc::kineticEnergy(model, Vec::Zero(), Vec::Unit(0)) ==
        Approx(0.5 * 1.5164588e-5).epsilon(1e-12));
  // No Coriolis terms at rest, and friction b_i th_i' alone at th = 0:
  // with th' = (1, 2, 3) rad/s the viscous part is (1e-4, 2e-4, 3e-4) N m.
  const Vec C = fingersmc::coriolisVector(model, t, Vec(1, 2, 3)) -
                fingersmc::coriolisCentrifugal(model, t, Vec(1, 2, 3));
  CHECK(C(0) == Approx(1e-4).epsilon(1e-12));
  CHECK(C(1) == Approx(2e-4).epsilon(1e-12));
  CHECK(C(2) == Approx(3e-4).epsilon(1e-12));
  // Every sine of the relative angles is zero at th = 0: c(0, th') = 0.
  CHECK(fingersmc::coriolisCentrifugal(model, t, Vec(1, 2, 3)).norm() == 0.0);
}

TEST_CASE("M' - 2N is skew-symmetric and N th' is the Coriolis vector") {
  const Model<double> model;
  Sampler s;
  for (int n = 0; n < 200; ++n) {
    const Vec th = n % 2 ? s.angles() : s.anywhere();
    const Vec w = s.rates();
    const Trig<double> t(th);
    INFO("theta [deg] = " << (th / kDeg).transpose() << ", omega [rad/s] = " << w.transpose());
    // M' by five-point differences in time along th(t) = th + t th'.
    const Mat Mdot = fivePoint(
        [&](double tau) -> Mat { return fingersmc::massMatrix(model, Trig<double>(Vec(th + tau * w))); },
        1e-5);
    const Mat N = fingersmc::coriolisMatrix(model, t, w);
    const Mat S = Mdot - 2.0 * N;
    // Tolerance 1e-8 of |M'|: five-point differences with h = 1e-5 s and
    // rates up to 20 rad/s (angle steps 2e-4) err by ~1e-15 truncation and
    // ~eps |M| / (h |M'|) ~ 1e-11 round-off.
    CHECK((S + S.transpose()).norm() < 1e-8 * Mdot.norm());
    // N th' = c(th, th'): round-off only, tolerance 1e-13 relative.
    CHECK(relErr(Vec(N * w), fingersmc::coriolisCentrifugal(model, t, w)) < 1e-13);
  }
}

TEST_CASE("forward dynamics inverts inverse dynamics, also with a disturbance") {
  const Model<double> model;
  Sampler s;
  for (int n = 0; n < 500; ++n) {
    const Vec th = n % 2 ? s.angles() : s.anywhere();
    const Vec w = s.rates(), a = s.accelerations(), d = 1e-3 * s.rates();
    const Vec u = fingersmc::inverseDynamics(model, th, w, a, d);
    // Tolerance 1e-9 relative: the round trip loses about cond(M) ~ 1e4
    // times eps.
    CHECK(relErr(fingersmc::forwardDynamics(model, th, w, u, d), a) < 1e-9);
    // And forward dynamics against a general LU solve of M a = u + d - C - G.
    const Trig<double> t(th);
    const Vec h = u + d - fingersmc::coriolisVector(model, t, w) - fingersmc::gravityVector(model, t);
    const Vec lu = fingersmc::massMatrix(model, t).fullPivLu().solve(h);
    CHECK(relErr(fingersmc::forwardDynamics(model, th, w, u, d), lu) < 1e-9);
  }
}

TEST_CASE("dynamicsTerms bundles exactly M, C and G") {
  const Model<double> model;
  Sampler s;
  const Vec th = s.angles(), w = s.rates();
  const Trig<double> t(th);
  const auto d = fingersmc::dynamicsTerms(model, t, w);
  // Same functions, same arguments: bitwise equal.
  CHECK(d.M == fingersmc::massMatrix(model, t));
  CHECK(d.C == fingersmc::coriolisVector(model, t, w));
  CHECK(d.G == fingersmc::gravityVector(model, t));
}
