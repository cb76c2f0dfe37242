// SPDX-License-Identifier: BSD-3-Clause
// Polynomial reference (spec 6): evaluation, the least-squares fit, and the
// default fit checked against an independent implementation (numpy).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "fingersmc/io/reference_fit.hpp"
#include "fingersmc/reference.hpp"

using fingersmc::JointVector;
using fingersmc::PolynomialReference;
using fingersmc::io::fitReference;
using fingersmc::io::InputError;
using fingersmc::io::ReferenceData;

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// A known sixth-order polynomial per joint in raw seconds, its first and
// second derivative (evaluated term by term, not by Horner).
struct RawPoly {
  double c[3][7] = {{0.2, 1.5, -3.0, 4.0, -2.5, 0.7, -0.08},
                    {0.25, -0.4, 6.0, -9.0, 5.0, -1.1, 0.3},
                    {0.1, 0.9, -1.0, 2.0, 1.5, -2.0, 0.6}};
  double value(int i, double t, int derivative) const {
    double sum = 0.0;
    for (int j = derivative; j < 7; ++j) {
      double factor = 1.0;
      for (int d = 0; d < derivative; ++d) factor *= static_cast<double>(j - d);
      sum += factor * c[i][j] * std::pow(t, j - derivative);
    }
    return sum;
  }
};

ReferenceData sampled(const RawPoly& p, int n, double t0, double t1) {
  ReferenceData d;
  d.path = "synthetic";
  for (int k = 0; k < n; ++k) {
    const double t = t0 + (t1 - t0) * k / (n - 1);
    d.t_s.push_back(t);
    d.theta_rad.push_back(JointVector<double>(p.value(0, t, 0), p.value(1, t, 0), p.value(2, t, 0)));
  }
  return d;
}

std::string defaultDataPath() { return std::string(FINGERSMC_SOURCE_DIR) + "/data/index_finger_closing.csv"; }

}  // namespace

TEST_CASE("fit recovers a known sixth-order polynomial to round-off") {
  const RawPoly p;
  // A span away from 0 (t in [0.3, 1.26]) so that raw powers would be badly
  // scaled; 13 samples as the default data.
  const ReferenceData d = sampled(p, 13, 0.3, 1.26);
  const auto fit = fitReference(d, 6);
  // The values are O(1) rad; the scaled Vandermonde matrix has a condition
  // number near 1e2, so round-off stays below 1e-12; derivatives pick up
  // 1/half_span = 2.1 and its square.
  for (int k = 0; k <= 96; ++k) {
    const double t = 0.3 + 0.96 * k / 96.0;
    const auto r = fit.polynomial.evaluate(t);
    for (int i = 0; i < 3; ++i) {
      CHECK(r.theta(i) == Approx(p.value(i, t, 0)).margin(1e-12));
      CHECK(r.omega(i) == Approx(p.value(i, t, 1)).margin(1e-10));
      CHECK(r.alpha(i) == Approx(p.value(i, t, 2)).margin(1e-9));
    }
  }
  // An exact fit leaves no residual beyond round-off.
  CHECK(fit.rms_residual_rad.maxCoeff() < 1e-13);
}

TEST_CASE("fit of the default data matches numpy.polyfit") {
  const auto data = fingersmc::io::readReferenceCsv(defaultDataPath());
  REQUIRE(data.t_s.size() == 13);
  const auto fit = fitReference(data);
  CHECK(fit.polynomial.order == 6);
  CHECK(fit.polynomial.t_begin_s == 0.0);
  CHECK(fit.polynomial.t_end_s == Approx(0.96).margin(1e-15));
  // Reference values from /usr/bin/python3 numpy 1.24 np.polyfit(t, deg, 6)
  // (SVD least squares in raw seconds), an implementation independent of
  // ours. 1e-8 deg covers numpy's raw-time conditioning (about 1e8).
  struct Expected {
    double t, theta_deg[3], omega_deg_s[3];
  };
  const Expected expected[] = {
      {0.0,
       {10.781140390568972, 14.399219814239512, 5.510075017861126},
       {1.5436816598710255, 60.66829161168679, -16.2419889227708}},
      {0.5,
       {46.79606537707336, 73.84371542946806, 45.08298292543942},
       {167.71328677687623, 188.02252377301866, 147.06004253048644}},
  };
  for (const Expected& e : expected) {
    const auto r = fit.polynomial.evaluate(e.t);
    for (int i = 0; i < 3; ++i) {
      CHECK(r.theta(i) * kRadToDeg == Approx(e.theta_deg[i]).margin(1e-8));
      CHECK(r.omega(i) * kRadToDeg == Approx(e.omega_deg_s[i]).margin(1e-7));
    }
  }
  // PIP acceleration at 0.5 s, numpy: -496.38810512156465 deg/s^2.
  CHECK(fit.polynomial.evaluate(0.5).alpha(1) * kRadToDeg == Approx(-496.38810512156465).margin(1e-6));
  // numpy's RMS residuals [deg]; 1e-9 deg as above.
  CHECK(fit.rms_residual_rad(0) * kRadToDeg == Approx(0.19929457248310462).margin(1e-9));
  CHECK(fit.rms_residual_rad(1) * kRadToDeg == Approx(0.26421076196435883).margin(1e-9));
  CHECK(fit.rms_residual_rad(2) * kRadToDeg == Approx(0.3118920692244883).margin(1e-9));
}

TEST_CASE("fit residual is orthogonal to every power of the scaled time") {
  // The least-squares optimality condition V^T r = 0, computed through
  // evaluate() rather than through the fit's own matrices.
  const auto data = fingersmc::io::readReferenceCsv(defaultDataPath());
  for (int order = 0; order <= 10; ++order) {
    const auto fit = fitReference(data, order);
    const auto& P = fit.polynomial;
    for (int i = 0; i < 3; ++i) {
      double sum_sq = 0.0;
      for (int j = 0; j <= order; ++j) {
        double dot = 0.0;
        for (std::size_t k = 0; k < data.t_s.size(); ++k) {
          const double s = (data.t_s[k] - P.t_mid_s) / P.half_span_s;
          dot += (data.theta_rad[k](i) - P.evaluate(data.t_s[k]).theta(i)) * std::pow(s, j);
        }
        // Angles are O(1) rad over 13 samples: round-off of 1e-11 allows
        // the order-10 fit's larger coefficients.
        CHECK(std::abs(dot) < 1e-11);
      }
      for (std::size_t k = 0; k < data.t_s.size(); ++k) {
        const double r = data.theta_rad[k](i) - P.evaluate(data.t_s[k]).theta(i);
        sum_sq += r * r;
      }
      // The reported RMS equals the one recomputed from evaluate().
      CHECK(fit.rms_residual_rad(i) == Approx(std::sqrt(sum_sq / 13.0)).epsilon(1e-9).margin(1e-15));
    }
  }
}

TEST_CASE("evaluate derivatives equal central differences of the angle") {
  const auto fit = fitReference(fingersmc::io::readReferenceCsv(defaultDataPath()));
  const auto& P = fit.polynomial;
  const double h = 1e-5;
  for (double t = 0.01; t < 0.95; t += 0.0731) {
    const auto r = P.evaluate(t);
    const auto rp = P.evaluate(t + h), rm = P.evaluate(t - h);
    for (int i = 0; i < 3; ++i) {
      // Central difference error h^2/6 f''' ~ 1e-10 * 1e4 rad/s^3 plus
      // round-off 1e-16/h: 1e-5 rad/s and 1e-3 rad/s^2 are far above both.
      CHECK((rp.theta(i) - rm.theta(i)) / (2 * h) == Approx(r.omega(i)).margin(1e-5));
      CHECK((rp.omega(i) - rm.omega(i)) / (2 * h) == Approx(r.alpha(i)).margin(1e-3));
    }
  }
}

TEST_CASE("evaluate holds the end values with zero derivatives outside the samples") {
  const auto fit = fitReference(fingersmc::io::readReferenceCsv(defaultDataPath()));
  const auto& P = fit.polynomial;
  const auto first = P.evaluate(P.t_begin_s), last = P.evaluate(P.t_end_s);
  for (double t : {-1.0, -1e-9, 0.96 + 1e-9, 1.2, 100.0}) {
    const auto r = P.evaluate(t);
    const auto& end = t < P.t_begin_s ? first : last;
    CHECK(r.theta == end.theta);  // exact: the same clamped time is evaluated
    CHECK(r.omega.isZero(0.0));
    CHECK(r.alpha.isZero(0.0));
  }
  // Inside, at the end points, the derivatives are the polynomial's.
  CHECK(first.omega(1) * kRadToDeg == Approx(60.66829161168679).margin(1e-7));
}

TEST_CASE("float evaluation agrees with double") {
  const auto fit = fitReference(fingersmc::io::readReferenceCsv(defaultDataPath()));
  const PolynomialReference<float> pf = fit.polynomial.cast<float>();
  for (int k = 0; k <= 960; k += 7) {
    const double t = k * 1e-3;
    const auto rd = fit.polynomial.evaluate(t);
    const auto rf = pf.evaluate(static_cast<float>(t));
    // float epsilon 1.2e-7 times the coefficient sums (~10 rad, ~100 rad/s,
    // ~1e3 rad/s^2 after scaling): 1e-5 rad, 1e-4 rad/s, 2e-3 rad/s^2.
    for (int i = 0; i < 3; ++i) {
      CHECK(static_cast<double>(rf.theta(i)) == Approx(rd.theta(i)).margin(1e-5));
      CHECK(static_cast<double>(rf.omega(i)) == Approx(rd.omega(i)).margin(1e-4));
      CHECK(static_cast<double>(rf.alpha(i)) == Approx(rd.alpha(i)).margin(2e-3));
    }
  }
}

TEST_CASE("order zero fits the mean and one sample is enough for it") {
  ReferenceData d;
  d.path = "one.csv";
  d.t_s = {0.25};
  d.theta_rad = {JointVector<double>(0.1, 0.2, 0.3)};
  const auto fit = fitReference(d, 0);
  const auto r = fit.polynomial.evaluate(0.25);
  CHECK(r.theta.isApprox(JointVector<double>(0.1, 0.2, 0.3), 1e-15));
  CHECK(r.omega.isZero(0.0));
  d.t_s = {0.0, 1.0};
  d.theta_rad = {JointVector<double>(0.0, 1.0, 2.0), JointVector<double>(2.0, 3.0, 4.0)};
  const auto mean = fitReference(d, 0);
  CHECK(mean.polynomial.evaluate(0.5).theta.isApprox(JointVector<double>(1.0, 2.0, 3.0), 1e-15));
  CHECK(mean.rms_residual_rad.isApprox(JointVector<double>::Ones(), 1e-15));
}

TEST_CASE("fit rejects an order outside 0..kMaxOrder and too few samples") {
  const RawPoly p;
  const ReferenceData d = sampled(p, 6, 0.0, 1.0);
  auto message = [&](int order) -> std::string {
    try {
      (void)fitReference(d, order);
    } catch (const InputError& e) {
      CHECK(e.file() == "synthetic");
      return e.what();
    }
    return "no error";
  };
  CHECK(message(-1) == "synthetic: field 'order': polynomial order -1 is outside 0..10");
  CHECK(message(11) == "synthetic: field 'order': polynomial order 11 is outside 0..10");
  CHECK(message(6) == "synthetic: 6 samples are too few for a polynomial of order 6 (need at least 7)");
  CHECK_NOTHROW(fitReference(d, 5));

  ReferenceData mismatched = d;
  mismatched.theta_rad.pop_back();
  CHECK_THROWS_WITH(fitReference(mismatched, 2), "synthetic: 6 times but 5 angle rows");
  ReferenceData unsorted = d;
  std::swap(unsorted.t_s[2], unsorted.t_s[3]);
  CHECK_THROWS_WITH(fitReference(unsorted, 2), Catch::Contains("strictly increasing"));
  ReferenceData nan = d;
  nan.theta_rad[4](1) = std::nan("");
  CHECK_THROWS_WITH(fitReference(nan, 2), "synthetic: sample 4 is not finite");
}

TEST_CASE("fit reports values it cannot represent instead of returning infinities") {
  ReferenceData d;
  d.path = "big.csv";
  d.t_s = {0.0, 1.0, 2.0};
  d.theta_rad = {JointVector<double>(0, 0, 0), JointVector<double>(1e308, 0, 0),
                 JointVector<double>(-1e308, 0, 0)};
  CHECK_THROWS_WITH(fitReference(d, 2), "big.csv: the fit is not finite: angles too large");
  // Times at the ends of the double range still give a finite scaling.
  d.t_s = {-1e308, 0.0, 1e308};
  d.theta_rad = {JointVector<double>(0, 0, 0), JointVector<double>(1, 1, 1), JointVector<double>(2, 2, 2)};
  const auto fit = fitReference(d, 1);
  CHECK(fit.polynomial.evaluate(0.0).theta.isApprox(JointVector<double>(1, 1, 1), 1e-12));
}
