// Tests of the inline sin/cos kernel of trig.hpp against the C library,
// and of the addition-theorem sums of Trig.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include <fingersmc/trig.hpp>

namespace {

// Distance in units in the last place between two finite values of the
// same sign region (ordered integer representation).
template <class Scalar>
std::int64_t ulpDistance(Scalar a, Scalar b) {
  using Int = std::conditional_t<sizeof(Scalar) == 8, std::int64_t, std::int32_t>;
  Int ia, ib;
  std::memcpy(&ia, &a, sizeof a);
  std::memcpy(&ib, &b, sizeof b);
  if (ia < 0) ia = std::numeric_limits<Int>::min() - ia;
  if (ib < 0) ib = std::numeric_limits<Int>::min() - ib;
  const std::int64_t d = static_cast<std::int64_t>(ia) - static_cast<std::int64_t>(ib);
  return d < 0 ? -d : d;
}

// The kernel's error is measured against the C library evaluated in long
// double, rounded to Scalar: ~0.5 ulp itself. The kernel is documented
// at 2 ulp; near a zero of sin or cos an absolute bound of 2 ulp of 1 is
// used instead, since a relative ulp count is meaningless there.
template <class Scalar>
void checkKernel(Scalar x) {
  Scalar s, c;
  fingersmc::detail::sinCos(x, s, c);
  const Scalar rs = static_cast<Scalar>(std::sin(static_cast<long double>(x)));
  const Scalar rc = static_cast<Scalar>(std::cos(static_cast<long double>(x)));
  const Scalar eps = std::numeric_limits<Scalar>::epsilon();
  const bool s_ok = ulpDistance(s, rs) <= 2 || std::abs(s - rs) <= Scalar(2) * eps * Scalar(0.5);
  const bool c_ok = ulpDistance(c, rc) <= 2 || std::abs(c - rc) <= Scalar(2) * eps * Scalar(0.5);
  if (!s_ok || !c_ok) {
    INFO("x = " << static_cast<double>(x) << " sin " << static_cast<double>(s) << " vs "
                << static_cast<double>(rs) << " cos " << static_cast<double>(c) << " vs "
                << static_cast<double>(rc));
    CHECK(s_ok);
    CHECK(c_ok);
  }
}

}  // namespace

TEMPLATE_TEST_CASE("sinCos kernel is within 2 ulp of the C library on the kernel's range", "[trig]", float,
                   double) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> wide(-32.0, 32.0);
  std::uniform_real_distribution<double> finger(-0.5, 2.5);
  for (int i = 0; i < 200000; ++i) {
    checkKernel(static_cast<TestType>(wide(rng)));
    checkKernel(static_cast<TestType>(finger(rng)));
  }
  // Quadrant boundaries and their neighbours, where reduction errors show.
  for (int k = -20; k <= 20; ++k) {
    const TestType x = static_cast<TestType>(k * 1.5707963267948966);
    checkKernel(x);
    checkKernel(std::nextafter(x, std::numeric_limits<TestType>::infinity()));
    checkKernel(std::nextafter(x, -std::numeric_limits<TestType>::infinity()));
  }
  checkKernel(TestType(0));
  checkKernel(TestType(-0.0));
  checkKernel(TestType(1e-30));
}

TEMPLATE_TEST_CASE("sinCos falls back to the C library outside its range and for NaN", "[trig]", float,
                   double) {
  TestType s, c;
  for (TestType x : {TestType(40), TestType(-1000), TestType(1e6)}) {
    fingersmc::detail::sinCos(x, s, c);
    CHECK(s == std::sin(x));  // exact: the same library call
    CHECK(c == std::cos(x));
  }
  fingersmc::detail::sinCos(std::numeric_limits<TestType>::quiet_NaN(), s, c);
  CHECK(std::isnan(s));
  CHECK(std::isnan(c));
  fingersmc::detail::sinCos(std::numeric_limits<TestType>::infinity(), s, c);
  CHECK(std::isnan(s));
  CHECK(std::isnan(c));
}

TEMPLATE_TEST_CASE("Trig's sums equal sin and cos of the summed angles", "[trig]", float, double) {
  // The addition theorems add a few roundings: 8 eps absolute for values
  // bounded by 1.
  const TestType tol = TestType(8) * std::numeric_limits<TestType>::epsilon();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-3.0, 3.0);
  for (int i = 0; i < 10000; ++i) {
    const fingersmc::JointVector<TestType> th(static_cast<TestType>(d(rng)), static_cast<TestType>(d(rng)),
                                              static_cast<TestType>(d(rng)));
    const fingersmc::Trig<TestType> t(th);
    const long double a12 = static_cast<long double>(th(0)) + th(1);
    const long double a23 = static_cast<long double>(th(1)) + th(2);
    const long double a123 = a12 + th(2);
    CHECK(std::abs(t.s12 - static_cast<TestType>(std::sin(a12))) <= tol);
    CHECK(std::abs(t.c12 - static_cast<TestType>(std::cos(a12))) <= tol);
    CHECK(std::abs(t.s23 - static_cast<TestType>(std::sin(a23))) <= tol);
    CHECK(std::abs(t.c23 - static_cast<TestType>(std::cos(a23))) <= tol);
    CHECK(std::abs(t.s123 - static_cast<TestType>(std::sin(a123))) <= tol);
    CHECK(std::abs(t.c123 - static_cast<TestType>(std::cos(a123))) <= tol);
  }
}

// trigNear() adds to the base's kernel values a correction whose own
// error is far below theirs: within 1.5 eps absolute of the long double
// sines and cosines (the kernel's bound is 1 eps), and the sums as in
// Trig. Beyond kTrigNearBound, and for a NaN, it is Trig(theta) itself.
TEMPLATE_TEST_CASE("trigNear equals sin and cos of the angles near a base", "[trig]", float, double) {
  using V = fingersmc::JointVector<TestType>;
  const TestType eps = std::numeric_limits<TestType>::epsilon();
  const TestType tol = TestType(1.5) * eps, sum_tol = TestType(8) * eps;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(-3.0, 3.0),
      step(-fingersmc::kTrigNearBound, fingersmc::kTrigNearBound);
  for (int i = 0; i < 20000; ++i) {
    const V base(static_cast<TestType>(angle(rng)), static_cast<TestType>(angle(rng)),
                 static_cast<TestType>(angle(rng)));
    const V th = base + V(static_cast<TestType>(step(rng)), static_cast<TestType>(step(rng)),
                          static_cast<TestType>(step(rng)));
    const fingersmc::Trig<TestType> t = fingersmc::trigNear(fingersmc::Trig<TestType>(base), base, th);
    const TestType s[3] = {t.s1, t.s2, t.s3}, c[3] = {t.c1, t.c2, t.c3};
    for (int j = 0; j < 3; ++j) {
      CHECK(std::abs(s[j] - static_cast<TestType>(std::sin(static_cast<long double>(th(j))))) <= tol);
      CHECK(std::abs(c[j] - static_cast<TestType>(std::cos(static_cast<long double>(th(j))))) <= tol);
    }
    const long double a123 = static_cast<long double>(th(0)) + th(1) + th(2);
    CHECK(std::abs(t.s123 - static_cast<TestType>(std::sin(a123))) <= sum_tol);
    CHECK(std::abs(t.c123 - static_cast<TestType>(std::cos(a123))) <= sum_tol);
  }
  const V base(TestType(0.3), TestType(-0.2), TestType(1.1));
  const fingersmc::Trig<TestType> tb(base);
  const V far = base + V(TestType(0), TestType(0.07), TestType(0));
  const fingersmc::Trig<TestType> t_far = fingersmc::trigNear(tb, base, far), t_kernel(far);
  CHECK(t_far.s2 == t_kernel.s2);
  CHECK(t_far.c2 == t_kernel.c2);
  CHECK(t_far.s1 == t_kernel.s1);
  const V nan(TestType(0.3), std::numeric_limits<TestType>::quiet_NaN(), TestType(1.1));
  CHECK(std::isnan(fingersmc::trigNear(tb, base, nan).s2));
}

TEMPLATE_TEST_CASE("sinCosMany equals the scalar kernel bit for bit, on SIMD lanes or not", "[trig]", float,
                   double) {
  std::mt19937_64 rng(2007);
  std::uniform_real_distribution<double> wide(-32.0, 32.0);
  auto same = [](TestType a, TestType b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  long mismatches = 0;
  for (int i = 0; i < 100000; ++i) {
    TestType x3[3], s3[3], c3[3], x2[2], s2[2], c2[2];
    for (TestType& v : x3) v = static_cast<TestType>(wide(rng));
    // Now and then an angle outside the kernel's range or NaN: the whole
    // call falls back, and still equals sinCos() angle by angle.
    if (i % 97 == 0)
      x3[i % 3] = static_cast<TestType>(i % 2 ? 1e5 : std::numeric_limits<double>::quiet_NaN());
    x2[0] = x3[1];
    x2[1] = x3[2];
    fingersmc::detail::sinCosMany(x3, s3, c3);
    fingersmc::detail::sinCosMany(x2, s2, c2);
    for (int j = 0; j < 3; ++j) {
      TestType s, c;
      fingersmc::detail::sinCos(x3[j], s, c);
      if (!(same(s, s3[j]) && same(c, c3[j]))) ++mismatches;
      if (j > 0 && !(same(s, s2[j - 1]) && same(c, c2[j - 1]))) ++mismatches;
    }
  }
  CHECK(mismatches == 0);
  // Signed zeros and quadrant boundaries keep their signs on the lanes.
  const TestType edge[4] = {TestType(-0.0), TestType(0.0), static_cast<TestType>(1.5707963267948966),
                            static_cast<TestType>(-3.141592653589793)};
  TestType s4[4], c4[4];
  fingersmc::detail::sinCosMany(edge, s4, c4);
  for (int j = 0; j < 4; ++j) {
    TestType s, c;
    fingersmc::detail::sinCos(edge[j], s, c);
    CHECK(same(s, s4[j]));
    CHECK(same(c, c4[j]));
  }
}
