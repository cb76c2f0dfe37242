// SPDX-License-Identifier: BSD-3-Clause
// Start-up check of the inline sin/cos kernel (trig.hpp, detail::sinCos)
// against the C library: the benchmarks refuse to time a kernel that is
// fast because it is wrong.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <type_traits>

#include "fingersmc/trig.hpp"

namespace fingersmc::bench {

/// Distance in units in the last place between two finite values of one type.
template <class Scalar>
std::int64_t ulpDistance(Scalar a, Scalar b) {
  using Bits = std::conditional_t<sizeof(Scalar) == 8, std::int64_t, std::int32_t>;
  Bits ia, ib;
  std::memcpy(&ia, &a, sizeof a);
  std::memcpy(&ib, &b, sizeof b);
  // Map the sign-magnitude encoding onto a monotonic integer line.
  const std::int64_t la = ia < 0 ? std::int64_t(std::numeric_limits<Bits>::min()) - ia : std::int64_t(ia);
  const std::int64_t lb = ib < 0 ? std::int64_t(std::numeric_limits<Bits>::min()) - ib : std::int64_t(ib);
  return la > lb ? la - lb : lb - la;
}

/// Worst ulp error of detail::sinCos against std::sin/std::cos (in the
/// same type) over uniform points on [-bound, bound], the 200 neighbours of
/// each multiple of pi/2 there (where a poor reduction loses most), and 0.
/// Returns -1 when a non-finite argument does not give NaN like std does.
template <class Scalar>
std::int64_t worstSinCosUlps(int samples) {
  const Scalar bound = static_cast<Scalar>(detail::kSinCosKernelBound);
  std::int64_t worst = 0;
  auto check = [&worst](Scalar x) {
    Scalar s, c;
    detail::sinCos(x, s, c);
    const std::int64_t e = std::max(ulpDistance(s, Scalar(std::sin(x))), ulpDistance(c, Scalar(std::cos(x))));
    if (e > worst) worst = e;
  };
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uniform(-static_cast<double>(bound), static_cast<double>(bound));
  for (int i = 0; i < samples; ++i) check(static_cast<Scalar>(uniform(rng)));
  const double half_pi = 1.5707963267948966;
  for (int k = -20; k <= 20; ++k) {
    Scalar x = static_cast<Scalar>(k * half_pi);
    if (!(std::abs(x) <= bound)) continue;
    for (int j = 0; j < 100; ++j) x = std::nextafter(x, -bound);
    for (int j = 0; j < 200; ++j) {
      check(x);
      x = std::nextafter(x, bound);
    }
  }
  check(Scalar(0));
  for (Scalar x : {std::numeric_limits<Scalar>::quiet_NaN(), std::numeric_limits<Scalar>::infinity()}) {
    Scalar s, c;
    detail::sinCos(x, s, c);
    if (!std::isnan(s) || !std::isnan(c)) return -1;
  }
  return worst;
}

/// Prints and checks the kernel's accuracy; false when it is off.
/// Tolerance 2 ulp: fdlibm's and Cephes' kernels are within 1 ulp of the
/// exact value on the reduced range, the C library is within 1 ulp too.
inline bool sinCosKernelAgrees(int samples = 200000) {
  const std::int64_t ed = worstSinCosUlps<double>(samples);
  const std::int64_t ef = worstSinCosUlps<float>(samples);
  std::printf("sin/cos kernel vs C library, |x| <= %g: worst %lld ulp (double), %lld ulp (float); limit 2\n",
              detail::kSinCosKernelBound, static_cast<long long>(ed), static_cast<long long>(ef));
  const bool ok = ed >= 0 && ef >= 0 && ed <= 2 && ef <= 2;
  if (!ok)
    std::fprintf(stderr, "bench: the inline sin/cos kernel disagrees with the C library; not timing\n");
  return ok;
}

}  // namespace fingersmc::bench
