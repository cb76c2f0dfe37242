// SPDX-License-Identifier: BSD-3-Clause
// Tests of tendons.hpp (spec 4; paper eq. (2), Appendix B): R(th) against
// J^T d built from the attachment Jacobians, the printed closed forms
// against back substitution and generic solvers, and the pull-only
// allocation with its statuses.
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "fingersmc/tendons.hpp"

namespace {

using fingersmc::AllocationOptions;
using fingersmc::JointMatrix;
using fingersmc::JointVector;
using fingersmc::Model;
using fingersmc::Status;
using fingersmc::TendonForces;
using fingersmc::TendonMap;
using fingersmc::Trig;
using Vec = JointVector<double>;
using Mat = JointMatrix<double>;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kEps = std::numeric_limits<double>::epsilon();

struct Sampler {
  std::mt19937 rng{424242u};  // fixed seed: reproducible failures
  /// Across and beyond the joint ranges (MCP 0-90, PIP 0-110, DIP 0-80 deg).
  Vec angles() {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    return Vec((-30 + 150 * u(rng)) * kDeg, (-30 + 170 * u(rng)) * kDeg, (-30 + 140 * u(rng)) * kDeg);
  }
  /// Torques of either sign up to 1e-2 N m (three times the paper's peak).
  Vec torques() {
    std::uniform_real_distribution<double> u(-1e-2, 1e-2);
    return Vec(u(rng), u(rng), u(rng));
  }
  Vec forces(double lo, double hi) {
    std::uniform_real_distribution<double> u(lo, hi);
    return Vec(u(rng), u(rng), u(rng));
  }
};

/// R built from kinematics alone: column i is J_i^T (cos alpha_i, sin alpha_i)
/// with alpha_i = theta_1..i + (pi - beta_i) for a flexor and
/// theta_1..i + (pi + beta_i) for an extensor (Appendix B).
Mat mapFromJacobians(const Model<double>& model, const Vec& th, bool flexor) {
  const Trig<double> t(th);
  Mat R;
  double absolute = 0.0;
  for (int i = 0; i < 3; ++i) {
    absolute += th(i);
    const double beta = model.params().tendon_angle_rad(i);
    const double alpha = absolute + (flexor ? kPi - beta : kPi + beta);
    const fingersmc::PointJacobian<double> J = flexor ? fingersmc::flexorAttachmentJacobian(model, t, i)
                                                      : fingersmc::extensorAttachmentJacobian(model, t, i);
    R.col(i) = J.transpose() * fingersmc::Vector2<double>(std::cos(alpha), std::sin(alpha));
  }
  return R;
}

double relErr(const Vec& a, const Vec& b) { return (a - b).norm() / b.norm(); }

}  // namespace

TEST_CASE("tendon map equals J^T d built from the attachment Jacobians") {
  const Model<double> model;
  Sampler s;
  for (int n = 0; n < 500; ++n) {
    const Vec th = s.angles();
    INFO("theta [deg] = " << (th / kDeg).transpose());
    const TendonMap<double> R = fingersmc::tendonMap(model, Trig<double>(th));
    // Tolerance 1e-14 of |R| (~2e-2 m): the closed form and the Jacobian
    // product are different roundings of the same sums.
    const Mat Rf = mapFromJacobians(model, th, true), Re = mapFromJacobians(model, th, false);
    CHECK((R.flexor - Rf).norm() < 1e-14 * Rf.norm());
    CHECK((R.extensor - Re).norm() < 1e-14 * Re.norm());
    // Upper triangular with exact zeros: tendon i moves with link i alone.
    CHECK(R.flexor(1, 0) == 0.0);
    CHECK(R.flexor(2, 0) == 0.0);
    CHECK(R.flexor(2, 1) == 0.0);
    CHECK(R.extensor(1, 0) == 0.0);
    CHECK(R.extensor(2, 0) == 0.0);
    CHECK(R.extensor(2, 1) == 0.0);
    // The diagonal is the constant lever arm (flexor +, extensor -).
    for (int i = 0; i < 3; ++i) {
      CHECK(R.flexor(i, i) == model.tendon().lever(i));
      CHECK(R.extensor(i, i) == -model.tendon().lever(i));
    }
  }
}

TEST_CASE("hand-checked tendon map of the straight finger") {
  const Model<double> model;
  const TendonMap<double> R = fingersmc::tendonMap(model, Trig<double>(Vec::Zero()));
  // At th = 0 flexor i sits at (x_i, t_i/2), x = (a1, L1 + a2, L1 + L2 + a3)
  // = (0.0095, 0.0418, 0.0617) m, and pulls along (-cos b, sin b), b = 10
  // deg. Its torque about joint k at x_k (0, 0.038, 0.059) is the moment
  // (x_i - x_k) sin b + t_i/2 cos b, with sin b = 0.173648, cos b = 0.984808:
  //   R11 = 0.0095 * 0.173648 + 0.0069 * 0.984808 = 8.44483e-3
  //   R12 = 0.0418 * 0.173648 + 0.00565 * 0.984808 = 1.282266e-2,  R22 = 6.22403e-3
  //   R13 = 0.0617 * 0.173648 + 0.00375 * 0.984808 = 1.440712e-2,
  //   R23 = 0.0237 * 0.173648 + 0.00375 * 0.984808 = 7.80849e-3,  R33 = 4.16188e-3
  // The extensor at (x_i, -t_i/2) pulling along (-cos b, -sin b) gives the
  // negatives. Tolerance 1e-5 relative: the hand values carry six digits.
  Mat expected;
  expected << 8.44483e-3, 1.282266e-2, 1.440712e-2,  //
      0.0, 6.22403e-3, 7.80849e-3,                   //
      0.0, 0.0, 4.16188e-3;
  for (int i = 0; i < 3; ++i)
    for (int k = i; k < 3; ++k) {
      CHECK(R.flexor(i, k) == Approx(expected(i, k)).epsilon(1e-5));
      CHECK(R.extensor(i, k) == Approx(-expected(i, k)).epsilon(1e-5));
    }
}

TEST_CASE("Appendix B closed forms equal back substitution and generic solves of J^T F = u") {
  const Model<double> model;
  const auto& p = model.params();
  Sampler s;
  for (int n = 0; n < 1000; ++n) {
    const Vec th = s.angles(), u = s.torques();
    INFO("theta [deg] = " << (th / kDeg).transpose() << ", u [N m] = " << u.transpose());
    const Vec Ff = fingersmc::flexorForcesAppendixB(p, th, u);
    const Vec Fe = fingersmc::extensorForcesAppendixB(p, th, u);
    const TendonMap<double> R = fingersmc::tendonMap(model, Trig<double>(th));
    // Back substitution of R(th) F = u (paper eq. (2)).
    const Vec bf = R.flexor.triangularView<Eigen::Upper>().solve(u);
    const Vec be = R.extensor.triangularView<Eigen::Upper>().solve(u);
    // Generic solves of the 3x3 J^T D built from the attachment Jacobians,
    // blind to the triangular structure.
    const Mat Af = mapFromJacobians(model, th, true), Ae = mapFromJacobians(model, th, false);
    const Vec qf = Af.colPivHouseholderQr().solve(u), qe = Ae.colPivHouseholderQr().solve(u);
    const Vec vf = Af.jacobiSvd(Eigen::ComputeFullU | Eigen::ComputeFullV).solve(u);
    const Vec ve = Ae.jacobiSvd(Eigen::ComputeFullU | Eigen::ComputeFullV).solve(u);
    // Tolerance 1e-12 relative: cond(R) is below ~20 here, so
    // every solve agrees to ~1e-15; a wrong sign or term in the printed
    // forms gives O(1).
    CHECK(relErr(Ff, bf) < 1e-12);
    CHECK(relErr(Ff, qf) < 1e-12);
    CHECK(relErr(Ff, vf) < 1e-12);
    CHECK(relErr(Fe, be) < 1e-12);
    CHECK(relErr(Fe, qe) < 1e-12);
    CHECK(relErr(Fe, ve) < 1e-12);
    // And the forces reproduce u through the 3x6 [J]^T of Appendix B with
    // F_c = (F1 cos a1, F1 sin a1, ..., F3 sin a3).
    CHECK(relErr(Vec(Af * Ff), u) < 1e-12);
    CHECK(relErr(Vec(Ae * Fe), u) < 1e-12);
  }
}

TEST_CASE("the forward map from forces to torques is the sum of J_i^T F_i over the six tendons") {
  const Model<double> model;
  Sampler s;
  for (int n = 0; n < 100; ++n) {
    const Vec th = s.angles();
    TendonForces<double> f;
    f.flexor = s.forces(0.0, 2.0);
    f.extensor = s.forces(0.0, 2.0);
    const Vec u = fingersmc::tendonMap(model, Trig<double>(th)).jointTorques(f);
    const Vec expect =
        mapFromJacobians(model, th, true) * f.flexor + mapFromJacobians(model, th, false) * f.extensor;
    // Tolerance 1e-13 of the torque scale |R| |F| (cancellation between
    // antagonists can make |u| itself small).
    CHECK((u - expect).norm() < 1e-13 * 0.03 * (f.flexor.norm() + f.extensor.norm()));
  }
}

TEST_CASE("allocation: forces pull, respect the pretension and reproduce u when no limit is active") {
  const Model<double> model;
  Sampler s;
  for (const double pretension : {0.0, 0.05, 1.0}) {
    AllocationOptions<double> o;
    o.pretension_N = pretension;
    for (int n = 0; n < 1000; ++n) {
      const Vec th = s.angles(), u = s.torques();
      INFO("pretension [N] = " << pretension << ", theta [deg] = " << (th / kDeg).transpose()
                               << ", u [N m] = " << u.transpose());
      const TendonMap<double> R = fingersmc::tendonMap(model, Trig<double>(th));
      TendonForces<double> f;
      REQUIRE(fingersmc::allocateTendonForces(R, u, o, f) == Status::ok);
      // Every force >= pretension, to the round-off of one multiply-add and
      // divide (4 eps relative).
      CHECK(f.flexor.minCoeff() >= pretension * (1 - 4 * kEps));
      CHECK(f.extensor.minCoeff() >= pretension * (1 - 4 * kEps));
      // Per link one tendon works and the other idles exactly at the
      // pretension (the smallest co-contraction).
      for (int i = 0; i < 3; ++i) CHECK((f.flexor(i) == pretension || f.extensor(i) == pretension));
      // R F = u to round-off: 1e-14 of the torque scale |R| (|F| + 1).
      const double scale = 0.03 * (f.flexor.norm() + f.extensor.norm() + 1.0);
      CHECK((R.jointTorques(f) - u).norm() < 1e-14 * scale);
    }
  }
}

TEST_CASE("allocation recovers pure flexor (extensor) forces and agrees with Appendix B") {
  const Model<double> model;
  const AllocationOptions<double> o;  // pretension 0, no limits
  Sampler s;
  for (int n = 0; n < 300; ++n) {
    const Vec th = s.angles();
    const TendonMap<double> R = fingersmc::tendonMap(model, Trig<double>(th));
    // A torque that flexors alone make, F in [0.1, 3] N.
    const Vec F = s.forces(0.1, 3.0);
    TendonForces<double> f;
    REQUIRE(fingersmc::allocateTendonForces(R, Vec(R.flexor * F), o, f) == Status::ok);
    // Tolerance 1e-13 relative: a back substitution of a cond ~20 system.
    CHECK(relErr(f.flexor, F) < 1e-13);
    CHECK(f.extensor.norm() == 0.0);
    CHECK(relErr(f.flexor, fingersmc::flexorForcesAppendixB(model.params(), th, Vec(R.flexor * F))) < 1e-13);
    // The same for the extensors.
    REQUIRE(fingersmc::allocateTendonForces(R, Vec(R.extensor * F), o, f) == Status::ok);
    CHECK(relErr(f.extensor, F) < 1e-13);
    CHECK(f.flexor.norm() == 0.0);
    CHECK(relErr(f.extensor, fingersmc::extensorForcesAppendixB(model.params(), th, Vec(R.extensor * F))) <
          1e-13);
  }
}

TEST_CASE("allocation reports clipping and holds the clipped force at its limit") {
  const Model<double> model;
  Sampler s;
  const Vec th(30 * kDeg, 45 * kDeg, 20 * kDeg);
  const TendonMap<double> R = fingersmc::tendonMap(model, Trig<double>(th));
  // Flexion at the DIP needing F3 = 2 N, limit 1.5 N.
  const Vec F(0.5, 0.8, 2.0);
  const Vec u = R.flexor * F;
  AllocationOptions<double> o;
  o.max_flexor_N(2) = 1.5;
  TendonForces<double> f;
  CHECK(fingersmc::allocateTendonForces(R, u, o, f) == Status::clipped);
  CHECK(f.flexor(2) == 1.5);  // exactly the limit
  // The proximal joints see the clipped force and still get their torque:
  // the MCP and PIP rows of R F equal u (tolerance 1e-14 of |u|, round-off), the
  // DIP gets the limit's torque R33 * 1.5.
  const Vec got = R.jointTorques(f);
  CHECK(std::abs(got(0) - u(0)) < 1e-14 * u.norm());
  CHECK(std::abs(got(1) - u(1)) < 1e-14 * u.norm());
  CHECK(got(2) == Approx(R.flexor(2, 2) * 1.5).epsilon(1e-15));
  CHECK(f.flexor.minCoeff() >= 0.0);
  CHECK(f.extensor.minCoeff() >= 0.0);
  // An extensor limit clips extension the same way.
  AllocationOptions<double> e;
  e.max_extensor_N = Vec::Constant(0.25);
  CHECK(fingersmc::allocateTendonForces(R, Vec(R.extensor * F), e, f) == Status::clipped);
  CHECK(f.extensor.maxCoeff() == 0.25);
  // A limit that is not reached leaves the status ok.
  o.max_flexor_N(2) = 2.5;
  CHECK(fingersmc::allocateTendonForces(R, u, o, f) == Status::ok);
}

TEST_CASE("allocation reports singular geometry, bad options and non-finite torques") {
  const Model<double> model;
  const Vec th(10 * kDeg, 20 * kDeg, 30 * kDeg);
  const Vec u(1e-3, -2e-3, 5e-4);
  TendonForces<double> f;
  // Singular: a tendon angle whose lever arm vanishes (R22 = 0).
  fingersmc::Params<double> p;
  p.tendon_angle_rad(1) = -std::atan(p.diameter_m(1) / (2.0 * p.attach_m(1)));
  const TendonMap<double> Rs = fingersmc::tendonMap(Model<double>(p), Trig<double>(th));
  CHECK(fingersmc::allocateTendonForces(Rs, u, AllocationOptions<double>{}, f) == Status::singular);
  // Singular also for a lever of 1e-7 of the longest arm (the forces would
  // be ~1e4 times the usual), while 1e-5 of it is still solvable.
  TendonMap<double> Rt = fingersmc::tendonMap(model, Trig<double>(th));
  const double longest = Rt.flexor.cwiseAbs().maxCoeff();
  Rt.flexor(1, 1) = 1e-7 * longest;
  Rt.extensor(1, 1) = -1e-7 * longest;
  CHECK(fingersmc::allocateTendonForces(Rt, u, AllocationOptions<double>{}, f) == Status::singular);
  Rt.flexor(1, 1) = 1e-5 * longest;
  Rt.extensor(1, 1) = -1e-5 * longest;
  CHECK(fingersmc::allocateTendonForces(Rt, u, AllocationOptions<double>{}, f) == Status::ok);
  // Singular: a NaN off the diagonal.
  Rt = fingersmc::tendonMap(model, Trig<double>(th));
  Rt.extensor(0, 2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(fingersmc::allocateTendonForces(Rt, u, AllocationOptions<double>{}, f) == Status::singular);
  // Singular: a NaN or a flexor that extends in a hand-made map.
  TendonMap<double> R = fingersmc::tendonMap(model, Trig<double>(th));
  R.flexor(0, 0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(fingersmc::allocateTendonForces(R, u, AllocationOptions<double>{}, f) == Status::singular);
  R = fingersmc::tendonMap(model, Trig<double>(th));
  R.extensor(2, 2) = 1e-3;
  CHECK(fingersmc::allocateTendonForces(R, u, AllocationOptions<double>{}, f) == Status::singular);
  // Non-finite u: every force holds the pretension.
  R = fingersmc::tendonMap(model, Trig<double>(th));
  AllocationOptions<double> o;
  o.pretension_N = 0.2;
  CHECK(fingersmc::allocateTendonForces(R, Vec(u(0), std::numeric_limits<double>::infinity(), u(2)), o, f) ==
        Status::non_finite);
  CHECK(f.flexor == Vec::Constant(0.2));
  CHECK(f.extensor == Vec::Constant(0.2));
  // Invalid options: every force zero.
  for (int k = 0; k < 4; ++k) {
    AllocationOptions<double> bad;
    if (k == 0) bad.pretension_N = -0.1;
    if (k == 1) bad.pretension_N = std::numeric_limits<double>::quiet_NaN();
    if (k == 2) bad.max_flexor_N(1) = std::numeric_limits<double>::quiet_NaN();
    if (k == 3) bad.max_extensor_N(0) = 0.0;
    f.flexor.setConstant(7.0);
    CHECK(fingersmc::allocateTendonForces(R, u, bad, f) == Status::invalid_argument);
    CHECK(f.flexor.norm() == 0.0);
    CHECK(f.extensor.norm() == 0.0);
  }
}

TEST_CASE("allocation options validation names each bad field and index") {
  AllocationOptions<double> o;
  CHECK(fingersmc::validate(o).ok());
  o.pretension_N = 1.0;
  o.max_flexor_N(2) = 0.5;                                         // below the pretension
  o.max_extensor_N(1) = -1.0;                                      // not positive
  o.max_extensor_N(0) = std::numeric_limits<double>::quiet_NaN();  // NaN
  const fingersmc::ValidationReport r = fingersmc::validate(o);
  REQUIRE(r.total() == 3);
  // Joint by joint, flexor before extensor.
  CHECK(std::string(r[0].field) == "max_extensor_N");
  CHECK(r[0].index == 0);
  CHECK(std::string(r[1].field) == "max_extensor_N");
  CHECK(r[1].index == 1);
  CHECK(std::string(r[2].field) == "max_flexor_N");
  CHECK(r[2].index == 2);
  CHECK(std::string(r[2].problem).find("pretension") != std::string::npos);
  AllocationOptions<double> q;
  q.pretension_N = std::numeric_limits<double>::infinity();
  const fingersmc::ValidationReport rq = fingersmc::validate(q);
  REQUIRE(rq.total() == 1);
  CHECK(std::string(rq[0].field) == "pretension_N");
  CHECK(rq[0].index == -1);
}
