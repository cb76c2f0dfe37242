// SPDX-License-Identifier: BSD-3-Clause
// The sines and cosines of an integrator's stage states (internal to
// src/sim/), for the own loops' right-hand sides. The stages of a step,
// and the steps of a sample, stay close to where the step or segment
// started, so each stage's Trig comes from an exact Trig of a nearby base
// configuration by the addition theorems (trigNear(), as accurate as the
// kernel to half an eps, at a part of its cost; the kernel was half of a
// right-hand side's instructions). The base is always the kernel's own Trig of a configuration
// the integrator visited, never one built from another, so the error does
// not accumulate from step to step.
#pragma once

#include "fingersmc/trig.hpp"

namespace fingersmc::sim::detail {

class StageTrig {
 public:
  /// Forget the base (a reset of the plant).
  void clear() noexcept { valid_ = false; }

  /// The kernel's Trig of y's angles, which becomes the base.
  const Trig<double>& rebase(const double* y) noexcept {
    theta_ = JointVector<double>(y[0], y[1], y[2]);
    trig_ = Trig<double>(theta_);
    valid_ = true;
    return trig_;
  }

  /// Rebase on y unless the base is within half of kTrigNearBound of it in
  /// every joint, so that the stages that follow stay within the bound.
  void rebaseIfFar(const double* y) noexcept {
    const JointVector<double> theta(y[0], y[1], y[2]);
    if (!valid_ || !((theta - theta_).cwiseAbs().maxCoeff() <= 0.5 * kTrigNearBound)) rebase(y);
  }

  /// The Trig of y's angles (the kernel's where they are far from the base).
  Trig<double> at(const double* y) const noexcept {
    return trigNear(trig_, theta_, JointVector<double>(y[0], y[1], y[2]));
  }

 private:
  JointVector<double> theta_ = JointVector<double>::Zero();
  Trig<double> trig_{JointVector<double>::Zero()};
  bool valid_ = false;
};

}  // namespace fingersmc::sim::detail
