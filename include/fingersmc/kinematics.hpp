// SPDX-License-Identifier: BSD-3-Clause
// Forward kinematics of the planar three-link finger and the Jacobians of
// points fixed on its links (spec 1, 3, 4; paper Appendix B).
#pragma once

#include "fingersmc/model.hpp"
#include "fingersmc/trig.hpp"

namespace fingersmc {

/// The joints and the fingertip in the base frame [m]; mcp is the origin.
template <class Scalar>
struct FingerPoints {
  Vector2<Scalar> mcp, pip, dip, tip;
};

namespace detail {
/// Unit vector along link i (0..2) and its normal towards the palm side.
template <class Scalar>
inline void linkAxes(const Trig<Scalar>& t, int link, Vector2<Scalar>& along,
                     Vector2<Scalar>& normal) noexcept {
  const Scalar c = link == 0 ? t.c1 : (link == 1 ? t.c12 : t.c123);
  const Scalar s = link == 0 ? t.s1 : (link == 1 ? t.s12 : t.s123);
  along = Vector2<Scalar>(c, s);
  normal = Vector2<Scalar>(-s, c);
}
/// z x v for a planar vector v: the velocity of v's tip per unit rotation.
template <class Scalar>
inline Vector2<Scalar> perp(const Vector2<Scalar>& v) noexcept {
  return Vector2<Scalar>(-v.y(), v.x());
}
}  // namespace detail

/// Positions of the MCP, PIP, DIP joints and the fingertip (spec 1).
template <class Scalar>
FingerPoints<Scalar> jointPositions(const Model<Scalar>& model, const Trig<Scalar>& t) noexcept {
  const auto& L = model.params().length_m;
  FingerPoints<Scalar> p;
  p.mcp = Vector2<Scalar>::Zero();
  p.pip = L(0) * Vector2<Scalar>(t.c1, t.s1);
  p.dip = p.pip + L(1) * Vector2<Scalar>(t.c12, t.s12);
  p.tip = p.dip + L(2) * Vector2<Scalar>(t.c123, t.s123);
  return p;
}

/// Fingertip position p_tip = L1 (c1, s1) + L2 (c12, s12) + L3 (c123, s123).
template <class Scalar>
Vector2<Scalar> fingertipPosition(const Model<Scalar>& model, const Trig<Scalar>& t) noexcept {
  return jointPositions(model, t).tip;
}

/// Position of a point fixed on link `link` (0..2): `along` metres from the
/// link's proximal joint on its axis and `normal` metres towards the palm.
template <class Scalar>
Vector2<Scalar> linkPoint(const Model<Scalar>& model, const Trig<Scalar>& t, int link, Scalar along,
                          Scalar normal) noexcept {
  const FingerPoints<Scalar> j = jointPositions(model, t);
  const Vector2<Scalar> origin = link == 0 ? j.mcp : (link == 1 ? j.pip : j.dip);
  Vector2<Scalar> e, n;
  detail::linkAxes(t, link, e, n);
  return origin + along * e + normal * n;
}

/// d(linkPoint)/d(theta), 2x3: column j is z x (p - joint j) for the joints
/// j <= link that move the point, zero for the others.
template <class Scalar>
PointJacobian<Scalar> linkPointJacobian(const Model<Scalar>& model, const Trig<Scalar>& t, int link,
                                        Scalar along, Scalar normal) noexcept {
  const FingerPoints<Scalar> j = jointPositions(model, t);
  const Vector2<Scalar> p = linkPoint(model, t, link, along, normal);
  const Vector2<Scalar> joints[kJoints] = {j.mcp, j.pip, j.dip};
  PointJacobian<Scalar> J = PointJacobian<Scalar>::Zero();
  for (int k = 0; k <= link; ++k) J.col(k) = detail::perp(Vector2<Scalar>(p - joints[k]));
  return J;
}

/// Centre of mass of link i (spec 3): on the link axis at a, b, c.
template <class Scalar>
Vector2<Scalar> centreOfMass(const Model<Scalar>& model, const Trig<Scalar>& t, int link) noexcept {
  return linkPoint(model, t, link, model.params().com_m(link), Scalar(0));
}

/// Flexor attachment (x_i, y_i) of Appendix B: a_i along link i, +t_i/2.
template <class Scalar>
Vector2<Scalar> flexorAttachment(const Model<Scalar>& model, const Trig<Scalar>& t, int link) noexcept {
  const auto& p = model.params();
  return linkPoint(model, t, link, p.attach_m(link), Scalar(0.5) * p.diameter_m(link));
}

/// Extensor attachment (x'_i, y'_i) of Appendix B: a_i along link i, -t_i/2.
template <class Scalar>
Vector2<Scalar> extensorAttachment(const Model<Scalar>& model, const Trig<Scalar>& t, int link) noexcept {
  const auto& p = model.params();
  return linkPoint(model, t, link, p.attach_m(link), Scalar(-0.5) * p.diameter_m(link));
}

template <class Scalar>
PointJacobian<Scalar> fingertipJacobian(const Model<Scalar>& model, const Trig<Scalar>& t) noexcept {
  return linkPointJacobian(model, t, 2, model.params().length_m(2), Scalar(0));
}

template <class Scalar>
PointJacobian<Scalar> centreOfMassJacobian(const Model<Scalar>& model, const Trig<Scalar>& t,
                                           int link) noexcept {
  return linkPointJacobian(model, t, link, model.params().com_m(link), Scalar(0));
}

template <class Scalar>
PointJacobian<Scalar> flexorAttachmentJacobian(const Model<Scalar>& model, const Trig<Scalar>& t,
                                               int link) noexcept {
  const auto& p = model.params();
  return linkPointJacobian(model, t, link, p.attach_m(link), Scalar(0.5) * p.diameter_m(link));
}

template <class Scalar>
PointJacobian<Scalar> extensorAttachmentJacobian(const Model<Scalar>& model, const Trig<Scalar>& t,
                                                 int link) noexcept {
  const auto& p = model.params();
  return linkPointJacobian(model, t, link, p.attach_m(link), Scalar(-0.5) * p.diameter_m(link));
}

}  // namespace fingersmc
