// SPDX-License-Identifier: BSD-3-Clause
// Tests of spd_solve.hpp: the unrolled LDL^T against Eigen's general
// solvers on mass matrices and on random SPD matrices, and its detection of
// a matrix that is not positive definite.
#include <catch2/catch.hpp>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "fingersmc/dynamics.hpp"

namespace {
using Mat = fingersmc::JointMatrix<double>;
using Vec = fingersmc::JointVector<double>;
}  // namespace

TEST_CASE("LDL^T and adjugate solves and the inverse equal Eigen's LU on SPD matrices") {
  std::mt19937 rng(99u);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const fingersmc::Model<double> model;
  for (int n = 0; n < 500; ++n) {
    Mat M;
    if (n % 2 == 0) {
      M = fingersmc::massMatrix(model, fingersmc::Trig<double>(Vec(3 * u(rng), 3 * u(rng), 3 * u(rng))));
    } else {
      Mat A;
      for (int i = 0; i < 9; ++i) A(i) = u(rng);
      M = A * A.transpose() + 0.1 * Mat::Identity();  // SPD, cond up to ~1e3
    }
    const Vec b(u(rng), u(rng), u(rng));
    const fingersmc::Ldlt3<double> f(M);
    REQUIRE(f.positive());
    const Vec lu = M.fullPivLu().solve(b);
    // Tolerance 1e-11 relative: both solvers lose ~cond(M) eps, cond(M) up
    // to ~1e4 for the mass matrix.
    CHECK((f.solve(b) - lu).norm() < 1e-11 * lu.norm());
    CHECK((fingersmc::solveSpd3(M, b) - lu).norm() < 1e-11 * lu.norm());
    CHECK((f.inverse() * M - Mat::Identity()).norm() < 1e-11);
    // The factors themselves: L D L^T = M, tolerance 1e-14 of |M|.
    Mat L = Mat::Identity();
    L(1, 0) = f.l21;
    L(2, 0) = f.l31;
    L(2, 1) = f.l32;
    CHECK((L * Vec(f.d1, f.d2, f.d3).asDiagonal() * L.transpose() - M).norm() < 1e-14 * M.norm());
  }
}

TEST_CASE("LDL^T reports a matrix that is not positive definite") {
  Mat indefinite;
  indefinite << 2, 0, 0, 0, -1, 0, 0, 0, 3;
  CHECK_FALSE(fingersmc::Ldlt3<double>(indefinite).positive());
  Mat semidefinite;  // rank 2: the third pivot is zero
  semidefinite << 1, 1, 0, 1, 1, 0, 0, 0, 1;
  CHECK_FALSE(fingersmc::Ldlt3<double>(semidefinite).positive());
  Mat negative_last;
  negative_last << 1, 0, 0, 0, 1, 0, 0, 0, -1e-12;
  CHECK_FALSE(fingersmc::Ldlt3<double>(negative_last).positive());
  CHECK(fingersmc::Ldlt3<double>(Mat::Identity()).positive());
}
