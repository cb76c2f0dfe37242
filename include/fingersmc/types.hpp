// SPDX-License-Identifier: BSD-3-Clause
// Fixed-size value types of the finger model (Eigen only, no heap).
#pragma once

#include <Eigen/Core>

namespace fingersmc {

namespace detail {
template <class T>
struct Identity {
  using type = T;
};
}  // namespace detail

/// Marks a parameter as not taking part in template argument deduction, so
/// that an Eigen expression (`q + dq`) binds to `const JointVector<Scalar>&`
/// once Scalar is known from another argument (std::type_identity_t of C++20).
template <class T>
using NonDeduced = typename detail::Identity<T>::type;

/// Number of joints of the finger: MCP (index 0), PIP (1), DIP (2).
inline constexpr int kJoints = 3;

/// A quantity per joint: angles [rad], rates [rad/s], torques [N m], ...
template <class Scalar>
using JointVector = Eigen::Matrix<Scalar, kJoints, 1>;

/// A 3x3 matrix over the joints (mass matrix, tendon map, ...).
template <class Scalar>
using JointMatrix = Eigen::Matrix<Scalar, kJoints, kJoints>;

/// A point or vector in the finger's plane, base frame (spec 1) [m].
template <class Scalar>
using Vector2 = Eigen::Matrix<Scalar, 2, 1>;

/// d(point)/d(theta): the 2x3 Jacobian of a point fixed on a link.
template <class Scalar>
using PointJacobian = Eigen::Matrix<Scalar, 2, kJoints>;

/// Tendon forces, one per link [N]: flexors or extensors (spec 4).
template <class Scalar>
using TendonVector = Eigen::Matrix<Scalar, kJoints, 1>;

/// The six tendon forces of the finger, all pulling (>= 0) [N].
template <class Scalar>
struct TendonForces {
  TendonVector<Scalar> flexor = TendonVector<Scalar>::Zero();    ///< F_1..F_3
  TendonVector<Scalar> extensor = TendonVector<Scalar>::Zero();  ///< F'_1..F'_3
};

/// The measured (or simulated) state of the finger, phi = (th, th').
template <class Scalar>
struct JointState {
  JointVector<Scalar> theta = JointVector<Scalar>::Zero();  ///< joint angles [rad]
  JointVector<Scalar> omega = JointVector<Scalar>::Zero();  ///< joint rates [rad/s]

  /// The same state in the scalar type To, each entry rounded as by
  /// static_cast (Eigen's cast()): how a double simulation feeds a float
  /// controller.
  template <class To>
  JointState<To> cast() const noexcept {
    return JointState<To>{theta.template cast<To>(), omega.template cast<To>()};
  }
};

/// The reference at one sample: th_r, th_r', th_r'' (spec 6).
template <class Scalar>
struct ReferenceSample {
  JointVector<Scalar> theta = JointVector<Scalar>::Zero();  ///< [rad]
  JointVector<Scalar> omega = JointVector<Scalar>::Zero();  ///< [rad/s]
  JointVector<Scalar> alpha = JointVector<Scalar>::Zero();  ///< [rad/s^2]

  /// The same sample in the scalar type To, as JointState::cast().
  template <class To>
  ReferenceSample<To> cast() const noexcept {
    return ReferenceSample<To>{theta.template cast<To>(), omega.template cast<To>(),
                               alpha.template cast<To>()};
  }
};

}  // namespace fingersmc
