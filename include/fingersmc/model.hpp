// SPDX-License-Identifier: BSD-3-Clause
// The finger model: its parameters plus the constants the algorithms derive
// from them once (Pinocchio's Model; the per-call sin/cos live in Trig).
#pragma once

#include <cmath>

#include "fingersmc/params.hpp"

namespace fingersmc {

/// Constant combinations of the parameters that appear in M, C and G
/// (docs/model.md, sections 2-4).
template <class Scalar>
struct InertialConstants {
  Scalar k1, k2, k3;     ///< link inertias about their joints, with the links beyond as point masses
  Scalar p12, p13, p23;  ///< coupling coefficients: M_w,ij = p_ij cos(angle between links i and j)
  Scalar moment1, moment2, moment3;  ///< first mass moments: M1 a + (M2+M3) L1, M2 b + M3 L2, M3 c
};

/// Constant geometry of the six tendons (spec 4), in each link's frame.
template <class Scalar>
struct TendonConstants {
  /// Flexor direction in its link's frame: (-cos beta, +sin beta), the
  /// angle pi - beta of Appendix B; the extensor's is (-cos beta, -sin beta).
  JointVector<Scalar> dir_x, flexor_dir_y;
  /// R_ii: lever arm of each flexor about its own joint [m]; the
  /// extensor's is its negative (params.hpp, tendonLeverArm).
  JointVector<Scalar> lever;
};

/// The model of one finger: parameters and the constants derived from them.
/// Build it once (it is cheap but not free), pass it by const reference.
/// It does not validate: call validate(params) first where params come
/// from outside.
template <class Scalar>
class Model {
 public:
  using ParamsType = Params<Scalar>;

  Model() noexcept : Model(ParamsType{}) {}

  explicit Model(const ParamsType& p) noexcept : params_(p) {
    using std::cos;
    using std::sin;
    const auto& m = p.mass_kg;
    const auto& I = p.inertia_kgm2;
    const auto& L = p.length_m;
    const Scalar a = p.com_m(0), b = p.com_m(1), c = p.com_m(2);
    // docs/model.md, eq. (M-w): kinetic energy in the absolute link rates.
    inertial_.k1 = I(0) + m(0) * a * a + (m(1) + m(2)) * L(0) * L(0);
    inertial_.k2 = I(1) + m(1) * b * b + m(2) * L(1) * L(1);
    inertial_.k3 = I(2) + m(2) * c * c;
    inertial_.p12 = (m(1) * b + m(2) * L(1)) * L(0);
    inertial_.p13 = m(2) * c * L(0);
    inertial_.p23 = m(2) * c * L(1);
    inertial_.moment1 = m(0) * a + (m(1) + m(2)) * L(0);
    inertial_.moment2 = m(1) * b + m(2) * L(1);
    inertial_.moment3 = m(2) * c;
    for (int i = 0; i < kJoints; ++i) {
      const Scalar beta = p.tendon_angle_rad(i);
      tendon_.dir_x(i) = -cos(beta);
      tendon_.flexor_dir_y(i) = sin(beta);
      tendon_.lever(i) = tendonLeverArm(p, i);
    }
  }

  const ParamsType& params() const noexcept { return params_; }
  const InertialConstants<Scalar>& inertial() const noexcept { return inertial_; }
  const TendonConstants<Scalar>& tendon() const noexcept { return tendon_; }
  /// Gravity in the base frame [m/s^2].
  const Vector2<Scalar>& gravity() const noexcept { return params_.gravity_mps2; }

  /// The same model in another scalar type (derived from cast parameters).
  template <class Other>
  Model<Other> cast() const noexcept {
    return Model<Other>(params_.template cast<Other>());
  }

 private:
  ParamsType params_;
  InertialConstants<Scalar> inertial_{};
  TendonConstants<Scalar> tendon_{};
};

}  // namespace fingersmc
