// SPDX-License-Identifier: BSD-3-Clause
// The SUNDIALS side of a stepper (internal to src/sim/; CVODE's since the
// ERK steppers are fingersmc's own): the context, the serial state vector,
// the callbacks that hand PlantDynamics to the integrator, and its error
// texts.
#pragma once

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <string>

#include "stepper.hpp"

namespace fingersmc::sim::detail {

class SundialsStepper : public Stepper {
 public:
  ~SundialsStepper() override;

  double* state() noexcept final { return N_VGetArrayPointer(y_); }
  void clear() noexcept final;
  std::string flagName() const final;
  const std::string& lastError() const noexcept final { return last_error_; }
  const std::string& lastWarning() const noexcept final { return last_warning_; }

  /// The callbacks of the SUNDIALS integrator (CVODE's signatures); user data is
  /// the SundialsStepper.
  static int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user);
  static int roots(sunrealtype t, N_Vector y, sunrealtype* g, void* user);
  static void errorHandler(int error_code, const char* module, const char* function, char* msg, void* user);

 protected:
  /// Creates the context and a zeroed state vector of dynamics.n entries.
  explicit SundialsStepper(const PlantDynamics& dynamics);

  /// The integrator's name of a return flag (SUNDIALS mallocs it).
  virtual char* returnFlagName(int flag) const = 0;

  const PlantDynamics& dynamics_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  int roots_installed_ = 0;  // root functions the integrator currently has
  int last_flag_ = 0;        // flag of the last advance()

 private:
  std::string last_error_;    // SUNDIALS' text of the last error
  std::string last_warning_;  // and of the last warning
};

}  // namespace fingersmc::sim::detail
