// SPDX-License-Identifier: BSD-3-Clause
// The C interface (include/fingersmc/c/fingersmc.h) over the C++ core: it
// converts the plain C structs to the core's types, places the controller
// in the caller's storage and writes validation messages into the caller's
// buffer. No heap, no exceptions, no stdio: it cross-compiles for firmware.
#include "fingersmc/c/fingersmc.h"

#include <cmath>
#include <cstring>
#include <new>
#include <type_traits>

#include "fingersmc/sliding_mode.hpp"
#include "message_writer.hpp"

namespace {

using fingersmc::FilterDiscretization;
using fingersmc::FilterStart;
using fingersmc::JointState;
using fingersmc::JointVector;
using fingersmc::kJoints;
using fingersmc::Params;
using fingersmc::ReferenceSample;
using fingersmc::SlidingModeController;
using fingersmc::Status;
using fingersmc::TendonForces;
using fingersmc::ValidationReport;
using fingersmc::c_api::MessageWriter;

/// A controller placed in a caller's fingersmc_smc_f / _d, with the forces
/// of its last allocation. The magic word tells a built instance from
/// zeroed or foreign storage (a static that was never initialized).
template <class Scalar>
struct Instance {
  static constexpr std::uint32_t kMagic = 0x464d5343u;  // "FMSC"
  explicit Instance(const typename SlidingModeController<Scalar>::Options& o) noexcept : controller(o) {}
  std::uint32_t magic = kMagic;
  SlidingModeController<Scalar> controller;
  TendonForces<Scalar> forces{};
};

// The storage constants of the header hold on every target (the header
// documents them as fixed; a change of the controller's size must change
// them, and this is what says so).
static_assert(sizeof(Instance<float>) <= FINGERSMC_SMC_F_STORAGE_BYTES,
              "FINGERSMC_SMC_F_STORAGE_BYTES is too small for SlidingModeController<float>");
static_assert(sizeof(Instance<double>) <= FINGERSMC_SMC_D_STORAGE_BYTES,
              "FINGERSMC_SMC_D_STORAGE_BYTES is too small for SlidingModeController<double>");
static_assert(alignof(Instance<float>) <= FINGERSMC_STORAGE_ALIGN, "storage alignment too small (float)");
static_assert(alignof(Instance<double>) <= FINGERSMC_STORAGE_ALIGN, "storage alignment too small (double)");
// Re-initializing a storage places a new instance over the old one without
// destroying it, which is only right for trivially destructible types.
static_assert(std::is_trivially_destructible<Instance<float>>::value,
              "Instance<float> must be trivially destructible");
static_assert(std::is_trivially_destructible<Instance<double>>::value,
              "Instance<double> must be trivially destructible");

// The C status values are those of fingersmc::Status (fingersmc.h), so
// the conversion is a cast.
static_assert(FINGERSMC_OK == static_cast<int>(Status::ok) &&
                  FINGERSMC_INVALID_ARGUMENT == static_cast<int>(Status::invalid_argument) &&
                  FINGERSMC_CLIPPED == static_cast<int>(Status::clipped) &&
                  FINGERSMC_SINGULAR == static_cast<int>(Status::singular) &&
                  FINGERSMC_NON_FINITE == static_cast<int>(Status::non_finite),
              "fingersmc_status must mirror fingersmc::Status");

/// The C struct names the model's fields "model.<field>"; the core's
/// validation of Params reports them without the prefix.
bool isModelField(const char* field) noexcept {
  static const char* const kModelFields[] = {"mass_kg",     "inertia_kgm2", "length_m",         "com_m",
                                             "attach_m",    "diameter_m",   "tendon_angle_rad", "viscous_Nms",
                                             "gravity_mps2"};
  for (const char* name : kModelFields) {
    if (std::strcmp(field, name) == 0) return true;
  }
  return false;
}

// ---- options ---------------------------------------------------------

template <class Scalar>
JointVector<Scalar> joints(const double (&v)[kJoints]) noexcept {
  return JointVector<Scalar>(static_cast<Scalar>(v[0]), static_cast<Scalar>(v[1]), static_cast<Scalar>(v[2]));
}

template <class Scalar>
Params<Scalar> toParams(const fingersmc_params& c) noexcept {
  Params<Scalar> p;
  p.mass_kg = joints<Scalar>(c.mass_kg);
  p.inertia_kgm2 = joints<Scalar>(c.inertia_kgm2);
  p.length_m = joints<Scalar>(c.length_m);
  p.com_m = joints<Scalar>(c.com_m);
  p.attach_m = joints<Scalar>(c.attach_m);
  p.diameter_m = joints<Scalar>(c.diameter_m);
  p.tendon_angle_rad = joints<Scalar>(c.tendon_angle_rad);
  p.viscous_Nms = joints<Scalar>(c.viscous_Nms);
  p.gravity_mps2 = fingersmc::Vector2<Scalar>(static_cast<Scalar>(c.gravity_mps2[0]),
                                              static_cast<Scalar>(c.gravity_mps2[1]));
  return p;
}

template <class Scalar>
typename SlidingModeController<Scalar>::Options toOptions(const fingersmc_smc_options& c) noexcept {
  typename SlidingModeController<Scalar>::Options o;
  o.lambda_per_s = joints<Scalar>(c.lambda_per_s);
  o.gamma_per_s = joints<Scalar>(c.gamma_per_s);
  o.filter_tau_s = static_cast<Scalar>(c.filter_tau_s);
  o.dt_s = static_cast<Scalar>(c.dt_s);
  o.discretization = c.discretization == FINGERSMC_FILTER_BACKWARD_EULER
                         ? FilterDiscretization::backward_euler
                         : FilterDiscretization::zero_order_hold;
  o.filter_start = c.filter_start == FINGERSMC_FILTER_START_ZERO ? FilterStart::zero : FilterStart::gravity;
  o.model = toParams<Scalar>(c.model);
  o.safety.max_abs_angle_rad = static_cast<Scalar>(c.max_abs_angle_rad);
  o.safety.max_abs_rate_rad_s = static_cast<Scalar>(c.max_abs_rate_rad_s);
  o.safety.max_abs_torque_Nm = joints<Scalar>(c.max_abs_torque_Nm);
  o.allocation.pretension_N = static_cast<Scalar>(c.pretension_N);
  o.allocation.max_flexor_N = joints<Scalar>(c.max_flexor_N);
  o.allocation.max_extensor_N = joints<Scalar>(c.max_extensor_N);
  return o;
}

/// Validates the options as Scalar (a double that overflows float is
/// caught for the float controller) and writes the messages.
template <class Scalar>
int validateAs(const fingersmc_smc_options* c, char* error, std::size_t error_size) noexcept {
  MessageWriter out(error, error_size);
  if (c == nullptr) {
    out.put("options: must not be NULL");
    return 1;
  }
  int problems = 0;  // found, written or not
  int written = 0;   // entries in the message
  auto separate = [&]() {
    if (written++ > 0) out.put("; ");
  };
  if (c->discretization != FINGERSMC_FILTER_ZERO_ORDER_HOLD &&
      c->discretization != FINGERSMC_FILTER_BACKWARD_EULER) {
    ++problems;
    separate();
    out.put("discretization: must be 0 (zero-order hold) or 1 (backward Euler) (got ");
    out.putInt(c->discretization);
    out.put(")");
  }
  if (c->filter_start != FINGERSMC_FILTER_START_GRAVITY && c->filter_start != FINGERSMC_FILTER_START_ZERO) {
    ++problems;
    separate();
    out.put("filter_start: must be 0 (gravity) or 1 (zero) (got ");
    out.putInt(c->filter_start);
    out.put(")");
  }
  const ValidationReport report = SlidingModeController<Scalar>::validate(toOptions<Scalar>(*c));
  problems += report.total();
  for (int i = 0; i < report.size(); ++i) {
    const fingersmc::ValidationIssue& issue = report[i];
    separate();
    if (isModelField(issue.field)) out.put("model.");
    out.put(issue.field);
    if (issue.index >= 0) {
      out.put("[");
      out.putInt(issue.index);
      out.put("]");
    }
    out.put(": ");
    out.put(issue.problem);
    out.put(" (got ");
    out.putNumber(issue.value);
    out.put(")");
  }
  if (report.total() > report.size()) {
    separate();
    out.put("and ");
    out.putInt(report.total() - report.size());
    out.put(" more");
  }
  return problems;
}

// ---- controllers -----------------------------------------------------

template <class Scalar, class Storage>
Instance<Scalar>* instance(Storage* s) noexcept {
  if (s == nullptr) return nullptr;
  auto* in = std::launder(reinterpret_cast<Instance<Scalar>*>(s->storage_));
  return in->magic == Instance<Scalar>::kMagic ? in : nullptr;
}

template <class Scalar, class Storage>
const Instance<Scalar>* instance(const Storage* s) noexcept {
  return instance<Scalar>(const_cast<Storage*>(s));
}

template <class Scalar, class Storage>
fingersmc_status initAs(Storage* storage, const fingersmc_smc_options* c, char* error,
                        std::size_t error_size) noexcept {
  if (storage == nullptr) {
    MessageWriter out(error, error_size);
    out.put("controller: must not be NULL");
    return FINGERSMC_INVALID_ARGUMENT;
  }
  // Invalid options still give a built controller: it faults on every step
  // (SlidingModeController's contract) instead of reading garbage.
  const int problems = validateAs<Scalar>(c, error, error_size);
  fingersmc_smc_options defaults;
  if (c == nullptr) fingersmc_smc_options_default(&defaults);
  typename SlidingModeController<Scalar>::Options o = toOptions<Scalar>(c != nullptr ? *c : defaults);
  if (problems > 0) o.dt_s = Scalar(-1);  // makes the controller reject every step
  ::new (static_cast<void*>(storage->storage_)) Instance<Scalar>(o);
  return problems > 0 ? FINGERSMC_INVALID_ARGUMENT : FINGERSMC_OK;
}

template <class Scalar, class Storage>
void resetAs(Storage* storage, const Scalar* theta0_rad) noexcept {
  Instance<Scalar>* in = instance<Scalar>(storage);
  if (in == nullptr) return;
  const JointVector<Scalar> theta0 = theta0_rad != nullptr
                                         ? JointVector<Scalar>(theta0_rad[0], theta0_rad[1], theta0_rad[2])
                                         : JointVector<Scalar>::Zero();
  in->controller.reset(theta0);
  in->forces = TendonForces<Scalar>{};
}

fingersmc_status toC(Status s) noexcept { return static_cast<fingersmc_status>(static_cast<int>(s)); }

template <class Scalar, class Storage, class StateC, class RefC, class ForcesC>
fingersmc_status stepAs(Storage* storage, const StateC* state, const RefC* ref, Scalar* u_Nm, bool tendons,
                        ForcesC* forces) noexcept {
  Instance<Scalar>* in = instance<Scalar>(storage);
  if (in == nullptr || state == nullptr || ref == nullptr) {
    if (u_Nm != nullptr) u_Nm[0] = u_Nm[1] = u_Nm[2] = Scalar(0);
    return FINGERSMC_INVALID_ARGUMENT;
  }
  JointState<Scalar> x;
  ReferenceSample<Scalar> r;
  for (int i = 0; i < kJoints; ++i) {
    x.theta(i) = state->theta_rad[i];
    x.omega(i) = state->omega_rad_s[i];
    r.theta(i) = ref->theta_rad[i];
    r.omega(i) = ref->omega_rad_s[i];
    r.alpha(i) = ref->alpha_rad_s2[i];
  }
  SlidingModeController<Scalar>& c = in->controller;
  const JointVector<Scalar> u = tendons ? c.step(x, r, in->forces) : c.step(x, r);
  if (u_Nm != nullptr) {
    for (int i = 0; i < kJoints; ++i) u_Nm[i] = u(i);
  }
  if (!tendons) return toC(c.status());
  if (forces != nullptr) {
    for (int i = 0; i < kJoints; ++i) {
      forces->flexor_N[i] = in->forces.flexor(i);
      forces->extensor_N[i] = in->forces.extensor(i);
    }
  }
  return c.status() == Status::ok ? toC(c.allocationStatus()) : toC(c.status());
}

template <class Scalar, class Storage, class ForcesC>
void forcesAs(const Storage* storage, ForcesC* forces) noexcept {
  if (forces == nullptr) return;
  const Instance<Scalar>* in = instance<Scalar>(storage);
  for (int i = 0; i < kJoints; ++i) {
    forces->flexor_N[i] = in != nullptr ? in->forces.flexor(i) : Scalar(0);
    forces->extensor_N[i] = in != nullptr ? in->forces.extensor(i) : Scalar(0);
  }
}

template <class Scalar, class Storage>
int faultAs(const Storage* storage) noexcept {
  const Instance<Scalar>* in = instance<Scalar>(storage);
  return in == nullptr || in->controller.fault() ? 1 : 0;
}

template <class Scalar, class Storage>
std::uint32_t faultCountAs(const Storage* storage) noexcept {
  const Instance<Scalar>* in = instance<Scalar>(storage);
  return in != nullptr ? in->controller.faultCount() : 0u;
}

template <class Scalar, class Storage>
std::uint32_t tickAs(const Storage* storage) noexcept {
  const Instance<Scalar>* in = instance<Scalar>(storage);
  return in != nullptr ? in->controller.tick() : 0u;
}

/// Copies one of the controller's signals (sigma, u_eq_hat, u) out, zeros
/// for storage that holds no controller.
template <class Scalar, class Storage>
void signalAs(const Storage* storage,
              const JointVector<Scalar>& (SlidingModeController<Scalar>::*signal)() const noexcept,
              Scalar* out) noexcept {
  if (out == nullptr) return;
  const Instance<Scalar>* in = instance<Scalar>(storage);
  const JointVector<Scalar> v = in != nullptr ? (in->controller.*signal)() : JointVector<Scalar>::Zero();
  for (int i = 0; i < kJoints; ++i) out[i] = v(i);
}

}  // namespace

extern "C" {

const char* fingersmc_status_string(fingersmc_status status) {
  return fingersmc::toString(static_cast<Status>(static_cast<int>(status)));
}

void fingersmc_params_default(fingersmc_params* params) {
  if (params == nullptr) return;
  const Params<double> p{};  // spec 2: Table 1 lives in one place, params.hpp
  for (int i = 0; i < kJoints; ++i) {
    params->mass_kg[i] = p.mass_kg(i);
    params->inertia_kgm2[i] = p.inertia_kgm2(i);
    params->length_m[i] = p.length_m(i);
    params->com_m[i] = p.com_m(i);
    params->attach_m[i] = p.attach_m(i);
    params->diameter_m[i] = p.diameter_m(i);
    params->tendon_angle_rad[i] = p.tendon_angle_rad(i);
    params->viscous_Nms[i] = p.viscous_Nms(i);
  }
  params->gravity_mps2[0] = p.gravity_mps2(0);
  params->gravity_mps2[1] = p.gravity_mps2(1);
}

void fingersmc_smc_options_default(fingersmc_smc_options* options) {
  if (options == nullptr) return;
  const SlidingModeController<double>::Options o{};  // the C++ defaults, spec 7
  for (int i = 0; i < kJoints; ++i) {
    options->lambda_per_s[i] = o.lambda_per_s(i);
    options->gamma_per_s[i] = o.gamma_per_s(i);
    options->max_abs_torque_Nm[i] = o.safety.max_abs_torque_Nm(i);
    options->max_flexor_N[i] = o.allocation.max_flexor_N(i);
    options->max_extensor_N[i] = o.allocation.max_extensor_N(i);
  }
  options->filter_tau_s = o.filter_tau_s;
  options->dt_s = o.dt_s;
  options->discretization = o.discretization == FilterDiscretization::backward_euler
                                ? FINGERSMC_FILTER_BACKWARD_EULER
                                : FINGERSMC_FILTER_ZERO_ORDER_HOLD;
  options->filter_start =
      o.filter_start == FilterStart::zero ? FINGERSMC_FILTER_START_ZERO : FINGERSMC_FILTER_START_GRAVITY;
  fingersmc_params_default(&options->model);
  options->max_abs_angle_rad = o.safety.max_abs_angle_rad;
  options->max_abs_rate_rad_s = o.safety.max_abs_rate_rad_s;
  options->pretension_N = o.allocation.pretension_N;
}

int fingersmc_smc_options_validate(const fingersmc_smc_options* options, char* error, size_t error_size) {
  return validateAs<double>(options, error, error_size);
}

// ---- float ------------------------------------------------------------

fingersmc_status fingersmc_smc_f_init(fingersmc_smc_f* controller, const fingersmc_smc_options* options,
                                      char* error, size_t error_size) {
  return initAs<float>(controller, options, error, error_size);
}
void fingersmc_smc_f_reset(fingersmc_smc_f* controller, const float theta0_rad[FINGERSMC_JOINTS]) {
  resetAs<float>(controller, theta0_rad);
}
fingersmc_status fingersmc_smc_f_step(fingersmc_smc_f* controller, const fingersmc_state_f* state,
                                      const fingersmc_reference_f* reference, float u_Nm[FINGERSMC_JOINTS]) {
  return stepAs<float>(controller, state, reference, u_Nm, false,
                       static_cast<fingersmc_tendon_forces_f*>(nullptr));
}
fingersmc_status fingersmc_smc_f_step_tendons(fingersmc_smc_f* controller, const fingersmc_state_f* state,
                                              const fingersmc_reference_f* reference,
                                              float u_Nm[FINGERSMC_JOINTS],
                                              fingersmc_tendon_forces_f* forces) {
  return stepAs<float>(controller, state, reference, u_Nm, true, forces);
}
void fingersmc_smc_f_tendon_forces(const fingersmc_smc_f* controller, fingersmc_tendon_forces_f* forces) {
  forcesAs<float>(controller, forces);
}
int fingersmc_smc_f_fault(const fingersmc_smc_f* controller) { return faultAs<float>(controller); }
uint32_t fingersmc_smc_f_fault_count(const fingersmc_smc_f* controller) {
  return faultCountAs<float>(controller);
}
uint32_t fingersmc_smc_f_tick(const fingersmc_smc_f* controller) { return tickAs<float>(controller); }
void fingersmc_smc_f_sigma(const fingersmc_smc_f* controller, float sigma_rad_s[FINGERSMC_JOINTS]) {
  signalAs<float>(controller, &SlidingModeController<float>::sigma, sigma_rad_s);
}
void fingersmc_smc_f_u_eq_hat(const fingersmc_smc_f* controller, float u_eq_hat_Nm[FINGERSMC_JOINTS]) {
  signalAs<float>(controller, &SlidingModeController<float>::uEqHat, u_eq_hat_Nm);
}
void fingersmc_smc_f_u(const fingersmc_smc_f* controller, float u_Nm[FINGERSMC_JOINTS]) {
  signalAs<float>(controller, &SlidingModeController<float>::u, u_Nm);
}

// ---- double -----------------------------------------------------------

fingersmc_status fingersmc_smc_d_init(fingersmc_smc_d* controller, const fingersmc_smc_options* options,
                                      char* error, size_t error_size) {
  return initAs<double>(controller, options, error, error_size);
}
void fingersmc_smc_d_reset(fingersmc_smc_d* controller, const double theta0_rad[FINGERSMC_JOINTS]) {
  resetAs<double>(controller, theta0_rad);
}
fingersmc_status fingersmc_smc_d_step(fingersmc_smc_d* controller, const fingersmc_state_d* state,
                                      const fingersmc_reference_d* reference, double u_Nm[FINGERSMC_JOINTS]) {
  return stepAs<double>(controller, state, reference, u_Nm, false,
                        static_cast<fingersmc_tendon_forces_d*>(nullptr));
}
fingersmc_status fingersmc_smc_d_step_tendons(fingersmc_smc_d* controller, const fingersmc_state_d* state,
                                              const fingersmc_reference_d* reference,
                                              double u_Nm[FINGERSMC_JOINTS],
                                              fingersmc_tendon_forces_d* forces) {
  return stepAs<double>(controller, state, reference, u_Nm, true, forces);
}
void fingersmc_smc_d_tendon_forces(const fingersmc_smc_d* controller, fingersmc_tendon_forces_d* forces) {
  forcesAs<double>(controller, forces);
}
int fingersmc_smc_d_fault(const fingersmc_smc_d* controller) { return faultAs<double>(controller); }
uint32_t fingersmc_smc_d_fault_count(const fingersmc_smc_d* controller) {
  return faultCountAs<double>(controller);
}
uint32_t fingersmc_smc_d_tick(const fingersmc_smc_d* controller) { return tickAs<double>(controller); }
void fingersmc_smc_d_sigma(const fingersmc_smc_d* controller, double sigma_rad_s[FINGERSMC_JOINTS]) {
  signalAs<double>(controller, &SlidingModeController<double>::sigma, sigma_rad_s);
}
void fingersmc_smc_d_u_eq_hat(const fingersmc_smc_d* controller, double u_eq_hat_Nm[FINGERSMC_JOINTS]) {
  signalAs<double>(controller, &SlidingModeController<double>::uEqHat, u_eq_hat_Nm);
}
void fingersmc_smc_d_u(const fingersmc_smc_d* controller, double u_Nm[FINGERSMC_JOINTS]) {
  signalAs<double>(controller, &SlidingModeController<double>::u, u_Nm);
}

}  // extern "C"
