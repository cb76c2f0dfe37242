// SPDX-License-Identifier: BSD-3-Clause
// The C++ reference of test_c_api.c: the C test's runs repeated with the
// C++ controller and its own Options, so that a wrong conversion, a swapped
// argument or a lost option in the C layer shows as a difference.
#include "cpp_reference.h"

#include <cmath>
#include <limits>

#include "fingersmc/sliding_mode.hpp"

namespace {

template <class Scalar>
typename fingersmc::SlidingModeController<Scalar>::Options cppOptions(int variant) {
  typename fingersmc::SlidingModeController<Scalar>::Options o;  // defaults (spec 7)
  if (variant == CREF_VARIANT) {
    o.lambda_per_s = fingersmc::JointVector<Scalar>(Scalar(40), Scalar(50), Scalar(60));
    o.gamma_per_s = fingersmc::JointVector<Scalar>(Scalar(150), Scalar(300), Scalar(450));
    o.filter_tau_s = Scalar(0.002);
    o.discretization = fingersmc::FilterDiscretization::backward_euler;
    o.filter_start = fingersmc::FilterStart::zero;
    // Scaled in double and rounded once, as the C side's double options are.
    o.model.mass_kg = (fingersmc::Params<double>{}.mass_kg * 1.1).template cast<Scalar>();
    o.model.gravity_mps2 = fingersmc::Vector2<Scalar>(Scalar(-2), Scalar(-9.5));
    o.safety.max_abs_torque_Nm.setConstant(Scalar(2e-3));
    o.allocation.pretension_N = Scalar(0.05);
    o.allocation.max_flexor_N.setConstant(Scalar(0.8));
  }
  return o;
}

template <class Scalar, class StateC, class RefC, class SampleC>
void run(int variant, int n, const StateC* states, const RefC* refs, SampleC* out) {
  fingersmc::SlidingModeController<Scalar> c(cppOptions<Scalar>(variant));
  fingersmc::JointVector<Scalar> theta0;
  for (int i = 0; i < 3; ++i) theta0(i) = states[0].theta_rad[i];
  c.reset(theta0);
  for (int k = 0; k < n; ++k) {
    fingersmc::JointState<Scalar> x;
    fingersmc::ReferenceSample<Scalar> r;
    for (int i = 0; i < 3; ++i) {
      x.theta(i) = states[k].theta_rad[i];
      x.omega(i) = states[k].omega_rad_s[i];
      r.theta(i) = refs[k].theta_rad[i];
      r.omega(i) = refs[k].omega_rad_s[i];
      r.alpha(i) = refs[k].alpha_rad_s2[i];
    }
    fingersmc::TendonForces<Scalar> f;
    const fingersmc::JointVector<Scalar> u = c.step(x, r, f);
    for (int i = 0; i < 3; ++i) {
      out[k].u_Nm[i] = u(i);
      out[k].sigma_rad_s[i] = c.sigma()(i);
      out[k].u_eq_hat_Nm[i] = c.uEqHat()(i);
      out[k].flexor_N[i] = f.flexor(i);
      out[k].extensor_N[i] = f.extensor(i);
    }
    const fingersmc::Status s = c.status() == fingersmc::Status::ok ? c.allocationStatus() : c.status();
    out[k].status = static_cast<int>(s);
    out[k].fault = c.fault() ? 1 : 0;
  }
}

}  // namespace

extern "C" {

void cref_c_options(int variant, fingersmc_smc_options* o) {
  fingersmc_smc_options_default(o);
  if (variant != CREF_VARIANT) return;
  const double lambda[3] = {40, 50, 60}, gamma[3] = {150, 300, 450};
  for (int i = 0; i < 3; ++i) {
    o->lambda_per_s[i] = lambda[i];
    o->gamma_per_s[i] = gamma[i];
    o->model.mass_kg[i] *= 1.1;
    o->max_abs_torque_Nm[i] = 2e-3;
    o->max_flexor_N[i] = 0.8;
  }
  o->filter_tau_s = 0.002;
  o->discretization = FINGERSMC_FILTER_BACKWARD_EULER;
  o->filter_start = FINGERSMC_FILTER_START_ZERO;
  o->model.gravity_mps2[0] = -2;
  o->model.gravity_mps2[1] = -9.5;
  o->pretension_N = 0.05;
}

void cref_run_f(int variant, int n, const fingersmc_state_f* states, const fingersmc_reference_f* refs,
                cref_sample_f* out) {
  run<float>(variant, n, states, refs, out);
}

void cref_run_d(int variant, int n, const fingersmc_state_d* states, const fingersmc_reference_d* refs,
                cref_sample_d* out) {
  run<double>(variant, n, states, refs, out);
}

}  // extern "C"
