// SPDX-License-Identifier: BSD-3-Clause
// Physical parameters of the finger (spec 2; paper Table 1 with its units
// fixed) and their validation.
#pragma once

#include <cmath>

#include "fingersmc/constants.hpp"
#include "fingersmc/status.hpp"
#include "fingersmc/types.hpp"

namespace fingersmc {

/// The finger's physical parameters, SI units, Table 1 of the paper as
/// defaults. Index 0 is link/joint 1 (proximal, MCP), 1 is link 2 (middle,
/// PIP), 2 is link 3 (distal, DIP). Plain data: copy it, edit it, validate it.
template <class Scalar>
struct Params {
  /// M_i: link masses [kg].
  JointVector<Scalar> mass_kg = JointVector<Scalar>(Scalar(0.0090), Scalar(0.0032), Scalar(0.0010));
  /// I_i: inertia about the link's centre of mass, out of plane [kg m^2].
  JointVector<Scalar> inertia_kgm2 =
      JointVector<Scalar>(Scalar(1.1291e-6), Scalar(1.3303e-7), Scalar(2.3656e-8));
  /// L_i: link lengths [m].
  JointVector<Scalar> length_m = JointVector<Scalar>(Scalar(0.038), Scalar(0.021), Scalar(0.016));
  /// a, b, c: centre of mass of link i from its proximal joint, on the link axis [m].
  JointVector<Scalar> com_m = JointVector<Scalar>(Scalar(0.0165), Scalar(0.0091), Scalar(0.0068));
  /// a_i: tendon attachment on link i, from joint i, along the link [m].
  JointVector<Scalar> attach_m = JointVector<Scalar>(Scalar(0.0095), Scalar(0.0038), Scalar(0.0027));
  /// t_i: link diameter at the attachment point [m]; the flexor attaches at
  /// +t_i/2 (palm side), the extensor at -t_i/2 (spec 4).
  JointVector<Scalar> diameter_m = JointVector<Scalar>(Scalar(0.0138), Scalar(0.0113), Scalar(0.0075));
  /// beta_i: angle between tendon and link [rad] (paper: 10 deg each).
  JointVector<Scalar> tendon_angle_rad =
      JointVector<Scalar>::Constant(Scalar(10.0 * Constants<double>::pi / 180.0));
  /// b_i: viscous friction on the relative joint rate [N m s].
  JointVector<Scalar> viscous_Nms = JointVector<Scalar>::Constant(Scalar(0.0001));
  /// g: gravity in the base frame [m/s^2]; x along the metacarpal, y to the
  /// palm side (spec 1). It changes with the pose of the hand.
  Vector2<Scalar> gravity_mps2 = Vector2<Scalar>(Scalar(0), Scalar(-9.81));

  /// The same parameters in another scalar type.
  template <class Other>
  Params<Other> cast() const {
    Params<Other> p;
    p.mass_kg = mass_kg.template cast<Other>();
    p.inertia_kgm2 = inertia_kgm2.template cast<Other>();
    p.length_m = length_m.template cast<Other>();
    p.com_m = com_m.template cast<Other>();
    p.attach_m = attach_m.template cast<Other>();
    p.diameter_m = diameter_m.template cast<Other>();
    p.tendon_angle_rad = tendon_angle_rad.template cast<Other>();
    p.viscous_Nms = viscous_Nms.template cast<Other>();
    p.gravity_mps2 = gravity_mps2.template cast<Other>();
    return p;
  }
};

/// Lever arm of tendon i about its own joint i [m] (spec 4): the torque per
/// newton at joint i. Flexor: a_i sin(beta_i) + t_i/2 cos(beta_i) (> 0);
/// the extensor's is its negative. It is the diagonal of R(th), constant.
template <class Scalar>
Scalar tendonLeverArm(const Params<Scalar>& p, int i) noexcept {
  using std::cos;
  using std::sin;
  return p.attach_m(i) * sin(p.tendon_angle_rad(i)) +
         Scalar(0.5) * p.diameter_m(i) * cos(p.tendon_angle_rad(i));
}

/// Checks every parameter and reports each problem: non-finite values,
/// non-positive masses, inertias or lengths, negative friction or diameter,
/// a centre of mass or attachment point outside its link, and a tendon angle
/// that makes the tendon's lever arm vanish (or flip sign).
template <class Scalar>
ValidationReport validate(const Params<Scalar>& p) noexcept {
  using std::isfinite;
  ValidationReport r;
  auto check = [&r](const char* field, const JointVector<Scalar>& v, bool positive) {
    for (int i = 0; i < kJoints; ++i) {
      const Scalar x = v(i);
      if (!isfinite(x)) {
        r.add(field, i, "must be finite", static_cast<double>(x));
      } else if (positive && !(x > Scalar(0))) {
        r.add(field, i, "must be positive", static_cast<double>(x));
      } else if (!positive && x < Scalar(0)) {
        r.add(field, i, "must not be negative", static_cast<double>(x));
      }
    }
  };
  check("mass_kg", p.mass_kg, true);
  check("inertia_kgm2", p.inertia_kgm2, true);
  check("length_m", p.length_m, true);
  check("com_m", p.com_m, false);
  check("attach_m", p.attach_m, false);
  check("diameter_m", p.diameter_m, false);
  check("viscous_Nms", p.viscous_Nms, false);
  for (int i = 0; i < kJoints; ++i) {
    const Scalar L = p.length_m(i);
    if (isfinite(L) && L > Scalar(0)) {
      if (isfinite(p.com_m(i)) && p.com_m(i) > L) {
        r.add("com_m", i, "lies beyond the end of its link (length_m)", static_cast<double>(p.com_m(i)));
      }
      if (isfinite(p.attach_m(i)) && p.attach_m(i) > L) {
        r.add("attach_m", i, "lies beyond the end of its link (length_m)",
              static_cast<double>(p.attach_m(i)));
      }
    }
    const Scalar beta = p.tendon_angle_rad(i);
    if (!isfinite(beta)) {
      r.add("tendon_angle_rad", i, "must be finite", static_cast<double>(beta));
    } else if (isfinite(p.attach_m(i)) && isfinite(p.diameter_m(i)) && isfinite(L) && L > Scalar(0)) {
      // A flexor must flex (lever > 0) and an extensor extend; a lever arm
      // below 1e-6 of the link length makes the tendon forces blow up.
      const Scalar lever = tendonLeverArm(p, i);
      if (!(lever > Scalar(1e-6) * L)) {
        r.add("tendon_angle_rad", i, "makes the tendon's lever arm vanish or change sign",
              static_cast<double>(beta));
      }
    }
  }
  for (int k = 0; k < 2; ++k) {
    if (!isfinite(p.gravity_mps2(k))) {
      r.add("gravity_mps2", k, "must be finite", static_cast<double>(p.gravity_mps2(k)));
    }
  }
  return r;
}

}  // namespace fingersmc
