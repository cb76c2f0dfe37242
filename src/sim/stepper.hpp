// SPDX-License-Identifier: BSD-3-Clause
// The interface between the plant and its integrators (internal to
// src/sim/, host only). The plant decides where segments start and end
// (samples, t_fault, stick/slip events) and what happens at an event; a
// stepper only integrates PlantDynamics over one segment at a time. Each
// Integrator (and each of its modes) is one implementation, chosen by
// makeStepper() alone, so that adding an integrator touches no other
// code of the plant.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "fingersmc/sim/plant.hpp"
#include "plant_dynamics.hpp"

namespace fingersmc::sim::detail {

/// A setup or query call of an integrator library returned an error. The
/// plant turns it into a SimulationError carrying its own time and state.
struct StepperCallError {
  const char* call;  ///< the failed call, e.g. "CVodeReInit"
  int flag;          ///< its return flag
};

/// Throws StepperCallError{call, flag} when flag < 0.
void checkCall(int flag, const char* call);

/// Where one segment is to go.
struct SegmentRequest {
  double t0_s = 0.0;         ///< start time; the state is the stepper's state() array
  double t_stop_s = 0.0;     ///< the stepper stops exactly here (or at an earlier root)
  double dt_sample_s = 0.0;  ///< length of the whole sample interval the segment belongs to
  RootSetup roots{};         ///< the events to locate in this segment
  /// The step the previous segment ended with, 0 when there is none (after
  /// a reset): a stepper may start with it instead of its own estimate.
  double previous_step_s = 0.0;
};

/// How an advance() ended.
enum class SegmentEnd : std::uint8_t {
  reached,  ///< at t_stop (the stepper reports reaching it; see internalTime())
  root,     ///< at an event before t_stop; rootsFound() says which
  failed,   ///< the integrator gave up; flagName() names why
};

/// Counters of the current segment (since the last restart()).
struct SegmentCounters {
  long steps = 0;
  long rhs_evals = 0;
  long error_test_failures = 0;
  long nonlinear_failures = 0;
  long jacobian_evals = 0;
  double last_step_s = 0.0;          ///< size of the last step taken (0 or non-finite if none)
  bool adaptive_after_fast = false;  ///< ETD: this segment was the adaptive loop's
};

class Stepper {
 public:
  virtual ~Stepper() = default;
  Stepper() = default;
  Stepper(const Stepper&) = delete;
  Stepper& operator=(const Stepper&) = delete;

  /// The state array the stepper integrates in place (PlantDynamics::n
  /// entries). The plant writes the joint state before restart() and reads
  /// it after advance(); the energy entries carry over from segment to segment.
  virtual double* state() noexcept = 0;
  /// Zeroes the state array and forgets the integrator's messages (a reset of the plant).
  virtual void clear() noexcept = 0;
  /// Re-initializes the integrator at (r.t0_s, state()) for a segment to
  /// r.t_stop_s with the root functions r.roots.
  virtual void restart(const SegmentRequest& r) = 0;
  /// Integrates to t_stop (or to the first root); t_reached_s is the time
  /// the state array now holds (the integrator's reported time).
  virtual SegmentEnd advance(double t_stop_s, double& t_reached_s) = 0;
  /// The integrator's own time after advance() returned `reached`: a check
  /// that it really got there.
  virtual double internalTime() = 0;
  /// Which root functions crossed (found[i] != 0), after a `root` end.
  virtual void rootsFound(int (&found)[kRoots]) = 0;
  virtual SegmentCounters counters() = 0;

  /// The integrator's name in messages, e.g. "CVODE".
  virtual const char* name() const noexcept = 0;
  /// The name of the flag of the last `failed` end, e.g. "CV_TOO_MUCH_WORK".
  virtual std::string flagName() const = 0;
  /// The integrator's own text of its last error and warning ("" if none).
  virtual const std::string& lastError() const noexcept = 0;
  virtual const std::string& lastWarning() const noexcept = 0;
};

/// The number of equal steps that split a segment of `length` with none
/// longer than h_max: at least one, and the 1e-12 keeps a whole sample at
/// dt / h_max steps despite rounding (a segment cut short by an event or
/// t_fault gets proportionally fewer). The fixed-step loops end the last
/// one exactly on t_stop.
inline long equalSteps(double length, double h_max) noexcept {
  return static_cast<long>(std::max(1.0, std::ceil(length / h_max * (1.0 - 1e-12))));
}

/// The stepper for o.integrator (and its mode: o.cvode_method, fixed or
/// adaptive ERK steps). The one place where the integrator is chosen.
/// `dynamics` must outlive the stepper.
std::unique_ptr<Stepper> makeStepper(const PlantOptions& o, const PlantDynamics& dynamics);

/// The implementations, one per file (cvode_stepper.cpp, erk_own_stepper.cpp:
/// fingersmc's own Dormand-Prince loop, fixed-step or adaptive;
/// etd_stepper.cpp: the exponential ETDRK4 loop); only
/// makeStepper() calls them.
std::unique_ptr<Stepper> makeCvodeStepper(const PlantOptions& o, const PlantDynamics& dynamics);
std::unique_ptr<Stepper> makeOwnErkStepper(const PlantOptions& o, const PlantDynamics& dynamics);
std::unique_ptr<Stepper> makeEtdStepper(const PlantOptions& o, const PlantDynamics& dynamics);

}  // namespace fingersmc::sim::detail
