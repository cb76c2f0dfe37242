// SPDX-License-Identifier: BSD-3-Clause
// The paper's SMC options in the processor-in-the-loop options message
// (messages.h): the one mapping between SlidingModeController<float>'s
// Options and the wire, used by the firmware and by the host, so that both
// compute the options digest from the same field order. Header-only, no
// heap, no exceptions (it compiles into the firmware).
#pragma once

#include <cstddef>

#include "fingersmc/pil/messages.h"
#include "fingersmc/sliding_mode.hpp"

namespace fingersmc::pil {

/// The options the firmware's controller runs with.
using SmcOptions = SlidingModeController<float>::Options;

namespace detail {
template <class Vector>
void toArray(const Vector& v, float* out) noexcept {
  for (Eigen::Index i = 0; i < v.size(); ++i) out[i] = v(i);
}
template <class Vector>
void fromArray(const float* in, Vector& v) noexcept {
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = in[i];
}
}  // namespace detail

/// The options as the wire carries them (unused gain slots zero), for
/// the firmware to run through `interface` (FINGERSMC_PIL_INTERFACE_*).
inline fingersmc_pil_options smcOptionsToWire(const SmcOptions& o,
                                              std::uint8_t interface = FINGERSMC_PIL_INTERFACE_CPP) noexcept {
  fingersmc_pil_options w{};
  w.controller = FINGERSMC_PIL_CONTROLLER_SMC;
  w.interface = interface;
  w.discretization = static_cast<std::uint8_t>(o.discretization);
  w.filter_start = static_cast<std::uint8_t>(o.filter_start);
  w.dt_s = o.dt_s;
  detail::toArray(o.model.mass_kg, w.mass_kg);
  detail::toArray(o.model.inertia_kgm2, w.inertia_kgm2);
  detail::toArray(o.model.length_m, w.length_m);
  detail::toArray(o.model.com_m, w.com_m);
  detail::toArray(o.model.attach_m, w.attach_m);
  detail::toArray(o.model.diameter_m, w.diameter_m);
  detail::toArray(o.model.tendon_angle_rad, w.tendon_angle_rad);
  detail::toArray(o.model.viscous_Nms, w.viscous_Nms);
  detail::toArray(o.model.gravity_mps2, w.gravity_mps2);
  w.max_abs_angle_rad = o.safety.max_abs_angle_rad;
  w.max_abs_rate_rad_s = o.safety.max_abs_rate_rad_s;
  detail::toArray(o.safety.max_abs_torque_Nm, w.max_abs_torque_Nm);
  w.pretension_N = o.allocation.pretension_N;
  detail::toArray(o.allocation.max_flexor_N, w.max_flexor_N);
  detail::toArray(o.allocation.max_extensor_N, w.max_extensor_N);
  detail::toArray(o.lambda_per_s, w.gains);
  detail::toArray(o.gamma_per_s, w.gains + 3);
  w.gains[6] = o.filter_tau_s;
  return w;
}

/// The SMC options of a wire message. False (and `o` untouched) when the
/// message is for another controller or names an unknown discretization,
/// filter start or interface; the values themselves are checked by
/// validate().
inline bool smcOptionsFromWire(const fingersmc_pil_options& w, SmcOptions& o) noexcept {
  if (w.controller != FINGERSMC_PIL_CONTROLLER_SMC || w.discretization > 1u || w.filter_start > 1u ||
      w.interface > FINGERSMC_PIL_INTERFACE_C)
    return false;
  SmcOptions r;
  r.discretization = static_cast<FilterDiscretization>(w.discretization);
  r.filter_start = static_cast<FilterStart>(w.filter_start);
  r.dt_s = w.dt_s;
  detail::fromArray(w.mass_kg, r.model.mass_kg);
  detail::fromArray(w.inertia_kgm2, r.model.inertia_kgm2);
  detail::fromArray(w.length_m, r.model.length_m);
  detail::fromArray(w.com_m, r.model.com_m);
  detail::fromArray(w.attach_m, r.model.attach_m);
  detail::fromArray(w.diameter_m, r.model.diameter_m);
  detail::fromArray(w.tendon_angle_rad, r.model.tendon_angle_rad);
  detail::fromArray(w.viscous_Nms, r.model.viscous_Nms);
  detail::fromArray(w.gravity_mps2, r.model.gravity_mps2);
  r.safety.max_abs_angle_rad = w.max_abs_angle_rad;
  r.safety.max_abs_rate_rad_s = w.max_abs_rate_rad_s;
  detail::fromArray(w.max_abs_torque_Nm, r.safety.max_abs_torque_Nm);
  r.allocation.pretension_N = w.pretension_N;
  detail::fromArray(w.max_flexor_N, r.allocation.max_flexor_N);
  detail::fromArray(w.max_extensor_N, r.allocation.max_extensor_N);
  detail::fromArray(w.gains, r.lambda_per_s);
  detail::fromArray(w.gains + 3, r.gamma_per_s);
  r.filter_tau_s = w.gains[6];
  o = r;
  return true;
}

/// The digest of SMC options run through `interface`
/// (fingersmc_pil_options_digest of their wire form).
inline std::uint32_t smcOptionsDigest(const SmcOptions& o,
                                      std::uint8_t interface = FINGERSMC_PIL_INTERFACE_CPP) noexcept {
  const fingersmc_pil_options w = smcOptionsToWire(o, interface);
  return fingersmc_pil_options_digest(&w);
}

}  // namespace fingersmc::pil
