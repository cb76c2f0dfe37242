// SPDX-License-Identifier: BSD-3-Clause
// The ERKStep stepper: ARKODE's explicit Runge-Kutta with the
// Dormand-Prince 5(4) table, and its adaptive mode (error-controlled steps
// with rtol and atol).
#include "erk_stepper.hpp"

#include <arkode/arkode_erkstep.h>

#include <algorithm>
#include <limits>

namespace fingersmc::sim::detail {

ErkStepper::ErkStepper(const PlantOptions& o, const PlantDynamics& dynamics) : SundialsStepper(dynamics) {
  mem_ = ERKStepCreate(&SundialsStepper::rhs, 0.0, y_, ctx_);
  if (mem_ == nullptr) throw StepperCallError{"ERKStepCreate", -1};
  SundialsStepper* self = this;
  checkCall(ERKStepSetUserData(mem_, self), "ERKStepSetUserData");
  checkCall(ERKStepSetErrHandlerFn(mem_, &SundialsStepper::errorHandler, self), "ERKStepSetErrHandlerFn");
  // Dormand-Prince 5(4): in Debian's 6.4.1 the Verner and Fehlberg tables
  // of ERKStep were far less accurate than the same tables stepped by hand
  // (a defect of that release's ERKStep, not of the tables); Dormand-Prince
  // is not affected.
  checkCall(ERKStepSetTableNum(mem_, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
  checkCall(ERKStepSStolerances(mem_, o.rtol, o.atol), "ERKStepSStolerances");
  checkCall(ERKStepSetMaxNumSteps(mem_, o.max_steps_per_sample), "ERKStepSetMaxNumSteps");
}

ErkStepper::~ErkStepper() {
  if (mem_ != nullptr) ERKStepFree(&mem_);
}

void ErkStepper::restart(const SegmentRequest& r) {
  checkCall(ERKStepReInit(mem_, &SundialsStepper::rhs, r.t0_s, y_), "ERKStepReInit");
  const int nroots = r.roots.count;
  if (nroots != roots_installed_) {
    checkCall(ERKStepRootInit(mem_, nroots, nroots > 0 ? &SundialsStepper::roots : nullptr),
              "ERKStepRootInit");
    // A root function that is zero at the restart (th2' = 0 after a stop)
    // is expected: no warning.
    if (nroots > 0) checkCall(ERKStepSetNoInactiveRootWarn(mem_), "ERKStepSetNoInactiveRootWarn");
    roots_installed_ = nroots;
  }
  if (nroots > 0) {
    int dir[kRoots] = {r.roots.direction[0], r.roots.direction[1]};
    checkCall(ERKStepSetRootDirection(mem_, dir), "ERKStepSetRootDirection");
  }
  setSteps(r);
  checkCall(ERKStepSetStopTime(mem_, r.t_stop_s), "ERKStepSetStopTime");
}

SegmentEnd ErkStepper::advance(double t_stop_s, double& t_reached_s) {
  last_flag_ = ERKStepEvolve(mem_, t_stop_s, y_, &t_reached_s, ARK_NORMAL);
  if (last_flag_ == ARK_ROOT_RETURN) return SegmentEnd::root;
  if (last_flag_ == ARK_SUCCESS || last_flag_ == ARK_TSTOP_RETURN) return SegmentEnd::reached;
  return SegmentEnd::failed;
}

double ErkStepper::internalTime() {
  double t = std::numeric_limits<double>::quiet_NaN();
  ERKStepGetCurrentTime(mem_, &t);
  return t;
}

void ErkStepper::rootsFound(int (&found)[kRoots]) {
  checkCall(ERKStepGetRootInfo(mem_, found), "ERKStepGetRootInfo");
}

SegmentCounters ErkStepper::counters() {
  SegmentCounters c;
  ERKStepGetNumSteps(mem_, &c.steps);
  ERKStepGetNumRhsEvals(mem_, &c.rhs_evals);
  ERKStepGetNumErrTestFails(mem_, &c.error_test_failures);
  ERKStepGetCurrentStep(mem_, &c.last_step_s);
  return c;
}

char* ErkStepper::returnFlagName(int flag) const { return ERKStepGetReturnFlagName(flag); }

namespace {

/// Error-controlled steps; each segment may start with the previous
/// segment's last step (PlantOptions::erk_step_hint) instead of ARKODE's
/// estimate.
class AdaptiveErkStepper final : public ErkStepper {
 public:
  AdaptiveErkStepper(const PlantOptions& o, const PlantDynamics& dynamics)
      : ErkStepper(o, dynamics), step_hint_(o.erk_step_hint) {}

 private:
  void setSteps(const SegmentRequest& r) override {
    const bool warm = step_hint_ && r.previous_step_s > 0.0;
    checkCall(ERKStepSetInitStep(mem_, warm ? std::min(r.previous_step_s, r.t_stop_s - r.t0_s) : 0.0),
              "ERKStepSetInitStep");
  }

  bool step_hint_;
};

}  // namespace

std::unique_ptr<Stepper> makeAdaptiveErkStepper(const PlantOptions& o, const PlantDynamics& dynamics) {
  return std::make_unique<AdaptiveErkStepper>(o, dynamics);
}

}  // namespace fingersmc::sim::detail
