// SPDX-License-Identifier: BSD-3-Clause
// The adaptive ERK stepper (Integrator::erk with
// PlantOptions::erk_fixed_steps_per_sample = 0): ARKODE ERKStep with the
// Dormand-Prince 5(4) table, error-controlled steps with rtol and atol.
// Each segment may start with the previous segment's last step
// (PlantOptions::erk_step_hint) instead of ARKODE's estimate.
#include <arkode/arkode_erkstep.h>

#include <algorithm>
#include <limits>

#include "sundials_stepper.hpp"

namespace fingersmc::sim::detail {
namespace {

class AdaptiveErkStepper final : public SundialsStepper {
 public:
  AdaptiveErkStepper(const PlantOptions& o, const PlantDynamics& dynamics)
      : SundialsStepper(dynamics), step_hint_(o.erk_step_hint) {
    mem_ = ERKStepCreate(&SundialsStepper::rhs, 0.0, y_, ctx_);
    if (mem_ == nullptr) throw StepperCallError{"ERKStepCreate", -1};
    SundialsStepper* self = this;
    checkCall(ERKStepSetUserData(mem_, self), "ERKStepSetUserData");
    checkCall(ERKStepSetErrHandlerFn(mem_, &SundialsStepper::errorHandler, self), "ERKStepSetErrHandlerFn");
    // Dormand-Prince 5(4): in Debian's 6.4.1 the Verner and Fehlberg tables
    // of ERKStep were far less accurate than the same tables stepped by
    // hand (a defect of that release's ERKStep, not of the tables);
    // Dormand-Prince is not affected.
    checkCall(ERKStepSetTableNum(mem_, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
    checkCall(ERKStepSStolerances(mem_, o.rtol, o.atol), "ERKStepSStolerances");
    checkCall(ERKStepSetMaxNumSteps(mem_, o.max_steps_per_sample), "ERKStepSetMaxNumSteps");
  }

  ~AdaptiveErkStepper() override {
    if (mem_ != nullptr) ERKStepFree(&mem_);
  }

  void restart(const SegmentRequest& r) override {
    checkCall(ERKStepReInit(mem_, &SundialsStepper::rhs, r.t0_s, y_), "ERKStepReInit");
    const int nroots = r.roots.count;
    if (nroots != roots_installed_) {
      checkCall(ERKStepRootInit(mem_, nroots, nroots > 0 ? &SundialsStepper::roots : nullptr),
                "ERKStepRootInit");
      // A root function that is zero at the restart (th2' = 0 after a
      // stop) is expected: no warning.
      if (nroots > 0) checkCall(ERKStepSetNoInactiveRootWarn(mem_), "ERKStepSetNoInactiveRootWarn");
      roots_installed_ = nroots;
    }
    if (nroots > 0) {
      int dir[kRoots] = {r.roots.direction[0], r.roots.direction[1]};
      checkCall(ERKStepSetRootDirection(mem_, dir), "ERKStepSetRootDirection");
    }
    const bool warm = step_hint_ && r.previous_step_s > 0.0;
    checkCall(ERKStepSetInitStep(mem_, warm ? std::min(r.previous_step_s, r.t_stop_s - r.t0_s) : 0.0),
              "ERKStepSetInitStep");
    checkCall(ERKStepSetStopTime(mem_, r.t_stop_s), "ERKStepSetStopTime");
  }

  SegmentEnd advance(double t_stop_s, double& t_reached_s) override {
    last_flag_ = ERKStepEvolve(mem_, t_stop_s, y_, &t_reached_s, ARK_NORMAL);
    if (last_flag_ == ARK_ROOT_RETURN) return SegmentEnd::root;
    if (last_flag_ == ARK_SUCCESS || last_flag_ == ARK_TSTOP_RETURN) return SegmentEnd::reached;
    return SegmentEnd::failed;
  }

  double internalTime() override {
    double t = std::numeric_limits<double>::quiet_NaN();
    ERKStepGetCurrentTime(mem_, &t);
    return t;
  }

  void rootsFound(int (&found)[kRoots]) override {
    checkCall(ERKStepGetRootInfo(mem_, found), "ERKStepGetRootInfo");
  }

  SegmentCounters counters() override {
    SegmentCounters c;
    ERKStepGetNumSteps(mem_, &c.steps);
    ERKStepGetNumRhsEvals(mem_, &c.rhs_evals);
    ERKStepGetNumErrTestFails(mem_, &c.error_test_failures);
    ERKStepGetCurrentStep(mem_, &c.last_step_s);
    return c;
  }

  const char* name() const noexcept override { return "ARKODE ERKStep"; }

 private:
  char* returnFlagName(int flag) const override { return ERKStepGetReturnFlagName(flag); }

  bool step_hint_;  // PlantOptions::erk_step_hint
  void* mem_ = nullptr;
};

}  // namespace

std::unique_ptr<Stepper> makeAdaptiveErkStepper(const PlantOptions& o, const PlantDynamics& dynamics) {
  return std::make_unique<AdaptiveErkStepper>(o, dynamics);
}

}  // namespace fingersmc::sim::detail
