// SPDX-License-Identifier: BSD-3-Clause
// The replay firmware: SlidingModeController<float> runs over the
// host's recorded default scenario (replay_data.hpp), sample by sample, and
// reports u_k, the tendon forces and the SysTick counts of each step
// through semihosting; tests/embedded/replay_tool (compare) checks them.
//
// Three controllers see the same inputs: step() alone, step() with the
// tendon allocation, and the C interface's step_tendons; each call is
// timed on its own. Output lines (all numbers hex, floats as IEEE bits):
//   S k  u_alone[3] u[3] flexor[3] extensor[3] u_c[3] flexor_c[3]
//        extensor_c[3] status fault ticks_alone ticks_tendons ticks_c
//        (and four reserved words)
//   E overhead_ticks stack_cpp_bytes stack_c_bytes
// The stack figures are high-water marks below main's frame over the run:
// the stack is painted (board_stack_paint) before the C call and again
// before the two C++ calls, outside the timed intervals; the deepest word
// written is the calls' stack (the C++ figure is the deeper of step() and
// step() with tendon forces).
#include <cstdint>
#include <cstring>

#include "board.h"
#include "fingersmc/c/fingersmc.h"
#include "fingersmc/sliding_mode.hpp"
#include "replay_data.hpp"

namespace {

using Controller = fingersmc::SlidingModeController<float>;

// Static storage: no heap, nothing large on the stack.
Controller alone;
Controller with_tendons;
fingersmc_smc_f c_controller;
constexpr std::uint32_t kStackPaintBytes = 4096;  // far below the 16 KiB reserve

// Each timed call is an out-of-line function, and the SysTick reads are
// volatile, so the compiler cannot move the step's work out of the timed
// interval.
__attribute__((noinline)) void stepAlone(const fingersmc::JointState<float>& x,
                                         const fingersmc::ReferenceSample<float>& r,
                                         fingersmc::JointVector<float>& u) {
  u = alone.step(x, r);
}
__attribute__((noinline)) void stepTendons(const fingersmc::JointState<float>& x,
                                           const fingersmc::ReferenceSample<float>& r,
                                           fingersmc::JointVector<float>& u,
                                           fingersmc::TendonForces<float>& f) {
  u = with_tendons.step(x, r, f);
}
__attribute__((noinline)) void emptyCall(const fingersmc::JointState<float>&,
                                         const fingersmc::ReferenceSample<float>&,
                                         fingersmc::JointVector<float>& u) {
  __asm volatile("" : : "r"(&u) : "memory");
}

char line[400];
std::size_t used = 0;

void putHex(std::uint32_t v) {
  line[used++] = ' ';
  for (int i = 7; i >= 0; --i) {
    const unsigned d = (v >> (4 * i)) & 0xFu;
    line[used++] = static_cast<char>(d < 10u ? '0' + d : 'a' + (d - 10u));
  }
}
void putFloat(float f) {
  std::uint32_t bits;
  std::memcpy(&bits, &f, sizeof bits);
  putHex(bits);
}
void putDec(std::uint32_t v) {
  char digits[10];
  int n = 0;
  do {
    digits[n++] = static_cast<char>('0' + v % 10u);
    v /= 10u;
  } while (v != 0u);
  while (n > 0) line[used++] = digits[--n];
}
void endLine() {
  line[used++] = '\n';
  line[used] = '\0';
  board_write(line);
  used = 0;
}

}  // namespace

int main() {
  fingersmc_smc_options options;
  fingersmc_smc_options_default(&options);  // spec 7, as the C++ defaults
  char error[128];
  if (fingersmc_smc_f_init(&c_controller, &options, error, sizeof error) != FINGERSMC_OK) {
    board_write("replay: ");
    board_write(error);
    board_write("\n");
    return 1;
  }
  const ReplayInput& first = kReplayInputs[0];
  const fingersmc::JointVector<float> theta0(first.theta_rad[0], first.theta_rad[1], first.theta_rad[2]);
  alone.reset(theta0);
  with_tendons.reset(theta0);
  fingersmc_smc_f_reset(&c_controller, first.theta_rad);
  std::uint32_t stack_cpp = 0, stack_c = 0;

  board_systick_free_running();
  // The cost of the timing itself: two SysTick reads around an empty call.
  std::uint32_t overhead = 0xFFFFFFu;
  {
    fingersmc::JointState<float> x;
    fingersmc::ReferenceSample<float> r;
    fingersmc::JointVector<float> u;
    for (int i = 0; i < 64; ++i) {
      const std::uint32_t t0 = board_systick_now();
      emptyCall(x, r, u);
      const std::uint32_t t1 = board_systick_now();
      const std::uint32_t d = board_systick_elapsed(t0, t1);
      if (d < overhead) overhead = d;
    }
  }

  for (int k = 0; k < kReplaySampleCount; ++k) {
    const ReplayInput& in = kReplayInputs[k];
    fingersmc::JointState<float> x;
    fingersmc::ReferenceSample<float> r;
    fingersmc_state_f xc;
    fingersmc_reference_f rc;
    for (int i = 0; i < 3; ++i) {
      x.theta(i) = xc.theta_rad[i] = in.theta_rad[i];
      x.omega(i) = xc.omega_rad_s[i] = in.omega_rad_s[i];
      r.theta(i) = rc.theta_rad[i] = in.ref_theta_rad[i];
      r.omega(i) = rc.omega_rad_s[i] = in.ref_omega_rad_s[i];
      r.alpha(i) = rc.alpha_rad_s2[i] = in.ref_alpha_rad_s2[i];
    }
    fingersmc::JointVector<float> u_alone, u;
    fingersmc::TendonForces<float> f;
    float u_c[3];
    fingersmc_tendon_forces_f f_c;

    // Each pair of SysTick reads encloses one call; painting and scanning
    // the stack happen outside them (no interrupt is enabled).
    board_stack_paint(kStackPaintBytes);
    const std::uint32_t c0 = board_systick_now();
    const fingersmc_status status_c = fingersmc_smc_f_step_tendons(&c_controller, &xc, &rc, u_c, &f_c);
    const std::uint32_t c1 = board_systick_now();
    const std::uint32_t used_c = board_stack_used(kStackPaintBytes);
    board_stack_paint(kStackPaintBytes);
    const std::uint32_t t0 = board_systick_now();
    stepAlone(x, r, u_alone);
    const std::uint32_t t1 = board_systick_now();
    stepTendons(x, r, u, f);
    const std::uint32_t t2 = board_systick_now();
    const std::uint32_t used_cpp = board_stack_used(kStackPaintBytes);
    if (used_c > stack_c) stack_c = used_c;
    if (used_cpp > stack_cpp) stack_cpp = used_cpp;

    line[used++] = 'S';
    line[used++] = ' ';
    putDec(static_cast<std::uint32_t>(k));
    for (int i = 0; i < 3; ++i) putFloat(u_alone(i));
    for (int i = 0; i < 3; ++i) putFloat(u(i));
    for (int i = 0; i < 3; ++i) putFloat(f.flexor(i));
    for (int i = 0; i < 3; ++i) putFloat(f.extensor(i));
    for (int i = 0; i < 3; ++i) putFloat(u_c[i]);
    for (int i = 0; i < 3; ++i) putFloat(f_c.flexor_N[i]);
    for (int i = 0; i < 3; ++i) putFloat(f_c.extensor_N[i]);
    const bool ok = with_tendons.status() == fingersmc::Status::ok &&
                    with_tendons.allocationStatus() == fingersmc::Status::ok && status_c == FINGERSMC_OK;
    putHex(ok ? 0u : 1u);
    putHex(with_tendons.fault() || alone.fault() ? 1u : 0u);
    putHex(board_systick_elapsed(t0, t1));
    putHex(board_systick_elapsed(t1, t2));
    putHex(board_systick_elapsed(c0, c1));
    for (int i = 0; i < 4; ++i) putHex(0u);
    endLine();
  }
  line[used++] = 'E';
  putHex(overhead);
  putHex(stack_cpp);
  putHex(stack_c);
  endLine();
  return 0;
}
