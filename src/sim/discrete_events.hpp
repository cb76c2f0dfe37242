// SPDX-License-Identifier: BSD-3-Clause
// Event location on the discrete solution of a one-step method (internal
// to src/sim/), shared by fingersmc's own steppers: at the end of every
// step the root functions are compared with their values at its start; a
// crossing in the watched direction is located by a bracketed root solve
// (Illinois) in which each trial point re-takes the step from its start
// with the shorter length. The event time is therefore that of the
// discrete solution itself, to the resolution of double, with no
// interpolant's error added; it costs one step per trial, and events are
// rare.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "plant_dynamics.hpp"

namespace fingersmc::sim::detail {

class DiscreteEvents {
 public:
  /// A new segment with the root functions r.
  void start(const RootSetup& r) noexcept {
    roots_ = r;
    found_[0] = found_[1] = 0;
  }

  bool watching() const noexcept { return roots_.count > 0; }

  /// Whether g crossed zero in the watched direction between a and b (a
  /// root function that starts at exactly zero, as th2' right after a
  /// stop, has not crossed yet).
  bool crossed(int i, double a, double b) const noexcept {
    const int dir = roots_.direction[i];
    const bool falling = a > 0.0 && b <= 0.0;
    const bool rising = a < 0.0 && b >= 0.0;
    return (dir <= 0 && falling) || (dir >= 0 && rising);
  }

  bool anyCrossing(const double* g0, const double* g1) const noexcept {
    for (int i = 0; i < roots_.count; ++i)
      if (crossed(i, g0[i], g1[i])) return true;
    return false;
  }

  /// After a step that ended in y_end: whether a watched function of `dyn`
  /// crossed in it (g_end: their values there, for locate()); otherwise
  /// g_start moves on to the step's end.
  bool crossedInStep(const PlantDynamics& dyn, const double* y_end, double* g_start, double* g_end) const {
    if (!watching()) return false;
    dyn.roots(y_end, g_end);
    if (anyCrossing(g_start, g_end)) return true;
    std::copy(g_end, g_end + kRoots, g_start);
    return false;
  }

  /// The event in a step of length h that ends at t_end and crossed (g0,
  /// g1: the root functions of `dyn` at its ends). step_to(s) re-takes the
  /// step from the same start with length s and returns the state it
  /// reached (nullptr: a right-hand side failed). Returns the event's
  /// offset s in (0, h], the stepper's state left by the last step_to at
  /// it, or NaN if a trial failed; found() then says which functions
  /// crossed.
  template <class StepTo>
  double locate(const PlantDynamics& dyn, double h, double t_end, const double* g0, const double* g1,
                StepTo&& step_to) {
    auto root_after = [&](int i, double s) {
      const double* y = step_to(s);
      if (y == nullptr) return std::numeric_limits<double>::quiet_NaN();
      double g[kRoots];
      dyn.roots(y, g);
      return g[i];
    };
    const double s_event = earliest(h, t_end, g0, g1, root_after);
    const double* y = std::isnan(s_event) ? nullptr : step_to(s_event);
    if (y == nullptr) return std::numeric_limits<double>::quiet_NaN();
    double g[kRoots] = {0.0, 0.0};
    dyn.roots(y, g);
    for (int i = 0; i < kRoots; ++i) found_[i] = i < roots_.count && crossed(i, g0[i], g[i]) ? 1 : 0;
    return s_event;
  }

  void found(int (&out)[kRoots]) const noexcept { std::copy(found_, found_ + kRoots, out); }

 private:
  /// The earliest crossing in (0, h]: Illinois on each crossing function,
  /// bracket [lo, hi] with g(lo) on the start's side; returns hi (just past
  /// the event, on the crossed side, as CVODE and ARKODE do), or NaN if a
  /// trial step failed (root_after(i, s): function i after length s).
  template <class RootAfter>
  double earliest(double h, double t_end, const double* g0, const double* g1, RootAfter&& root_after) const {
    const double tol = 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t_end));
    double s_event = h;
    for (int i = 0; i < roots_.count; ++i) {
      if (!crossed(i, g0[i], g1[i])) continue;
      double lo = 0.0, g_lo = g0[i], hi = h, g_hi = g1[i];
      int side = 0;
      for (int it = 0; it < kMaxRootIterations && hi - lo > tol; ++it) {
        double s = hi - g_hi * (hi - lo) / (g_hi - g_lo);
        if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
        const double g = root_after(i, s);
        if (std::isnan(g)) return std::numeric_limits<double>::quiet_NaN();
        if (crossed(i, g0[i], g)) {
          hi = s;
          g_hi = g;
          if (side == 1) g_lo *= 0.5;  // Illinois: the stale end's value halved
          side = 1;
        } else {
          lo = s;
          g_lo = g;
          if (side == -1) g_hi *= 0.5;
          side = -1;
        }
      }
      s_event = std::min(s_event, hi);
    }
    return s_event;
  }

  static constexpr int kMaxRootIterations =
      200;  // Illinois needs far fewer; a guard against a stalled bracket
  RootSetup roots_{};
  int found_[kRoots] = {0, 0};
};

}  // namespace fingersmc::sim::detail
