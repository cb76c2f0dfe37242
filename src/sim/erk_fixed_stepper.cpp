// SPDX-License-Identifier: BSD-3-Clause
// The fixed-step ERK stepper: PlantOptions::erk_fixed_steps_per_sample
// equal Dormand-Prince steps per sample interval, no error control.
#include <arkode/arkode_erkstep.h>

#include <algorithm>
#include <cmath>

#include "erk_stepper.hpp"

namespace fingersmc::sim::detail {
namespace {

class FixedErkStepper final : public ErkStepper {
 public:
  FixedErkStepper(const PlantOptions& o, const PlantDynamics& dynamics)
      : ErkStepper(o, dynamics), steps_per_sample_(o.erk_fixed_steps_per_sample) {}

 private:
  /// Equal steps that end exactly at t_stop, none longer than dt / N: a
  /// segment cut short by an event or t_fault gets ceil(N * length / dt)
  /// of them (the 1e-12 keeps a whole sample at N steps despite rounding).
  void setSteps(const SegmentRequest& r) override {
    const double length = r.t_stop_s - r.t0_s;
    const double h_max = r.dt_sample_s / steps_per_sample_;
    const double n_steps = std::max(1.0, std::ceil(length / h_max * (1.0 - 1e-12)));
    checkCall(ERKStepSetFixedStep(mem_, length / n_steps), "ERKStepSetFixedStep");
  }

  int steps_per_sample_;
};

}  // namespace

std::unique_ptr<Stepper> makeFixedErkStepper(const PlantOptions& o, const PlantDynamics& dynamics) {
  return std::make_unique<FixedErkStepper>(o, dynamics);
}

}  // namespace fingersmc::sim::detail
