// SPDX-License-Identifier: BSD-3-Clause
// The SUNDIALS steppers' common part: context, state vector, callbacks.
#include "sundials_stepper.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "small_vector_ops.hpp"

namespace fingersmc::sim::detail {

SundialsStepper::SundialsStepper(const PlantDynamics& dynamics) : dynamics_(dynamics) {
  if (SUNContext_Create(nullptr, &ctx_) != 0)
    throw std::runtime_error("fingersmc::sim::Plant: SUNContext_Create failed");
  y_ = N_VNew_Serial(dynamics.n, ctx_);
  if (y_ == nullptr) {
    SUNContext_Free(&ctx_);
    throw StepperCallError{"N_VNew_Serial", -1};
  }
  // Fused vector operations: a Runge-Kutta stage combination becomes one
  // loop instead of a chain of N_VLinearSum calls. With six states the
  // per-call overhead of SUNDIALS' vector kernels, not the arithmetic, is
  // the plant's cost (docs/performance.md), so the hottest kernels are
  // replaced by plain loops as well (useSmallVectorOps); the integrators'
  // clones of y inherit both settings.
  const int flag = N_VEnableFusedOps_Serial(y_, SUNTRUE);
  if (flag < 0) {
    N_VDestroy(y_);
    SUNContext_Free(&ctx_);
    throw StepperCallError{"N_VEnableFusedOps_Serial", flag};
  }
  useSmallVectorOps(y_);
  N_VConst(0.0, y_);
}

SundialsStepper::~SundialsStepper() {
  if (y_ != nullptr) N_VDestroy(y_);
  if (ctx_ != nullptr) SUNContext_Free(&ctx_);
}

void SundialsStepper::clear() noexcept {
  N_VConst(0.0, y_);
  last_error_.clear();
  last_warning_.clear();
}

std::string SundialsStepper::flagName() const {
  char* name = returnFlagName(last_flag_);
  std::string s = name != nullptr ? name : "UNKNOWN";
  std::free(name);
  return s;
}

int SundialsStepper::rhs(sunrealtype /*t*/, N_Vector y, N_Vector ydot, void* user) {
  const SundialsStepper& self = *static_cast<const SundialsStepper*>(user);
  return self.dynamics_.rhs(N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
}

int SundialsStepper::roots(sunrealtype /*t*/, N_Vector y, sunrealtype* g, void* user) {
  const SundialsStepper& self = *static_cast<const SundialsStepper*>(user);
  self.dynamics_.roots(N_VGetArrayPointer(y), g);
  return 0;
}

void SundialsStepper::errorHandler(int error_code, const char* module, const char* function, char* msg,
                                   void* user) {
  SundialsStepper& self = *static_cast<SundialsStepper*>(user);
  if (error_code >= 0) {  // a warning: kept for the message of a later failure
    self.last_warning_ =
        std::string(function != nullptr ? function : "") + ": " + (msg != nullptr ? msg : "");
    return;
  }
  self.last_error_ = std::string(module != nullptr ? module : "") +
                     "::" + (function != nullptr ? function : "") + ": " + (msg != nullptr ? msg : "");
}

}  // namespace fingersmc::sim::detail
