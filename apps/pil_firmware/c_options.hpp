// SPDX-License-Identifier: BSD-3-Clause
// The paper's SMC options between the C++ form (float) and the C
// interface's fingersmc_smc_options (double), for the firmware's C path.
// Float -> double -> float is exact, so the C controller (which validates
// and runs in float) holds the very values the host sent.
#pragma once

#include "fingersmc/c/fingersmc.h"
#include "fingersmc/pil/smc_options_wire.hpp"

namespace pil_firmware {

template <class Vector>
void toDoubles(const Vector& v, double* out) {
  for (Eigen::Index i = 0; i < v.size(); ++i) out[i] = static_cast<double>(v(i));
}
template <class Vector>
void toFloats(const double* in, Vector& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = static_cast<float>(in[i]);
}

inline fingersmc_smc_options toC(const fingersmc::pil::SmcOptions& o) {
  fingersmc_smc_options c;
  fingersmc_smc_options_default(&c);
  toDoubles(o.lambda_per_s, c.lambda_per_s);
  toDoubles(o.gamma_per_s, c.gamma_per_s);
  c.filter_tau_s = static_cast<double>(o.filter_tau_s);
  c.dt_s = static_cast<double>(o.dt_s);
  c.discretization = static_cast<int>(o.discretization);
  c.filter_start = static_cast<int>(o.filter_start);
  toDoubles(o.model.mass_kg, c.model.mass_kg);
  toDoubles(o.model.inertia_kgm2, c.model.inertia_kgm2);
  toDoubles(o.model.length_m, c.model.length_m);
  toDoubles(o.model.com_m, c.model.com_m);
  toDoubles(o.model.attach_m, c.model.attach_m);
  toDoubles(o.model.diameter_m, c.model.diameter_m);
  toDoubles(o.model.tendon_angle_rad, c.model.tendon_angle_rad);
  toDoubles(o.model.viscous_Nms, c.model.viscous_Nms);
  toDoubles(o.model.gravity_mps2, c.model.gravity_mps2);
  c.max_abs_angle_rad = static_cast<double>(o.safety.max_abs_angle_rad);
  c.max_abs_rate_rad_s = static_cast<double>(o.safety.max_abs_rate_rad_s);
  toDoubles(o.safety.max_abs_torque_Nm, c.max_abs_torque_Nm);
  c.pretension_N = static_cast<double>(o.allocation.pretension_N);
  toDoubles(o.allocation.max_flexor_N, c.max_flexor_N);
  toDoubles(o.allocation.max_extensor_N, c.max_extensor_N);
  return c;
}

inline fingersmc::pil::SmcOptions fromC(const fingersmc_smc_options& c) {
  fingersmc::pil::SmcOptions o;
  toFloats(c.lambda_per_s, o.lambda_per_s);
  toFloats(c.gamma_per_s, o.gamma_per_s);
  o.filter_tau_s = static_cast<float>(c.filter_tau_s);
  o.dt_s = static_cast<float>(c.dt_s);
  o.discretization = static_cast<fingersmc::FilterDiscretization>(c.discretization);
  o.filter_start = static_cast<fingersmc::FilterStart>(c.filter_start);
  toFloats(c.model.mass_kg, o.model.mass_kg);
  toFloats(c.model.inertia_kgm2, o.model.inertia_kgm2);
  toFloats(c.model.length_m, o.model.length_m);
  toFloats(c.model.com_m, o.model.com_m);
  toFloats(c.model.attach_m, o.model.attach_m);
  toFloats(c.model.diameter_m, o.model.diameter_m);
  toFloats(c.model.tendon_angle_rad, o.model.tendon_angle_rad);
  toFloats(c.model.viscous_Nms, o.model.viscous_Nms);
  toFloats(c.model.gravity_mps2, o.model.gravity_mps2);
  o.safety.max_abs_angle_rad = static_cast<float>(c.max_abs_angle_rad);
  o.safety.max_abs_rate_rad_s = static_cast<float>(c.max_abs_rate_rad_s);
  toFloats(c.max_abs_torque_Nm, o.safety.max_abs_torque_Nm);
  o.allocation.pretension_N = static_cast<float>(c.pretension_N);
  toFloats(c.max_flexor_N, o.allocation.max_flexor_N);
  toFloats(c.max_extensor_N, o.allocation.max_extensor_N);
  return o;
}

}  // namespace pil_firmware
