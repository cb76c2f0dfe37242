// SPDX-License-Identifier: BSD-3-Clause
// Tendon statics (spec 4; paper eq. (2) and Appendix B): the map R(th) from
// the six tendon forces to the generalized torque, the paper's closed-form
// inversion, and the pull-only allocation that firmware needs.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include "fingersmc/constants.hpp"
#include "fingersmc/kinematics.hpp"
#include "fingersmc/status.hpp"

namespace fingersmc {

/// u = flexor * F + extensor * F' (spec 4). Both 3x3 matrices are upper
/// triangular, since tendon i moves with link i alone: column i is
/// J_i^T (cos alpha_i, sin alpha_i), J_i the attachment's Jacobian.
template <class Scalar>
struct TendonMap {
  JointMatrix<Scalar> flexor;
  JointMatrix<Scalar> extensor;

  /// The generalized torque [N m] that the forces [N] apply.
  JointVector<Scalar> jointTorques(const TendonForces<Scalar>& f) const noexcept {
    return flexor * f.flexor + extensor * f.extensor;
  }
};

namespace detail {
/// Column of R for one tendon on link i with direction (dx, dy) in link i's
/// frame and lever R_ii: entry k < i adds L_k (e_k x d_i), where
/// e_k x d_i = dx sin(delta) + dy cos(delta), delta the angle from link k to
/// link i.
template <class Scalar>
inline void tendonColumns(const Model<Scalar>& model, const RelativeTrig<Scalar>& t,
                          const NonDeduced<JointVector<Scalar>>& dy,
                          const NonDeduced<JointVector<Scalar>>& lever, JointMatrix<Scalar>& R) noexcept {
  const auto& L = model.params().length_m;
  const auto& dx = model.tendon().dir_x;
  R.setZero();
  R(0, 0) = lever(0);
  R(1, 1) = lever(1);
  R(2, 2) = lever(2);
  R(0, 1) = lever(1) + L(0) * (dx(1) * t.s2 + dy(1) * t.c2);
  R(1, 2) = lever(2) + L(1) * (dx(2) * t.s3 + dy(2) * t.c3);
  R(0, 2) = R(1, 2) + L(0) * (dx(2) * t.s23 + dy(2) * t.c23);
}
}  // namespace detail

/// R(th) in closed form from the relative joint angles (spec 4). It needs
/// the sines and cosines of th2, th3 and th2 + th3 only, which the mass
/// matrix shares.
template <class Scalar>
TendonMap<Scalar> tendonMap(const Model<Scalar>& model, const RelativeTrig<Scalar>& t) noexcept {
  const TendonConstants<Scalar>& k = model.tendon();
  TendonMap<Scalar> R;
  detail::tendonColumns(model, t, k.flexor_dir_y, k.lever, R.flexor);
  const JointVector<Scalar> ext_dy = -k.flexor_dir_y;
  const JointVector<Scalar> ext_lever = -k.lever;
  detail::tendonColumns(model, t, ext_dy, ext_lever, R.extensor);
  return R;
}

/// Flexor forces F_1..F_3 for a torque u, Appendix B's closed forms exactly
/// as printed (with alpha_i = theta_1..i + pi - beta_i). A reference for
/// tests and readers; its signs are free (a negative F_i means the extensor
/// should work instead), and allocateTendonForces() is the pull-only path.
template <class Scalar>
JointVector<Scalar> flexorForcesAppendixB(const Params<Scalar>& p,
                                          const NonDeduced<JointVector<Scalar>>& theta,
                                          const NonDeduced<JointVector<Scalar>>& u) noexcept {
  using std::cos;
  using std::sin;
  const Scalar pi = Constants<Scalar>::pi;
  const Scalar a1 = p.attach_m(0), a2 = p.attach_m(1), a3 = p.attach_m(2);
  const Scalar t1 = p.diameter_m(0), t2 = p.diameter_m(1), t3 = p.diameter_m(2);
  const Scalar L1 = p.length_m(0), L2 = p.length_m(1);
  const Scalar th1 = theta(0), th12 = theta(0) + theta(1), th123 = th12 + theta(2);
  const Scalar al1 = th1 + (pi - p.tendon_angle_rad(0));
  const Scalar al2 = th12 + (pi - p.tendon_angle_rad(1));
  const Scalar al3 = th123 + (pi - p.tendon_angle_rad(2));
  const Scalar h = Scalar(0.5);
  // Recurring brackets of Appendix B, named by what they multiply.
  const Scalar q3 = h * t3 * cos(al3 - th123) - a3 * sin(al3 - th123);  // = -R33
  const Scalar q2 = h * t2 * cos(al2 - th12) - a2 * sin(al2 - th12);    // = -R22
  JointVector<Scalar> F;
  F(0) = (u(0) * (q3 * q2) +
          u(1) * (q3 * (a2 * sin(al2 - th12) + L1 * sin(al2 - th1) - h * t2 * cos(al2 - th12))) +
          u(2) * (L1 * sin(al2 - th1) *
                      (a3 * sin(al3 - th123) + L2 * sin(al3 - th12) - h * t3 * cos(al3 - th123)) +
                  L1 * sin(al3 - th1) * (h * t2 * cos(al2 - th12) - a2 * sin(al2 - th12)))) /
         (q3 * (a1 * sin(al1 - th1) - h * t1 * cos(al1 - th1)) * q2);
  F(1) = (u(1) * (a3 * sin(al3 - th123) - h * t3 * cos(al3 - th123)) +
          u(2) * (h * t3 * cos(al3 - th123) - a3 * sin(al3 - th123) - L2 * sin(al3 - th12))) /
         ((a2 * sin(al2 - th12) - h * t2 * cos(al2 - th12)) *
          (a3 * sin(al3 - th123) - h * t3 * cos(al3 - th123)));
  F(2) = u(2) / (a3 * sin(al3 - th123) - h * t3 * cos(al3 - th123));
  return F;
}

/// Extensor forces F'_1..F'_3 for a torque u, Appendix B exactly as printed
/// (alpha'_i = theta_1..i + pi + beta_i). Signs free, as for the flexors.
template <class Scalar>
JointVector<Scalar> extensorForcesAppendixB(const Params<Scalar>& p,
                                            const NonDeduced<JointVector<Scalar>>& theta,
                                            const NonDeduced<JointVector<Scalar>>& u) noexcept {
  using std::cos;
  using std::sin;
  const Scalar pi = Constants<Scalar>::pi;
  const Scalar a1 = p.attach_m(0), a2 = p.attach_m(1), a3 = p.attach_m(2);
  const Scalar t1 = p.diameter_m(0), t2 = p.diameter_m(1), t3 = p.diameter_m(2);
  const Scalar L1 = p.length_m(0), L2 = p.length_m(1);
  const Scalar th1 = theta(0), th12 = theta(0) + theta(1), th123 = th12 + theta(2);
  const Scalar al1 = th1 + (pi + p.tendon_angle_rad(0));
  const Scalar al2 = th12 + (pi + p.tendon_angle_rad(1));
  const Scalar al3 = th123 + (pi + p.tendon_angle_rad(2));
  const Scalar h = Scalar(0.5);
  const Scalar q3 = a3 * sin(al3 - th123) + h * t3 * cos(al3 - th123);  // = R'33
  const Scalar q2 = a2 * sin(al2 - th12) + h * t2 * cos(al2 - th12);    // = R'22
  JointVector<Scalar> F;
  F(0) = (u(0) * (q3 * q2) -
          u(1) * (q3 * (a2 * sin(al2 - th12) + L1 * sin(al2 - th1) + h * t2 * cos(al2 - th12))) +
          u(2) * (L1 * sin(al2 - th1) *
                      (a3 * sin(al3 - th123) + L2 * sin(al3 - th12) + h * t3 * cos(al3 - th123)) -
                  L1 * sin(al3 - th1) * (a2 * sin(al2 - th12) + h * t2 * cos(al2 - th12)))) /
         (q3 * q2 * (a1 * sin(al1 - th1) + h * t1 * cos(al1 - th1)));
  F(1) = (u(1) * (a3 * sin(al3 - th123) + h * t3 * cos(al3 - th123)) -
          u(2) * (a3 * sin(al3 - th123) + L2 * sin(al3 - th12) + h * t3 * cos(al3 - th123))) /
         ((a3 * sin(al3 - th123) + h * t3 * cos(al3 - th123)) *
          (a2 * sin(al2 - th12) + h * t2 * cos(al2 - th12)));
  F(2) = u(2) / (a3 * sin(al3 - th123) + h * t3 * cos(al3 - th123));
  return F;
}

/// Options of the pull-only allocation.
template <class Scalar>
struct AllocationOptions {
  /// Minimum force on every tendon, also the idle one, to keep it taut [N].
  /// Default 0: the idle tendon is slack (spec 4).
  Scalar pretension_N = Scalar(0);
  /// Per-tendon upper limits [N]; default: no limit.
  TendonVector<Scalar> max_flexor_N = TendonVector<Scalar>::Constant(std::numeric_limits<Scalar>::infinity());
  TendonVector<Scalar> max_extensor_N =
      TendonVector<Scalar>::Constant(std::numeric_limits<Scalar>::infinity());
};

/// Reports each bad field: negative or non-finite pretension, a NaN or
/// non-positive limit, a limit below the pretension.
template <class Scalar>
ValidationReport validate(const AllocationOptions<Scalar>& o) noexcept {
  ValidationReport r;
  checkNonNegativeFinite(r, "pretension_N", o.pretension_N);
  for (int i = 0; i < kJoints; ++i) {
    const Scalar mf = o.max_flexor_N(i), me = o.max_extensor_N(i);
    if (checkLimit(r, "max_flexor_N", mf, i) && mf < o.pretension_N)
      r.add("max_flexor_N", i, "is below pretension_N", static_cast<double>(mf));
    if (checkLimit(r, "max_extensor_N", me, i) && me < o.pretension_N)
      r.add("max_extensor_N", i, "is below pretension_N", static_cast<double>(me));
  }
  return r;
}

namespace detail {
/// Exactly validate(o).ok() without building a ValidationReport (about
/// 1 KiB to clear), since the allocation checks its options at every
/// control sample. NaN fails every comparison, as in validate().
template <class Scalar>
inline bool allocationOptionsOk(const AllocationOptions<Scalar>& o) noexcept {
  using std::isfinite;
  const Scalar p = o.pretension_N;
  bool ok = isfinite(p) && p >= Scalar(0);
  for (int i = 0; i < kJoints; ++i) {
    const Scalar mf = o.max_flexor_N(i), me = o.max_extensor_N(i);
    ok = ok & (mf > Scalar(0)) & (mf >= p) & (me > Scalar(0)) & (me >= p);
  }
  return ok;
}
}  // namespace detail

/// Turns a generalized torque u into six pulling forces (spec 4). From the
/// distal link back, the remainder of u_i after the more distal tendons'
/// share is carried by link i's flexor (remainder above the idle
/// pretension's torque) or its extensor, the other one held at the
/// pretension; an active force above its limit is clipped and the proximal
/// joints see the clipped force.
///
/// Returns ok when R F reproduces u; clipped when a limit was active;
/// singular when R holds a non-finite entry or a lever arm R_ii that is not
/// above 1e-6 of R's largest entry (with the sign of its tendon), the ratio
/// validate(Params) asks of the lever over the link length (that link and
/// the more proximal ones then hold the pretension); non_finite when u is not finite
/// (forces then hold the pretension); invalid_argument when the options do
/// not validate (forces then hold zero). Constant time, no heap.
template <class Scalar>
[[nodiscard]] Status allocateTendonForces(const TendonMap<Scalar>& R,
                                          const NonDeduced<JointVector<Scalar>>& u,
                                          const AllocationOptions<Scalar>& options,
                                          TendonForces<Scalar>& forces) noexcept {
  using std::isfinite;
  forces.flexor.setZero();
  forces.extensor.setZero();
  if (!detail::allocationOptionsOk(options)) return Status::invalid_argument;
  const Scalar p = options.pretension_N;
  forces.flexor.setConstant(p);
  forces.extensor.setConstant(p);
  if (!u.allFinite()) return Status::non_finite;
  if (!R.flexor.allFinite() || !R.extensor.allFinite()) return Status::singular;
  // A lever arm of round-off size would turn a small torque into absurd
  // forces with status ok; the scale is the longest moment arm in R.
  const Scalar tiny =
      Scalar(1e-6) * (std::max)(R.flexor.cwiseAbs().maxCoeff(), R.extensor.cwiseAbs().maxCoeff());
  Status status = Status::ok;
  for (int i = kJoints - 1; i >= 0; --i) {
    const Scalar rf = R.flexor(i, i);
    const Scalar re = R.extensor(i, i);
    if (!(rf > tiny) || !(re < -tiny)) return Status::singular;
    Scalar rest = u(i);
    for (int k = i + 1; k < kJoints; ++k) {
      rest -= R.flexor(i, k) * forces.flexor(k) + R.extensor(i, k) * forces.extensor(k);
    }
    if (rest >= (rf + re) * p) {  // flexion: the extensor idles at p
      Scalar f = (rest - re * p) / rf;
      if (f > options.max_flexor_N(i)) {
        f = options.max_flexor_N(i);
        status = Status::clipped;
      }
      forces.flexor(i) = f;
    } else {  // extension: the flexor idles at p
      Scalar f = (rest - rf * p) / re;
      if (f > options.max_extensor_N(i)) {
        f = options.max_extensor_N(i);
        status = Status::clipped;
      }
      forces.extensor(i) = f;
    }
  }
  return status;
}

}  // namespace fingersmc
