// SPDX-License-Identifier: BSD-3-Clause
// When a closed-loop run has left physics: a joint angle beyond what a
// finger can reach, or a controller that has rejected its measurements for
// too long. Such a run stops with a DivergenceError naming the sample, the
// time, the joint and the value, instead of integrating a spinning finger
// to the end and passing for a result. Host only.
#pragma once

#include <string>

#include "fingersmc/constants.hpp"
#include "fingersmc/sim/plant.hpp"
#include "fingersmc/sim/simulation_error.hpp"

namespace fingersmc::sim {

/// The bounds a run must stay within.
struct DivergenceOptions {
  /// Largest |theta_i| of the true plant state [rad]. Default 2 pi: a
  /// finger joint never turns a whole revolution (its range is under
  /// pi/2), so beyond it the loop has lost control. +infinity disables.
  double max_abs_angle_rad = Constants<double>::two_pi;
  /// Largest number of consecutive samples at which the controller may
  /// reject the measurement (its fault flag; it holds its last output
  /// meanwhile). Default 100 (0.1 s at 1 kHz: far longer than a sensor
  /// glitch, short enough that a dead sensor is reported). 0 disables.
  long max_consecutive_faults = 100;

  /// Reports "max_abs_angle_rad" (must be positive, NaN refused) and
  /// "max_consecutive_faults" (must not be negative).
  static ValidationReport validate(const DivergenceOptions& o);
};

/// What made a run stop.
enum class DivergenceKind : std::uint8_t {
  angle,     ///< a joint angle beyond max_abs_angle_rad
  faulting,  ///< max_consecutive_faults rejected measurements in a row
};

/// A run that diverged (see DivergenceOptions). flagName() is "DIVERGED".
/// The rows up to and including `sample` were handed to the sink.
class DivergenceError : public SimulationError {
 public:
  DivergenceError(DivergenceKind kind, long sample, double time_s, int joint, double value,
                  const JointState<double>& state, const std::string& message)
      : SimulationError(message, "DIVERGED", time_s, state),
        kind_(kind),
        sample_(sample),
        joint_(joint),
        value_(value) {}

  DivergenceKind kind() const noexcept { return kind_; }
  /// The sample index k at which the run stopped (its row was the last one).
  long sample() const noexcept { return sample_; }
  /// The joint, 0 MCP, 1 PIP, 2 DIP (-1 when the cause is not one joint).
  int joint() const noexcept { return joint_; }
  /// The angle [rad] (angle) or the count of rejected samples (faulting).
  double value() const noexcept { return value_; }

  /// The run's counters up to the stop (as ScenarioResult's), so that a
  /// diverged run still says how often it clipped or faulted.
  struct Counters {
    SolverStats stats{};
    std::uint32_t controller_faults = 0;
    std::uint32_t clipped_samples = 0;
  };
  const Counters& counters() const noexcept { return counters_; }
  void setCounters(const Counters& c) noexcept { counters_ = c; }

 private:
  DivergenceKind kind_;
  long sample_;
  int joint_;
  double value_;
  Counters counters_{};
};

}  // namespace fingersmc::sim
