// SPDX-License-Identifier: BSD-3-Clause
// Tests of params.hpp and model.hpp: the Table 1 defaults with the units
// fixed (spec 2), the validation that names each bad field and joint, and
// the constants the model derives once.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "fingersmc/model.hpp"

namespace {

using fingersmc::Params;
using fingersmc::ValidationReport;

constexpr double kPi = 3.14159265358979323846;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/// True when the report holds exactly one issue, on this field and index,
/// whose problem text contains `what`. A report with extra issues fails:
/// validation must not flag good fields.
bool onlyIssue(const ValidationReport& r, const char* field, int index, const char* what) {
  if (r.total() != 1 || r.size() != 1) return false;
  return std::strcmp(r[0].field, field) == 0 && r[0].index == index &&
         std::strstr(r[0].problem, what) != nullptr;
}

std::string describe(const ValidationReport& r) {
  std::string s = std::to_string(r.total()) + " issue(s):";
  for (int i = 0; i < r.size(); ++i) {
    s += std::string(" [") + r[i].field + "(" + std::to_string(r[i].index) + "): " + r[i].problem + "]";
  }
  return s;
}

}  // namespace

TEST_CASE("default parameters are Table 1 in SI units") {
  const Params<double> p;
  // Exact decimal literals of Table 1 (spec 2): compared for equality with
  // the same literals, since the defaults are those literals.
  CHECK(p.mass_kg == fingersmc::JointVector<double>(0.0090, 0.0032, 0.0010));
  CHECK(p.inertia_kgm2 == fingersmc::JointVector<double>(1.1291e-6, 1.3303e-7, 2.3656e-8));  // kg m^2, not kg
  CHECK(p.length_m == fingersmc::JointVector<double>(0.038, 0.021, 0.016));                  // m, not kg m^2
  CHECK(p.com_m == fingersmc::JointVector<double>(0.0165, 0.0091, 0.0068));
  CHECK(p.attach_m == fingersmc::JointVector<double>(0.0095, 0.0038, 0.0027));
  CHECK(p.diameter_m == fingersmc::JointVector<double>(0.0138, 0.0113, 0.0075));
  CHECK(p.viscous_Nms == fingersmc::JointVector<double>::Constant(0.0001));
  CHECK(p.gravity_mps2 == fingersmc::Vector2<double>(0.0, -9.81));
  // beta_i = 10 deg in radians; tolerance one ulp of 0.17 (~3e-17).
  for (int i = 0; i < 3; ++i) CHECK(std::abs(p.tendon_angle_rad(i) - 10.0 * kPi / 180.0) < 3e-17);
  const ValidationReport r = fingersmc::validate(p);
  INFO(describe(r));
  CHECK(r.ok());
  CHECK(r.status() == fingersmc::Status::ok);
}

TEST_CASE("validation names a non-positive mass or inertia by field and joint") {
  for (int i = 0; i < 3; ++i) {
    Params<double> p;
    p.mass_kg(i) = 0.0;
    CHECK(onlyIssue(fingersmc::validate(p), "mass_kg", i, "positive"));
    p = Params<double>{};
    p.mass_kg(i) = -1e-3;
    CHECK(onlyIssue(fingersmc::validate(p), "mass_kg", i, "positive"));
    p = Params<double>{};
    p.inertia_kgm2(i) = -1e-9;
    CHECK(onlyIssue(fingersmc::validate(p), "inertia_kgm2", i, "positive"));
    p = Params<double>{};
    p.inertia_kgm2(i) = 0.0;
    CHECK(onlyIssue(fingersmc::validate(p), "inertia_kgm2", i, "positive"));
    p = Params<double>{};
    p.length_m(i) = 0.0;
    // A zero length also puts the centre of mass and the attachment beyond
    // the link; only the root cause is reported (the beyond-link checks need
    // a valid length).
    CHECK(onlyIssue(fingersmc::validate(p), "length_m", i, "positive"));
  }
}

TEST_CASE("validation names a centre of mass or attachment beyond its link") {
  for (int i = 0; i < 3; ++i) {
    Params<double> p;
    p.com_m(i) = p.length_m(i) * 1.01;
    const ValidationReport r = fingersmc::validate(p);
    INFO(describe(r));
    CHECK(onlyIssue(r, "com_m", i, "beyond"));
    CHECK(r[0].value == p.com_m(i));
    p = Params<double>{};
    p.attach_m(i) = p.length_m(i) + 1e-6;
    CHECK(onlyIssue(fingersmc::validate(p), "attach_m", i, "beyond"));
    p = Params<double>{};
    p.com_m(i) = -1e-4;
    CHECK(onlyIssue(fingersmc::validate(p), "com_m", i, "negative"));
    // At the end of the link exactly is allowed (a point mass at the tip).
    p = Params<double>{};
    p.com_m(i) = p.length_m(i);
    CHECK(fingersmc::validate(p).ok());
  }
}

TEST_CASE("validation names a tendon angle that makes the lever arm vanish or flip") {
  for (int i = 0; i < 3; ++i) {
    Params<double> p;
    // lever = a_i sin(beta) + t_i/2 cos(beta) = 0 at beta = -atan(t_i / (2 a_i)).
    p.tendon_angle_rad(i) = -std::atan(p.diameter_m(i) / (2.0 * p.attach_m(i)));
    // It vanishes to round-off (~1e-19 m, below 1e-6 L_i).
    CHECK(std::abs(fingersmc::tendonLeverArm(p, i)) < 1e-18);
    CHECK(onlyIssue(fingersmc::validate(p), "tendon_angle_rad", i, "lever arm"));
    p.tendon_angle_rad(i) = -kPi / 2;  // lever = -a_i: a flexor that extends
    CHECK(onlyIssue(fingersmc::validate(p), "tendon_angle_rad", i, "lever arm"));
    p.tendon_angle_rad(i) = kNaN;
    CHECK(onlyIssue(fingersmc::validate(p), "tendon_angle_rad", i, "finite"));
    // 80 deg is steep but still a usable lever.
    p.tendon_angle_rad(i) = 80.0 * kPi / 180.0;
    CHECK(fingersmc::validate(p).ok());
  }
}

TEST_CASE("validation names NaN and infinite values by field and index") {
  struct Field {
    const char* name;
    fingersmc::JointVector<double> Params<double>::*member;
  };
  const Field fields[] = {
      {"mass_kg", &Params<double>::mass_kg},        {"inertia_kgm2", &Params<double>::inertia_kgm2},
      {"length_m", &Params<double>::length_m},      {"com_m", &Params<double>::com_m},
      {"attach_m", &Params<double>::attach_m},      {"diameter_m", &Params<double>::diameter_m},
      {"viscous_Nms", &Params<double>::viscous_Nms}};
  for (const Field& f : fields) {
    for (int i = 0; i < 3; ++i) {
      for (const double bad : {kNaN, kInf, -kInf}) {
        Params<double> p;
        (p.*f.member)(i) = bad;
        const ValidationReport r = fingersmc::validate(p);
        INFO(f.name << "(" << i << ") = " << bad << ": " << describe(r));
        // A non-finite length, attachment or diameter cannot be checked any
        // further (beyond-link, lever arm): one issue, the root cause.
        CHECK(onlyIssue(r, f.name, i, "finite"));
      }
    }
  }
  for (int k = 0; k < 2; ++k) {
    Params<double> p;
    p.gravity_mps2(k) = kNaN;
    CHECK(onlyIssue(fingersmc::validate(p), "gravity_mps2", k, "finite"));
  }
}

TEST_CASE("validation reports every problem at once, negative friction and diameter too") {
  Params<double> p;
  p.mass_kg(0) = 0.0;
  p.inertia_kgm2(2) = -1.0;
  p.com_m(1) = 1.0;
  p.viscous_Nms(1) = -1e-4;
  p.diameter_m(2) = -1e-4;  // small enough that the lever arm stays positive
  const ValidationReport r = fingersmc::validate(p);
  INFO(describe(r));
  CHECK(r.total() == 5);
  CHECK(r.status() == fingersmc::Status::invalid_argument);
  // Zero viscous friction and zero diameter are physical (a frictionless
  // joint; a tendon on the link axis, whose lever a_i sin(beta) is > 0).
  Params<double> q;
  q.viscous_Nms.setZero();
  q.diameter_m.setZero();
  CHECK(fingersmc::validate(q).ok());
}

TEST_CASE("validation report keeps its capacity and counts the overflow") {
  ValidationReport r;
  for (int i = 0; i < ValidationReport::kCapacity + 5; ++i) r.add("x", i, "bad", 0.0);
  CHECK(r.size() == ValidationReport::kCapacity);
  CHECK(r.total() == ValidationReport::kCapacity + 5);
  ValidationReport s;
  s.add("y", -1, "bad", 1.0);
  s.append(r);
  CHECK(s.total() == ValidationReport::kCapacity + 6);
  CHECK(std::strcmp(s[0].field, "y") == 0);
  CHECK(std::strcmp(fingersmc::toString(fingersmc::Status::clipped), "clipped") == 0);
  CHECK(std::strcmp(fingersmc::toString(fingersmc::Status::singular), "singular") == 0);
}

TEST_CASE("model constants and tendon lever arms by hand from Table 1") {
  const fingersmc::Model<double> m;
  const auto& k = m.inertial();
  // k3 = I3 + M3 c^2 = 2.3656e-8 + 0.001 * 0.0068^2 = 6.9896e-8
  // k2 = I2 + M2 b^2 + M3 L2^2 = 1.3303e-7 + 2.64992e-7 + 4.41e-7 = 8.39022e-7
  // k1 = I1 + M1 a^2 + (M2 + M3) L1^2 = 1.1291e-6 + 2.45025e-6 + 6.0648e-6 = 9.64415e-6
  // p12 = (M2 b + M3 L2) L1 = (2.912e-5 + 2.1e-5) * 0.038 = 1.90456e-6
  // p13 = M3 c L1 = 2.584e-7, p23 = M3 c L2 = 1.428e-7
  // moments: M1 a + (M2 + M3) L1 = 1.485e-4 + 1.596e-4 = 3.081e-4,
  //          M2 b + M3 L2 = 5.012e-5, M3 c = 6.8e-6.
  // Tolerance 1e-12 relative: exact decimals against round-off.
  const double e = 1e-12;
  CHECK(k.k1 == Approx(9.64415e-6).epsilon(e));
  CHECK(k.k2 == Approx(8.39022e-7).epsilon(e));
  CHECK(k.k3 == Approx(6.9896e-8).epsilon(e));
  CHECK(k.p12 == Approx(1.90456e-6).epsilon(e));
  CHECK(k.p13 == Approx(2.584e-7).epsilon(e));
  CHECK(k.p23 == Approx(1.428e-7).epsilon(e));
  CHECK(k.moment1 == Approx(3.081e-4).epsilon(e));
  CHECK(k.moment2 == Approx(5.012e-5).epsilon(e));
  CHECK(k.moment3 == Approx(6.8e-6).epsilon(e));
  // Lever arms a_i sin(10 deg) + t_i/2 cos(10 deg), sin = 0.17364817766693,
  // cos = 0.98480775301221: 0.0095 * 0.173648 + 0.0069 * 0.984808 = 8.44483e-3,
  // 0.0038 * 0.173648 + 0.00565 * 0.984808 = 6.22403e-3,
  // 0.0027 * 0.173648 + 0.00375 * 0.984808 = 4.16188e-3 m.
  // Tolerance 1e-5 relative: the hand values carry six digits.
  CHECK(m.tendon().lever(0) == Approx(8.44483e-3).epsilon(1e-5));
  CHECK(m.tendon().lever(1) == Approx(6.22403e-3).epsilon(1e-5));
  CHECK(m.tendon().lever(2) == Approx(4.16188e-3).epsilon(1e-5));
  for (int i = 0; i < 3; ++i) {
    CHECK(m.tendon().lever(i) == fingersmc::tendonLeverArm(m.params(), i));
    CHECK(m.tendon().dir_x(i) == Approx(-0.98480775301221).epsilon(1e-13));
    CHECK(m.tendon().flexor_dir_y(i) == Approx(0.17364817766693).epsilon(1e-13));
  }
}

TEST_CASE("parameters and models convert between float and double") {
  const Params<double> p;
  const Params<float> f = p.cast<float>();
  // Tolerance: one float rounding, 2^-24 relative (6e-8).
  CHECK(std::abs(static_cast<double>(f.inertia_kgm2(2)) / p.inertia_kgm2(2) - 1.0) < 6e-8);
  CHECK(std::abs(static_cast<double>(f.gravity_mps2(1)) / p.gravity_mps2(1) - 1.0) < 6e-8);
  const fingersmc::Model<float> mf = fingersmc::Model<double>(p).cast<float>();
  CHECK(std::abs(static_cast<double>(mf.inertial().k1) / fingersmc::Model<double>(p).inertial().k1 - 1.0) <
        1e-6);
  CHECK(fingersmc::validate(f).ok());
  // A changed parameter reaches the derived constants.
  Params<double> q;
  q.mass_kg(2) = 0.002;
  CHECK(fingersmc::Model<double>(q).inertial().moment3 == Approx(0.002 * 0.0068).epsilon(1e-14));
}
