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

// Initializes the C controller from the C interface's defaults and starts
// all three controllers at the first recorded angles; false (with the
// reason written) when the C interface refuses its options.
bool initControllers() {
  fingersmc_smc_options options;
  fingersmc_smc_options_default(&options);  // spec 7, as the C++ defaults
  char error[128];
  if (fingersmc_smc_f_init(&c_controller, &options, error, sizeof error) != FINGERSMC_OK) {
    board_write("replay: ");
    board_write(error);
    board_write("\n");
    return false;
  }
  const ReplayInput& first = kReplayInputs[0];
  const fingersmc::JointVector<float> theta0(first.theta_rad[0], first.theta_rad[1], first.theta_rad[2]);
  alone.reset(theta0);
  with_tendons.reset(theta0);
  fingersmc_smc_f_reset(&c_controller, first.theta_rad);
  return true;
}

// The cost of the timing itself: two SysTick reads around an empty call
// (the least of 64 tries), reported so the tool can subtract it.
std::uint32_t measureTimerOverhead() {
  std::uint32_t overhead = 0xFFFFFFu;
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
  return overhead;
}

// One recorded sample in both the C++ and the C interface's types, so that
// the three controllers see the same inputs.
struct StepInputs {
  fingersmc::JointState<float> x;
  fingersmc::ReferenceSample<float> r;
  fingersmc_state_f xc;
  fingersmc_reference_f rc;
};

StepInputs loadSample(const ReplayInput& in) {
  StepInputs s;
  for (int i = 0; i < 3; ++i) {
    s.x.theta(i) = s.xc.theta_rad[i] = in.theta_rad[i];
    s.x.omega(i) = s.xc.omega_rad_s[i] = in.omega_rad_s[i];
    s.r.theta(i) = s.rc.theta_rad[i] = in.ref_theta_rad[i];
    s.r.omega(i) = s.rc.omega_rad_s[i] = in.ref_omega_rad_s[i];
    s.r.alpha(i) = s.rc.alpha_rad_s2[i] = in.ref_alpha_rad_s2[i];
  }
  return s;
}

// What one sample's three calls give: the outputs, the SysTick reads
// around each call and the stack each used.
struct StepResults {
  fingersmc::JointVector<float> u_alone, u;
  fingersmc::TendonForces<float> f;
  float u_c[3];
  fingersmc_tendon_forces_f f_c;
  fingersmc_status status_c;
  std::uint32_t c0, c1, t0, t1, t2;
  std::uint32_t used_c, used_cpp;
};

// Runs the three controllers on one sample. Each pair of SysTick reads
// encloses one call; painting and scanning the stack happen outside them
// (no interrupt is enabled). Painting and scanning are in this one
// function, as board_stack_used() requires.
void runStep(const StepInputs& s, StepResults& o) {
  board_stack_paint(kStackPaintBytes);
  o.c0 = board_systick_now();
  o.status_c = fingersmc_smc_f_step_tendons(&c_controller, &s.xc, &s.rc, o.u_c, &o.f_c);
  o.c1 = board_systick_now();
  o.used_c = board_stack_used(kStackPaintBytes);
  board_stack_paint(kStackPaintBytes);
  o.t0 = board_systick_now();
  stepAlone(s.x, s.r, o.u_alone);
  o.t1 = board_systick_now();
  stepTendons(s.x, s.r, o.u, o.f);
  o.t2 = board_systick_now();
  o.used_cpp = board_stack_used(kStackPaintBytes);
}

// The S line of sample k (layout in the header comment).
void writeSampleLine(int k, const StepResults& o) {
  line[used++] = 'S';
  line[used++] = ' ';
  putDec(static_cast<std::uint32_t>(k));
  for (int i = 0; i < 3; ++i) putFloat(o.u_alone(i));
  for (int i = 0; i < 3; ++i) putFloat(o.u(i));
  for (int i = 0; i < 3; ++i) putFloat(o.f.flexor(i));
  for (int i = 0; i < 3; ++i) putFloat(o.f.extensor(i));
  for (int i = 0; i < 3; ++i) putFloat(o.u_c[i]);
  for (int i = 0; i < 3; ++i) putFloat(o.f_c.flexor_N[i]);
  for (int i = 0; i < 3; ++i) putFloat(o.f_c.extensor_N[i]);
  const bool ok = with_tendons.status() == fingersmc::Status::ok &&
                  with_tendons.allocationStatus() == fingersmc::Status::ok && o.status_c == FINGERSMC_OK;
  putHex(ok ? 0u : 1u);
  putHex(with_tendons.fault() || alone.fault() ? 1u : 0u);
  putHex(board_systick_elapsed(o.t0, o.t1));
  putHex(board_systick_elapsed(o.t1, o.t2));
  putHex(board_systick_elapsed(o.c0, o.c1));
  for (int i = 0; i < 4; ++i) putHex(0u);
  endLine();
}

// The E line: the timer overhead and the two stack high-water marks.
void writeEndLine(std::uint32_t overhead, std::uint32_t stack_cpp, std::uint32_t stack_c) {
  line[used++] = 'E';
  putHex(overhead);
  putHex(stack_cpp);
  putHex(stack_c);
  endLine();
}

}  // namespace

int main() {
  if (!initControllers()) return 1;
  std::uint32_t stack_cpp = 0, stack_c = 0;

  board_systick_free_running();
  const std::uint32_t overhead = measureTimerOverhead();

  for (int k = 0; k < kReplaySampleCount; ++k) {
    const StepInputs s = loadSample(kReplayInputs[k]);
    StepResults o;
    runStep(s, o);
    if (o.used_c > stack_c) stack_c = o.used_c;
    if (o.used_cpp > stack_cpp) stack_cpp = o.used_cpp;
    writeSampleLine(k, o);
  }
  writeEndLine(overhead, stack_cpp, stack_c);
  return 0;
}
