// SPDX-License-Identifier: BSD-3-Clause
// One computation through the installed fingersmc::core: the mass matrix
// and gravity torques of the straight finger, checked against the hand
// values of tests/test_dynamics.cpp, and a tendon allocation. Exit 0 on
// success, 1 with a one-line message on a mismatch.
#include <cmath>
#include <cstdio>

#include <fingersmc/dynamics.hpp>
#include <fingersmc/tendons.hpp>

int main() {
  const fingersmc::Model<double> model;  // Table 1 defaults
  if (!fingersmc::validate(model.params()).ok()) {
    std::fprintf(stderr, "downstream: default parameters do not validate\n");
    return 1;
  }
  const fingersmc::JointVector<double> th = fingersmc::JointVector<double>::Zero();
  const fingersmc::Trig<double> t(th);
  const fingersmc::JointMatrix<double> M = fingersmc::massMatrix(model, t);
  const fingersmc::JointVector<double> G = fingersmc::gravityVector(model, t);
  // Hand values at th = 0 (tests/test_dynamics.cpp); 1e-12 relative.
  const double m11 = 1.5164588e-5, g1 = 3.5808462e-3;
  if (std::abs(M(0, 0) / m11 - 1.0) > 1e-12 || std::abs(G(0) / g1 - 1.0) > 1e-12) {
    std::fprintf(stderr, "downstream: M11 = %.10g (expected %.10g), G1 = %.10g (expected %.10g)\n", M(0, 0),
                 m11, G(0), g1);
    return 1;
  }
  // Hold the finger against gravity with pulling tendons.
  fingersmc::TendonForces<double> f;
  const fingersmc::TendonMap<double> R = fingersmc::tendonMap(model, t);
  const fingersmc::Status s =
      fingersmc::allocateTendonForces(R, G, fingersmc::AllocationOptions<double>{}, f);
  if (s != fingersmc::Status::ok || (R.jointTorques(f) - G).norm() > 1e-15) {
    std::fprintf(stderr, "downstream: allocation status %s\n", fingersmc::toString(s));
    return 1;
  }
  std::printf("downstream: M11 = %.6e kg m^2, G1 = %.6e N m, flexor forces %.4f %.4f %.4f N\n", M(0, 0), G(0),
              f.flexor(0), f.flexor(1), f.flexor(2));
  return 0;
}
