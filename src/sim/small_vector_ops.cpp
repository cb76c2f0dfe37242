// SPDX-License-Identifier: BSD-3-Clause
// The small-state vector operations. Each loop computes every element from
// the inputs' same element only, so an output that aliases an input (as
// the integrators pass) is safe.
#include "small_vector_ops.hpp"

#include <nvector/nvector_serial.h>

#include <cmath>

#include "plant_dynamics.hpp"

namespace fingersmc::sim::detail {
namespace {

// The serial vector's results bit for bit: it computes a (x + y) when
// a == b and a (x - y) when a == -b; every other case of its own
// (a or b = +-1, z aliasing x or y) equals a x + b y exactly.
template <int N>
void linearSumN(sunrealtype a, const sunrealtype* xd, sunrealtype b, const sunrealtype* yd, sunrealtype* zd,
                sunindextype n) {
  const sunindextype len = N > 0 ? N : n;
  if (a == b) {
    for (sunindextype i = 0; i < len; ++i) zd[i] = a * (xd[i] + yd[i]);
  } else if (a == -b) {
    for (sunindextype i = 0; i < len; ++i) zd[i] = a * (xd[i] - yd[i]);
  } else {
    for (sunindextype i = 0; i < len; ++i) zd[i] = a * xd[i] + b * yd[i];
  }
}

void linearSum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  const sunrealtype* yd = NV_DATA_S(y);
  sunrealtype* zd = NV_DATA_S(z);
  if (n == kStates) return linearSumN<kStates>(a, xd, b, yd, zd, n);  // unrolled: the plant's usual length
  linearSumN<0>(a, xd, b, yd, zd, n);
}

void scale(sunrealtype c, N_Vector x, N_Vector z) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  sunrealtype* zd = NV_DATA_S(z);
  for (sunindextype i = 0; i < n; ++i) zd[i] = c * xd[i];
}

sunrealtype wSqrSumLocal(N_Vector x, N_Vector w) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  const sunrealtype* wd = NV_DATA_S(w);
  sunrealtype sum = 0.0;
  for (sunindextype i = 0; i < n; ++i) {
    const sunrealtype p = xd[i] * wd[i];
    sum += p * p;
  }
  return sum;
}

sunrealtype wrmsNorm(N_Vector x, N_Vector w) {
  return std::sqrt(wSqrSumLocal(x, w) / static_cast<sunrealtype>(NV_LENGTH_S(x)));
}

int linearCombination(int nvec, sunrealtype* c, N_Vector* xs, N_Vector z) {
  if (nvec == 2) {  // the serial vector's linear sum, as the serial vector does
    linearSum(c[0], xs[0], c[1], xs[1], z);
    return 0;
  }
  const sunindextype n = NV_LENGTH_S(z);
  sunrealtype* zd = NV_DATA_S(z);
  if (n > kMaxStates) {  // not the plant's: element by element
    for (sunindextype i = 0; i < n; ++i) {
      sunrealtype s = 0.0;
      for (int k = 0; k < nvec; ++k) s += c[k] * NV_DATA_S(xs[k])[i];
      zd[i] = s;
    }
    return 0;
  }
  // Vector by vector into a local sum (z may be one of the xs), in the
  // same order of additions as element by element.
  sunrealtype sum[kMaxStates] = {};
  for (int k = 0; k < nvec; ++k) {
    const sunrealtype* xd = NV_DATA_S(xs[k]);
    for (sunindextype i = 0; i < n; ++i) sum[i] += c[k] * xd[i];
  }
  for (sunindextype i = 0; i < n; ++i) zd[i] = sum[i];
  return 0;
}

int scaleAddMulti(int nvec, sunrealtype* a, N_Vector x, N_Vector* ys, N_Vector* zs) {
  const sunindextype n = NV_LENGTH_S(x);
  const sunrealtype* xd = NV_DATA_S(x);
  for (int k = 0; k < nvec; ++k) {
    const sunrealtype* yd = NV_DATA_S(ys[k]);
    sunrealtype* zd = NV_DATA_S(zs[k]);
    for (sunindextype i = 0; i < n; ++i) zd[i] = a[k] * xd[i] + yd[i];
  }
  return 0;
}

}  // namespace

void useSmallVectorOps(N_Vector v) noexcept {
  v->ops->nvlinearsum = linearSum;
  v->ops->nvscale = scale;
  v->ops->nvwrmsnorm = wrmsNorm;
  v->ops->nvwsqrsumlocal = wSqrSumLocal;
  v->ops->nvlinearcombination = linearCombination;
  v->ops->nvscaleaddmulti = scaleAddMulti;
}

}  // namespace fingersmc::sim::detail
