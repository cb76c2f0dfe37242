// SPDX-License-Identifier: BSD-3-Clause
// The yardstick of the CVODE plant: the paper scenario's closed loop
// written as a plain CVODE program, with no fingersmc plant around it.
// Adams with fixed-point iteration, CVodeReInit and CVodeSetStopTime at
// every sample (u jumps there) and at every stick/slip event, the same
// tolerances (rtol 1e-8, atol 1e-9), the same right-hand side and root
// functions (src/sim/plant_dynamics.hpp), the same controller (the
// paper's SMC with its defaults) and reference. Root functions are
// installed once, when the fault switches on (before it there are no
// events). BM_closedLoop/cvode of fingersmc_bench_closed_loop is measured
// against it in the same binary (docs/performance.md).
#include <benchmark/benchmark.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <chrono>
#include <cmath>
#include <ctime>
#include <stdexcept>
#include <vector>

#include "bench_plain_cvode.hpp"
#include "fingersmc/io/reference_csv.hpp"
#include "fingersmc/io/reference_fit.hpp"
#include "fingersmc/sliding_mode.hpp"
#include "plant_dynamics.hpp"

namespace fingersmc::bench {
namespace {

using sim::PipPhase;
using sim::detail::PlantDynamics;

void check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string(call) + " failed");
}

int rhsFn(sunrealtype, N_Vector y, N_Vector ydot, void* user) {
  return static_cast<const PlantDynamics*>(user)->rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
}

int rootFn(sunrealtype, N_Vector y, sunrealtype* g, void* user) {
  static_cast<const PlantDynamics*>(user)->roots(N_VGetArrayPointer(y), g);
  return 0;
}

/// CVODE and its state for one run.
struct PlainCvode {
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  SUNNonlinearSolver nls = nullptr;
  long steps = 0;
  long rhs_evals = 0;

  explicit PlainCvode(PlantDynamics& dyn) {
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    y = N_VNew_Serial(sim::detail::kStates, ctx);
    N_VConst(0.0, y);
    mem = CVodeCreate(CV_ADAMS, ctx);
    check(CVodeInit(mem, rhsFn, 0.0, y), "CVodeInit");
    check(CVodeSetUserData(mem, &dyn), "CVodeSetUserData");
    check(CVodeSStolerances(mem, 1e-8, 1e-9), "CVodeSStolerances");
    check(CVodeSetMaxNumSteps(mem, 5000), "CVodeSetMaxNumSteps");
    nls = SUNNonlinSol_FixedPoint(y, 0, ctx);
    check(CVodeSetNonlinearSolver(mem, nls), "CVodeSetNonlinearSolver");
  }
  ~PlainCvode() {
    CVodeFree(&mem);
    SUNNonlinSolFree(nls);
    N_VDestroy(y);
    SUNContext_Free(&ctx);
  }
  PlainCvode(const PlainCvode&) = delete;
  PlainCvode& operator=(const PlainCvode&) = delete;

  double* data() { return N_VGetArrayPointer(y); }

  /// The phase after an event (spec 3: stop, reversal or breakaway).
  void handleRoot(PlantDynamics& dyn) {
    int found[sim::detail::kRoots] = {0, 0};
    check(CVodeGetRootInfo(mem, found), "CVodeGetRootInfo");
    double* d = data();
    d[4] = 0.0;
    if (dyn.phase == PipPhase::sliding) {
      const JointVector<double> th(d[0], d[1], d[2]), om(d[3], 0.0, d[5]);
      const double f = dyn.holdingTorque(th, om, dyn.u);
      if (std::abs(f) <= dyn.fault.mu_Nm) {
        dyn.phase = PipPhase::stuck;
      } else {
        dyn.slide_sign = f > 0.0 ? -1.0 : 1.0;
      }
    } else {
      dyn.phase = PipPhase::sliding;
      dyn.slide_sign = found[0] != 0 ? -1.0 : 1.0;
    }
  }

  /// Integrates from t to t_stop with restarts at the events.
  void segment(PlantDynamics& dyn, double t, double t_stop) {
    while (t < t_stop) {
      check(CVodeReInit(mem, t, y), "CVodeReInit");
      const sim::detail::RootSetup r = dyn.rootSetup();
      if (r.count > 0) {
        int dir[sim::detail::kRoots] = {r.direction[0], r.direction[1]};
        check(CVodeSetRootDirection(mem, dir), "CVodeSetRootDirection");
      }
      check(CVodeSetStopTime(mem, t_stop), "CVodeSetStopTime");
      const int flag = CVode(mem, t_stop, y, &t, CV_NORMAL);
      check(flag, "CVode");
      long n = 0, nf = 0;
      CVodeGetNumSteps(mem, &n);
      CVodeGetNumRhsEvals(mem, &nf);
      steps += n;
      rhs_evals += nf;
      if (flag != CV_ROOT_RETURN) return;
      handleRoot(dyn);
    }
  }
};

/// The phase at a sample boundary or at the fault's onset (spec 3).
void classify(PlantDynamics& dyn, double t, double* d) {
  JointState<double> x;
  x.theta = JointVector<double>(d[0], d[1], d[2]);
  x.omega = JointVector<double>(d[3], d[4], d[5]);
  dyn.classify(t, x, dyn.u, dyn.phase, dyn.slide_sign);
  if (dyn.phase == PipPhase::stuck) d[4] = 0.0;
}

}  // namespace

PlainRun runPlainCvodeLoop(const PolynomialReference<double>& reference, double dt_s, double duration_s) {
  const sim::PlantOptions po;
  PlantDynamics dyn(po);
  PlainCvode cv(dyn);
  SlidingModeController<double>::Options co;
  co.dt_s = dt_s;
  co.model = po.params;
  SlidingModeController<double> ctrl(co);
  double* d = cv.data();
  const JointVector<double> th0 = reference.evaluate(0.0).theta;
  for (int i = 0; i < kJoints; ++i) d[i] = th0(i);
  const long n = static_cast<long>(std::ceil(duration_s / dt_s - 1e-9));
  PlainRun run;
  bool roots_on = false;
  for (long k = 0; k <= n; ++k) {
    const double t = static_cast<double>(k) * dt_s;
    const JointState<double> x{JointVector<double>(d[0], d[1], d[2]), JointVector<double>(d[3], d[4], d[5])};
    run.theta.push_back(x.theta);
    if (k == 0) ctrl.reset(x.theta);
    TendonForces<double> forces;
    dyn.u = ctrl.step(x, reference.evaluate(t), forces);
    if (k == n) break;
    const double t_next = static_cast<double>(k + 1) * dt_s;
    const double t_fault = po.fault.time_s;
    double t0 = t;
    classify(dyn, t0, d);
    if (t < t_fault && t_fault < t_next) {
      cv.segment(dyn, t0, t_fault);
      t0 = t_fault;
      classify(dyn, t0, d);
    }
    if (!roots_on && dyn.faultOnAt(t0)) {
      check(CVodeRootInit(cv.mem, sim::detail::kRoots, rootFn), "CVodeRootInit");
      check(CVodeSetNoInactiveRootWarn(cv.mem), "CVodeSetNoInactiveRootWarn");
      roots_on = true;
    }
    cv.segment(dyn, t0, t_next);
  }
  run.steps = cv.steps;
  run.rhs_evals = cv.rhs_evals;
  return run;
}

}  // namespace fingersmc::bench
