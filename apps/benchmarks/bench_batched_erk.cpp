// SPDX-License-Identifier: BSD-3-Clause
// Amortizing SUNDIALS' per-step cost over many runs: R runs of the closed
// loop share one ARKODE ERKStep instance, whose state is one serial
// N_Vector of R x 6 entries, so each step's calls into ARKODE and each
// vector operation serve R runs. Fixed steps (no error control to share),
// Dormand-Prince from SUNDIALS' table, the plant's right-hand side
// (src/sim/plant_dynamics.hpp) for each run, the paper's SMC per run. No
// fault: a stick/slip event in one run would stop every run of the batch
// at its time. fingersmc_bench_closed_loop sets it against the plant's own
// fixed-step loop on the same scenario (docs/performance.md).
#include "bench_batched_erk.hpp"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "fingersmc/sliding_mode.hpp"
#include "plant_dynamics.hpp"

namespace fingersmc::bench {
namespace {

using sim::detail::kStates;
using sim::detail::PlantDynamics;

void check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string(call) + " failed");
}

/// Every run's plant (the same equations, each with its own input) on its
/// six entries of the batch's state.
using Batch = std::vector<PlantDynamics>;

int rhsFn(sunrealtype, N_Vector y, N_Vector ydot, void* user) {
  const Batch& plants = *static_cast<const Batch*>(user);
  const double* x = N_VGetArrayPointer(y);
  double* dx = N_VGetArrayPointer(ydot);
  int flag = 0;
  for (std::size_t r = 0; r < plants.size(); ++r) flag |= plants[r].rhs(x + kStates * r, dx + kStates * r);
  return flag;
}

/// ERKStep over the batch's state.
struct BatchedErk {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;

  BatchedErk(Batch& batch, int runs, double h) {
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    y = N_VNew_Serial(static_cast<sunindextype>(kStates) * runs, ctx);
    N_VConst(0.0, y);
    mem = ERKStepCreate(rhsFn, 0.0, y, ctx);
    if (mem == nullptr) throw std::runtime_error("ERKStepCreate failed");
    check(ERKStepSetUserData(mem, &batch), "ERKStepSetUserData");
    check(ERKStepSetTableNum(mem, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
    check(ERKStepSetFixedStep(mem, h), "ERKStepSetFixedStep");
    check(ERKStepSetMaxNumSteps(mem, 100000), "ERKStepSetMaxNumSteps");
  }
  ~BatchedErk() {
    ERKStepFree(&mem);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
  }
  BatchedErk(const BatchedErk&) = delete;
  BatchedErk& operator=(const BatchedErk&) = delete;

  double* data() { return N_VGetArrayPointer(y); }

  /// One sample interval; the inputs jumped at t, so ARKODE restarts there
  /// (its first-same-as-last stage would carry the old input).
  void segment(double t, double t_stop) {
    check(ERKStepReset(mem, t, y), "ERKStepReset");
    check(ERKStepSetStopTime(mem, t_stop), "ERKStepSetStopTime");
    double t_reached = t;
    check(ERKStepEvolve(mem, t_stop, y, &t_reached, ARK_NORMAL), "ERKStepEvolve");
  }
};

JointState<double> stateOf(const double* d) {
  return JointState<double>{JointVector<double>(d[0], d[1], d[2]), JointVector<double>(d[3], d[4], d[5])};
}

}  // namespace

BatchedRun runBatchedErkLoop(const PolynomialReference<double>& reference, double dt_s, double duration_s,
                             int runs, int steps_per_sample) {
  sim::PlantOptions po;
  po.fault.enabled = false;
  Batch plants(static_cast<std::size_t>(runs), PlantDynamics(po));
  BatchedErk erk(plants, runs, dt_s / steps_per_sample);
  SlidingModeController<double>::Options co;
  co.dt_s = dt_s;
  co.model = po.params;
  std::vector<SlidingModeController<double>> controllers(static_cast<std::size_t>(runs),
                                                         SlidingModeController<double>(co));
  double* d = erk.data();
  const JointVector<double> th0 = reference.evaluate(0.0).theta;
  for (int r = 0; r < runs; ++r) {
    for (int i = 0; i < kJoints; ++i) d[kStates * r + i] = th0(i);
    controllers[r].reset(th0);
  }
  const long n = static_cast<long>(std::ceil(duration_s / dt_s - 1e-9));
  BatchedRun run;
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt_s;
    const ReferenceSample<double> ref = reference.evaluate(t);
    for (int r = 0; r < runs; ++r) {
      TendonForces<double> forces;
      plants[r].u = controllers[r].step(stateOf(d + kStates * r), ref, forces);
    }
    run.theta_first.push_back(stateOf(d).theta);
    run.theta_last.push_back(stateOf(d + kStates * (runs - 1)).theta);
    if (k == n) break;
    erk.segment(t, static_cast<double>(k + 1) * dt_s);
  }
  check(ERKStepGetNumSteps(erk.mem, &run.steps), "ERKStepGetNumSteps");
  check(ERKStepGetNumRhsEvals(erk.mem, &run.rhs_evals), "ERKStepGetNumRhsEvals");
  return run;
}

}  // namespace fingersmc::bench
