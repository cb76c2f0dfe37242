// SPDX-License-Identifier: BSD-3-Clause
// Solving with a 3x3 symmetric positive definite matrix (the mass matrix):
// an unrolled LDL^T factorization (no pivoting is needed for SPD, no heap;
// it tells whether M is positive definite and serves repeated solves), and
// a one-shot solve by the adjugate with a single division.
#pragma once

#include "fingersmc/types.hpp"

namespace fingersmc {

/// LDL^T factors of a 3x3 SPD matrix: M = L D L^T, L unit lower triangular.
template <class Scalar>
struct Ldlt3 {
  Scalar d1, d2, d3;     ///< the diagonal D
  Scalar l21, l31, l32;  ///< the strict lower triangle of L

  /// Factors M; only its lower triangle is read. For a matrix that is not
  /// positive definite some d_i is <= 0 (see positive()).
  explicit Ldlt3(const JointMatrix<Scalar>& M) noexcept {
    d1 = M(0, 0);
    l21 = M(1, 0) / d1;
    l31 = M(2, 0) / d1;
    d2 = M(1, 1) - l21 * l21 * d1;
    l32 = (M(2, 1) - l31 * l21 * d1) / d2;
    d3 = M(2, 2) - l31 * l31 * d1 - l32 * l32 * d2;
  }

  /// True when every pivot is positive (M positive definite).
  [[nodiscard]] bool positive() const noexcept { return d1 > Scalar(0) && d2 > Scalar(0) && d3 > Scalar(0); }

  /// x = M^-1 b.
  JointVector<Scalar> solve(const NonDeduced<JointVector<Scalar>>& b) const noexcept {
    const Scalar y1 = b(0);
    const Scalar y2 = b(1) - l21 * y1;
    const Scalar y3 = b(2) - l31 * y1 - l32 * y2;
    JointVector<Scalar> x;
    x(2) = y3 / d3;
    x(1) = y2 / d2 - l32 * x(2);
    x(0) = y1 / d1 - l21 * x(1) - l31 * x(2);
    return x;
  }

  /// M^-1, for the rare callers that need its entries (stick friction).
  JointMatrix<Scalar> inverse() const noexcept {
    JointMatrix<Scalar> inv;
    for (int j = 0; j < kJoints; ++j) inv.col(j) = solve(JointVector<Scalar>::Unit(j));
    return inv;
  }
};

/// x = M^-1 b for a 3x3 SPD matrix M, by the adjugate: x = adj(M) b / det M
/// (only the lower triangle is read). Its six 2x2 cofactors are independent
/// products, so the one division is the only long latency on the path,
/// where LDL^T chains three dependent divisions (pivot, l32, x3); the
/// speed-up and the accuracy measured against LDL^T are in
/// docs/performance.md. For an SPD M of condition ~1e4 (the finger's mass
/// matrix) its error is of the order of LDL^T's (tests/test_core_spd_solve.cpp
/// bounds it against an LU solve). The caller ensures M is SPD
/// (Ldlt3::positive()).
template <class Scalar>
JointVector<Scalar> solveSpd3(const JointMatrix<Scalar>& M,
                              const NonDeduced<JointVector<Scalar>>& b) noexcept {
  const Scalar a = M(0, 0), p = M(1, 0), q = M(2, 0), d = M(1, 1), e = M(2, 1), f = M(2, 2);
  const Scalar c11 = d * f - e * e;
  const Scalar c12 = q * e - p * f;
  const Scalar c13 = p * e - q * d;
  const Scalar c22 = a * f - q * q;
  const Scalar c23 = p * q - a * e;
  const Scalar c33 = a * d - p * p;
  const Scalar inv_det = Scalar(1) / (a * c11 + p * c12 + q * c13);
  return JointVector<Scalar>((c11 * b(0) + c12 * b(1) + c13 * b(2)) * inv_det,
                             (c12 * b(0) + c22 * b(1) + c23 * b(2)) * inv_det,
                             (c13 * b(0) + c23 * b(1) + c33 * b(2)) * inv_det);
}

}  // namespace fingersmc
