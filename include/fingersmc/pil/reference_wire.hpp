// SPDX-License-Identifier: BSD-3-Clause
// The reference trajectory in the processor-in-the-loop reference message
// (messages.h): the one mapping between PolynomialReference<double> and
// the wire, its check, and the sample the firmware's controller sees. The
// firmware evaluates the reference itself, so a sample's frame carries the
// measurement alone: the host's bytes are the link's cost under QEMU
// (docs/embedded.md, "Speed"). Header-only, no heap, no exceptions (it
// compiles into the firmware).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fingersmc/pil/messages.h"
#include "fingersmc/reference.hpp"

namespace fingersmc::pil {

static_assert(PolynomialReference<double>::kMaxOrder + 1 == FINGERSMC_PIL_REFERENCE_COEFFS,
              "the reference message holds every power PolynomialReference has");

/// The reference and the sample period as the wire carries them.
inline fingersmc_pil_reference referenceToWire(const PolynomialReference<double>& r, double dt_s) noexcept {
  fingersmc_pil_reference w{};
  w.order = static_cast<std::uint8_t>(r.order);
  w.dt_s = dt_s;
  w.t_begin_s = r.t_begin_s;
  w.t_end_s = r.t_end_s;
  w.t_mid_s = r.t_mid_s;
  w.half_span_s = r.half_span_s;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < FINGERSMC_PIL_REFERENCE_COEFFS; ++j) w.coeffs[i][j] = r.coeffs[i][j];
  return w;
}

/// The reference of a message into `r` and `dt_s`; false (and nothing
/// written) when the order is above kMaxOrder, a value is not finite, the
/// span is not positive or the period not positive.
inline bool referenceFromWire(const fingersmc_pil_reference& w, PolynomialReference<double>& r,
                              double& dt_s) noexcept {
  bool ok = w.order <= PolynomialReference<double>::kMaxOrder && std::isfinite(w.dt_s) && w.dt_s > 0.0 &&
            std::isfinite(w.t_begin_s) && std::isfinite(w.t_end_s) && w.t_end_s >= w.t_begin_s &&
            std::isfinite(w.t_mid_s) && std::isfinite(w.half_span_s) && w.half_span_s > 0.0;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < FINGERSMC_PIL_REFERENCE_COEFFS; ++j) ok = ok && std::isfinite(w.coeffs[i][j]);
  if (!ok) return false;
  r.order = w.order;
  r.t_begin_s = w.t_begin_s;
  r.t_end_s = w.t_end_s;
  r.t_mid_s = w.t_mid_s;
  r.half_span_s = w.half_span_s;
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < FINGERSMC_PIL_REFERENCE_COEFFS; ++j) r.coeffs[i][j] = w.coeffs[i][j];
  dt_s = w.dt_s;
  return true;
}

/// The digest of a reference as a firmware holding `r` and `dt_s` reports it.
inline std::uint32_t referenceDigest(const PolynomialReference<double>& r, double dt_s) noexcept {
  const fingersmc_pil_reference w = referenceToWire(r, dt_s);
  return fingersmc_pil_reference_digest(&w);
}

/// The reference the controller sees at sample k: evaluated in double at
/// t_k = k dt_s (as runScenario's integer tick, spec 7), then rounded to
/// float, as a float controller is fed on the host (sim::runScenario with
/// ControllerScalar::float32).
inline ReferenceSample<float> floatReferenceAt(const PolynomialReference<double>& r, double dt_s,
                                               std::uint32_t k) noexcept {
  return r.evaluate(static_cast<double>(k) * dt_s).cast<float>();
}

}  // namespace fingersmc::pil
