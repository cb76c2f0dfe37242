// SPDX-License-Identifier: BSD-3-Clause
// Tests of kinematics.hpp (spec 1, 3, 4): positions against the formulas
// printed in the spec and in the paper's Appendix B, Jacobians against
// finite differences of those positions, and hand values of the straight
// and the bent finger.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "fingersmc/kinematics.hpp"

namespace {

using fingersmc::JointVector;
using fingersmc::Model;
using fingersmc::PointJacobian;
using fingersmc::Trig;
using fingersmc::Vector2;
using Vec = JointVector<double>;
using V2 = Vector2<double>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

Vec randomAngles(std::mt19937& rng) {
  // Across and beyond the joint ranges, anywhere on the circle.
  std::uniform_real_distribution<double> u(-kPi, kPi);
  return Vec(u(rng), u(rng), u(rng));
}

/// Appendix B, flexor attachment (x_i, y_i) exactly as printed.
V2 appendixBFlexor(const fingersmc::Params<double>& p, const Vec& th, int i) {
  const double t1 = th(0), t12 = th(0) + th(1), t123 = t12 + th(2);
  const double L1 = p.length_m(0), L2 = p.length_m(1);
  const double a1 = p.attach_m(0), a2 = p.attach_m(1), a3 = p.attach_m(2);
  const double d1 = p.diameter_m(0), d2 = p.diameter_m(1), d3 = p.diameter_m(2);
  using std::cos;
  using std::sin;
  switch (i) {
    case 0:
      return V2(a1 * cos(t1) - d1 / 2 * sin(t1), a1 * sin(t1) + d1 / 2 * cos(t1));
    case 1:
      return V2(L1 * cos(t1) + a2 * cos(t12) - d2 / 2 * sin(t12),
                L1 * sin(t1) + a2 * sin(t12) + d2 / 2 * cos(t12));
    default:
      return V2(L1 * cos(t1) + L2 * cos(t12) + a3 * cos(t123) - d3 / 2 * sin(t123),
                L1 * sin(t1) + L2 * sin(t12) + a3 * sin(t123) + d3 / 2 * cos(t123));
  }
}

/// Appendix B, extensor attachment (x'_i, y'_i) exactly as printed.
V2 appendixBExtensor(const fingersmc::Params<double>& p, const Vec& th, int i) {
  const double t1 = th(0), t12 = th(0) + th(1), t123 = t12 + th(2);
  const double L1 = p.length_m(0), L2 = p.length_m(1);
  const double a1 = p.attach_m(0), a2 = p.attach_m(1), a3 = p.attach_m(2);
  const double d1 = p.diameter_m(0), d2 = p.diameter_m(1), d3 = p.diameter_m(2);
  using std::cos;
  using std::sin;
  switch (i) {
    case 0:
      return V2(a1 * cos(t1) + d1 / 2 * sin(t1), a1 * sin(t1) - d1 / 2 * cos(t1));
    case 1:
      return V2(L1 * cos(t1) + a2 * cos(t12) + d2 / 2 * sin(t12),
                L1 * sin(t1) + a2 * sin(t12) - d2 / 2 * cos(t12));
    default:
      return V2(L1 * cos(t1) + L2 * cos(t12) + a3 * cos(t123) + d3 / 2 * sin(t123),
                L1 * sin(t1) + L2 * sin(t12) + a3 * sin(t123) - d3 / 2 * cos(t123));
  }
}

/// d(point)/d(theta) by five-point central differences of a position function.
template <class F>
PointJacobian<double> numericJacobian(F position, const Vec& th) {
  const double h = 1e-3;  // [rad]; truncation ~ h^4 |p| / 30, round-off ~ eps |p| / h
  PointJacobian<double> J;
  for (int k = 0; k < 3; ++k) {
    const auto at = [&](double s) -> V2 { return position(Vec(th + s * Vec::Unit(k))); };
    J.col(k) = (at(-2 * h) - 8.0 * at(-h) + 8.0 * at(h) - at(2 * h)) / (12.0 * h);
  }
  return J;
}

}  // namespace

TEST_CASE("straight finger: joints, fingertip, centres of mass and attachments by hand") {
  const Model<double> model;  // Table 1
  const Trig<double> t(Vec::Zero());
  const auto j = fingersmc::jointPositions(model, t);
  // All links along +x: PIP at L1 = 0.038, DIP at L1 + L2 = 0.059, tip at
  // L1 + L2 + L3 = 0.075 m. Tolerance 1e-15 m: sums of three decimals.
  const double tol = 1e-15;
  CHECK((j.mcp - V2(0, 0)).norm() == 0.0);
  CHECK((j.pip - V2(0.038, 0)).norm() < tol);
  CHECK((j.dip - V2(0.059, 0)).norm() < tol);
  CHECK((j.tip - V2(0.075, 0)).norm() < tol);
  CHECK((fingersmc::fingertipPosition(model, t) - V2(0.075, 0)).norm() < tol);
  // Centres of mass at a = 0.0165, L1 + b = 0.0471, L1 + L2 + c = 0.0658 m.
  CHECK((fingersmc::centreOfMass(model, t, 0) - V2(0.0165, 0)).norm() < tol);
  CHECK((fingersmc::centreOfMass(model, t, 1) - V2(0.0471, 0)).norm() < tol);
  CHECK((fingersmc::centreOfMass(model, t, 2) - V2(0.0658, 0)).norm() < tol);
  // Flexors at a_i past joint i and t_i/2 to the palm side (+y), extensors
  // at -t_i/2: (0.0095, +-0.0069), (0.0418, +-0.00565), (0.0617, +-0.00375).
  const V2 attach[3] = {V2(0.0095, 0.0069), V2(0.0418, 0.00565), V2(0.0617, 0.00375)};
  for (int i = 0; i < 3; ++i) {
    CHECK((fingersmc::flexorAttachment(model, t, i) - attach[i]).norm() < tol);
    CHECK((fingersmc::extensorAttachment(model, t, i) - V2(attach[i].x(), -attach[i].y())).norm() < tol);
  }
  // Fingertip Jacobian at th = 0: a unit rate of joint i moves the tip along
  // +y by its distance from joint i: (0.075, 0.037, 0.016) m/rad.
  PointJacobian<double> Jtip;
  Jtip << 0, 0, 0, 0.075, 0.037, 0.016;
  CHECK((fingersmc::fingertipJacobian(model, t) - Jtip).norm() < tol);
}

TEST_CASE("flexion curls the finger towards the palm (+y)") {
  const Model<double> model;
  // MCP at 90 deg, the others straight: the finger points along +y, tip at
  // (0, 0.075). Tolerance 1e-15 m (cos(pi/2) ~ 6e-17 times 0.075).
  const auto tip = fingersmc::fingertipPosition(model, Trig<double>(Vec(90 * kDeg, 0, 0)));
  CHECK((tip - V2(0, 0.075)).norm() < 1e-15);
  // All three at 90 deg: proximal along +y, middle along -x, distal along -y:
  // tip = (0, L1) + (-L2, 0) + (0, -L3) = (-0.021, 0.022).
  const auto tip3 = fingersmc::fingertipPosition(model, Trig<double>(Vec(90 * kDeg, 90 * kDeg, 90 * kDeg)));
  CHECK((tip3 - V2(-0.021, 0.022)).norm() < 1e-15);
}

TEST_CASE("positions equal spec 1 and the attachment formulas printed in Appendix B") {
  const Model<double> model;
  const auto& p = model.params();
  std::mt19937 rng(7u);
  for (int n = 0; n < 500; ++n) {
    const Vec th = randomAngles(rng);
    const Trig<double> t(th);
    INFO("theta [deg] = " << (th / kDeg).transpose());
    // Tolerance 1e-16 m (~1e-15 of the finger's length): same formulas,
    // evaluated with addition theorems in the code and directly here.
    const double tol = 1e-16;
    const double t12 = th(0) + th(1), t123 = t12 + th(2);
    const V2 tip = p.length_m(0) * V2(std::cos(th(0)), std::sin(th(0))) +
                   p.length_m(1) * V2(std::cos(t12), std::sin(t12)) +
                   p.length_m(2) * V2(std::cos(t123), std::sin(t123));  // spec 1
    CHECK((fingersmc::fingertipPosition(model, t) - tip).norm() < tol);
    for (int i = 0; i < 3; ++i) {
      CHECK((fingersmc::flexorAttachment(model, t, i) - appendixBFlexor(p, th, i)).norm() < tol);
      CHECK((fingersmc::extensorAttachment(model, t, i) - appendixBExtensor(p, th, i)).norm() < tol);
    }
  }
}

TEST_CASE("point Jacobians equal finite differences of the point positions") {
  const Model<double> model;
  std::mt19937 rng(11u);
  for (int n = 0; n < 300; ++n) {
    const Vec th = randomAngles(rng);
    const Trig<double> t(th);
    INFO("theta [deg] = " << (th / kDeg).transpose());
    // Tolerance 1e-10 m/rad (~1e-9 of the finger's length): five-point
    // truncation ~ h^4 |p| / 30 ~ 3e-15 and round-off ~ eps |p| / h ~ 2e-14.
    const double tol = 1e-10;
    const auto at = [&](const Vec& q) { return Trig<double>(q); };
    CHECK((fingersmc::fingertipJacobian(model, t) -
           numericJacobian([&](const Vec& q) { return fingersmc::fingertipPosition(model, at(q)); }, th))
              .norm() < tol);
    for (int i = 0; i < 3; ++i) {
      CHECK((fingersmc::centreOfMassJacobian(model, t, i) -
             numericJacobian([&](const Vec& q) { return fingersmc::centreOfMass(model, at(q), i); }, th))
                .norm() < tol);
      // The attachments against Appendix B's printed positions (independent
      // of kinematics.hpp), the Jacobians of [J]^T in Appendix B.
      CHECK((fingersmc::flexorAttachmentJacobian(model, t, i) -
             numericJacobian([&](const Vec& q) { return appendixBFlexor(model.params(), q, i); }, th))
                .norm() < tol);
      CHECK((fingersmc::extensorAttachmentJacobian(model, t, i) -
             numericJacobian([&](const Vec& q) { return appendixBExtensor(model.params(), q, i); }, th))
                .norm() < tol);
      // A generic point off the axis.
      const double along = 0.3 * model.params().length_m(i), normal = -0.002;
      const auto J = fingersmc::linkPointJacobian(model, t, i, along, normal);
      CHECK((J - numericJacobian(
                     [&](const Vec& q) { return fingersmc::linkPoint(model, at(q), i, along, normal); }, th))
                .norm() < tol);
      // A point on link i does not move with the joints beyond i: exact zeros.
      for (int k = i + 1; k < 3; ++k) CHECK(J.col(k).norm() == 0.0);
    }
  }
}
