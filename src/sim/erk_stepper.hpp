// SPDX-License-Identifier: BSD-3-Clause
// ARKODE ERKStep with the Dormand-Prince 5(4) table (internal to src/sim/):
// what the adaptive and the fixed-step ERK steppers share. They differ only
// in how each segment's steps are sized (setSteps()).
#pragma once

#include "sundials_stepper.hpp"

namespace fingersmc::sim::detail {

class ErkStepper : public SundialsStepper {
 public:
  ~ErkStepper() override;

  void restart(const SegmentRequest& r) final;
  SegmentEnd advance(double t_stop_s, double& t_reached_s) final;
  double internalTime() final;
  void rootsFound(int (&found)[kRoots]) final;
  SegmentCounters counters() final;
  const char* name() const noexcept final { return "ARKODE ERKStep"; }

 protected:
  ErkStepper(const PlantOptions& o, const PlantDynamics& dynamics);

  /// Sizes the steps of the segment r (after the re-initialization).
  virtual void setSteps(const SegmentRequest& r) = 0;

  void* mem_ = nullptr;

 private:
  char* returnFlagName(int flag) const final;
};

}  // namespace fingersmc::sim::detail
