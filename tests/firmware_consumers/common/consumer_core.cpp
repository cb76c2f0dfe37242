// SPDX-License-Identifier: BSD-3-Clause
// A downstream firmware's use of the header-only core (fingersmc::core):
// SlidingModeController<float> with its default options, 100 periods of a
// step to a held reference, from a finger at rest. Exits 0 when every
// torque is finite, no step faulted and the controller pulls a flexor (the
// reference lies ahead of the finger), 1 otherwise. No heap, no exceptions:
// the controller is static, the console is the board's.
#include <cmath>

#include "board.h"
#include "fingersmc/sliding_mode.hpp"

namespace {
fingersmc::SlidingModeController<float> controller;
}

int main() {
  fingersmc::JointState<float> x;
  controller.reset(x.theta);
  fingersmc::ReferenceSample<float> r;
  r.theta << 0.3f, 0.4f, 0.2f;
  bool ok = true;
  float peak_flexor_N = 0.0f;
  for (int k = 0; k < 100; ++k) {
    fingersmc::TendonForces<float> forces;
    const fingersmc::JointVector<float> u = controller.step(x, r, forces);
    ok = ok && u.allFinite();
    peak_flexor_N = std::fmax(peak_flexor_N, forces.flexor.maxCoeff());
  }
  ok = ok && peak_flexor_N > 0.0f && controller.faultCount() == 0u;
  board_write(ok ? "consumer (C++ core): ok\n" : "consumer (C++ core): FAILED\n");
  return ok ? 0 : 1;
}
