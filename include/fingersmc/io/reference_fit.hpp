// SPDX-License-Identifier: BSD-3-Clause
// Least-squares polynomial fit of sampled reference angles (spec 6; paper
// section 4). Host only: it allocates and throws InputError.
#pragma once

#include "fingersmc/io/reference_csv.hpp"
#include "fingersmc/reference.hpp"

namespace fingersmc::io {

/// A fitted reference and how well it fits.
struct ReferenceFit {
  PolynomialReference<double> polynomial;  ///< plain data, firmware-ready
  /// Root mean square of (sample - fit) per joint over the samples [rad].
  JointVector<double> rms_residual_rad = JointVector<double>::Zero();
};

/// Default polynomial order (paper section 4: sixth order).
inline constexpr int kDefaultFitOrder = 6;

/// Fits one polynomial of the given order per joint by least squares in the
/// scaled time s = (t - t_mid) / half_span in [-1, 1] (spec 6), solved by a
/// column-pivoting Householder QR of the Vandermonde matrix (no normal
/// equations). The polynomial holds on [t_first, t_last].
///
/// Throws InputError (file data.path) when order is outside
/// 0..PolynomialReference<double>::kMaxOrder, when there are fewer than
/// order + 1 samples, when t_s and theta_rad differ in length, or when the
/// data are not finite or the times not strictly increasing (data built by
/// hand rather than by the reader).
ReferenceFit fitReference(const ReferenceData& data, int order = kDefaultFitOrder);

}  // namespace fingersmc::io
