// SPDX-License-Identifier: BSD-3-Clause
// Least-squares polynomial fit of the reference (spec 6; paper section 4).
#include "fingersmc/io/reference_fit.hpp"

#include <Eigen/QR>
#include <cmath>
#include <string>

namespace fingersmc::io {

ReferenceFit fitReference(const ReferenceData& data, int order) {
  constexpr int kMax = PolynomialReference<double>::kMaxOrder;
  if (order < 0 || order > kMax) {
    throw InputError(data.path, 0, "order",
                     "polynomial order " + std::to_string(order) + " is outside 0.." + std::to_string(kMax));
  }
  if (data.t_s.size() != data.theta_rad.size()) {
    throw InputError(data.path, 0, "",
                     std::to_string(data.t_s.size()) + " times but " + std::to_string(data.theta_rad.size()) +
                         " angle rows");
  }
  const std::size_t n = data.t_s.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(data.t_s[k]) || !data.theta_rad[k].allFinite()) {
      throw InputError(data.path, 0, "", "sample " + std::to_string(k) + " is not finite");
    }
    if (k > 0 && !(data.t_s[k] > data.t_s[k - 1])) {
      throw InputError(data.path, 0, kTimeColumn,
                       "sample " + std::to_string(k) + ": times must be strictly increasing");
    }
  }
  // Strictly increasing times: n samples are n distinct times.
  const std::size_t need = static_cast<std::size_t>(order) + 1;
  if (n < need) {
    throw InputError(data.path, 0, "",
                     std::to_string(n) + (n == 1 ? " sample is" : " samples are") +
                         " too few for a polynomial of order " + std::to_string(order) + " (need at least " +
                         std::to_string(need) + ")");
  }

  ReferenceFit fit;
  PolynomialReference<double>& p = fit.polynomial;
  p.order = order;
  p.t_begin_s = data.t_s.front();
  p.t_end_s = data.t_s.back();
  p.t_mid_s = 0.5 * p.t_begin_s + 0.5 * p.t_end_s;  // no overflow for finite times
  // One sample (order 0) has no span; any positive scale gives s = 0 there.
  const double half = 0.5 * p.t_end_s - 0.5 * p.t_begin_s;
  p.half_span_s = half > 0.0 ? half : 1.0;

  // Vandermonde matrix in the scaled time s in [-1, 1] (spec 6): well
  // conditioned for the orders allowed, unlike powers of raw seconds.
  const Eigen::Index rows = static_cast<Eigen::Index>(n);
  const Eigen::Index cols = static_cast<Eigen::Index>(need);
  Eigen::MatrixXd V(rows, cols);
  Eigen::MatrixXd Y(rows, kJoints);
  for (Eigen::Index k = 0; k < rows; ++k) {
    const std::size_t ks = static_cast<std::size_t>(k);
    const double s = (data.t_s[ks] - p.t_mid_s) / p.half_span_s;
    double power = 1.0;
    for (Eigen::Index j = 0; j < cols; ++j) {
      V(k, j) = power;
      power *= s;
    }
    Y.row(k) = data.theta_rad[ks].transpose();
  }
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(V);
  if (qr.rank() < cols) {
    throw InputError(data.path, 0, kTimeColumn,
                     "the sample times are too close together for a polynomial of order " +
                         std::to_string(order) + " (rank " + std::to_string(qr.rank()) + " of " +
                         std::to_string(cols) + ")");
  }
  const Eigen::MatrixXd coeffs = qr.solve(Y);  // cols x 3
  const Eigen::MatrixXd residual = Y - V * coeffs;
  for (int i = 0; i < kJoints; ++i) {
    for (Eigen::Index j = 0; j < cols; ++j) {
      p.coeffs[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)] = coeffs(j, i);
    }
    fit.rms_residual_rad(i) = std::sqrt(residual.col(i).squaredNorm() / static_cast<double>(n));
  }
  // Angles near the range of double (or times a few ulp apart) overflow
  // in the fit: say so rather than return a polynomial of infinities.
  if (!coeffs.allFinite() || !fit.rms_residual_rad.allFinite()) {
    throw InputError(data.path, 0, "", "the fit is not finite: angles too large");
  }
  return fit;
}

}  // namespace fingersmc::io
