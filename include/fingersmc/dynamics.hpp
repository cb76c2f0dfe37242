// SPDX-License-Identifier: BSD-3-Clause
// Lagrangian dynamics of the finger, paper eq. (1):
//     M(th) th'' + C(th, th') + G(th) = u + tau_d
// derived from the energies of spec 3; the derivation and the closed forms
// are in docs/model.md (the paper's Appendix A is lost).
#pragma once

#include "fingersmc/model.hpp"
#include "fingersmc/spd_solve.hpp"
#include "fingersmc/trig.hpp"

namespace fingersmc {

/// Mass matrix M(th), symmetric positive definite (docs/model.md, eq. M).
/// With h12 = p12 c2, h13 = p13 c23, h23 = p23 c3 it is S^T M_w S, M_w the
/// inertia in absolute link rates and S the lower triangle of ones.
template <class Scalar>
JointMatrix<Scalar> massMatrix(const Model<Scalar>& model, const RelativeTrig<Scalar>& t) noexcept {
  const InertialConstants<Scalar>& k = model.inertial();
  const Scalar h12 = k.p12 * t.c2;
  const Scalar h13 = k.p13 * t.c23;
  const Scalar h23 = k.p23 * t.c3;
  JointMatrix<Scalar> M;
  M(2, 2) = k.k3;
  M(1, 2) = k.k3 + h23;
  M(1, 1) = k.k2 + k.k3 + Scalar(2) * h23;
  M(0, 2) = k.k3 + h23 + h13;
  M(0, 1) = k.k2 + k.k3 + Scalar(2) * h23 + h12 + h13;
  M(0, 0) = k.k1 + k.k2 + k.k3 + Scalar(2) * (h12 + h13 + h23);
  M(1, 0) = M(0, 1);
  M(2, 0) = M(0, 2);
  M(2, 1) = M(1, 2);
  return M;
}

/// Coriolis and centrifugal torques c(th, th') = M' th' - dT/dth, without
/// friction (docs/model.md, eq. c). With w the absolute link rates,
/// A = p12 s2, B = p13 s23, D = p23 s3:
///   c1 = -A th2' (w1 + w2) - B (th2' + th3') (w1 + w3) - D th3' (w2 + w3)
///   c2 = (A + B) w1^2 - D th3' (w2 + w3)
///   c3 = B w1^2 + D w2^2
template <class Scalar>
JointVector<Scalar> coriolisCentrifugal(const Model<Scalar>& model, const RelativeTrig<Scalar>& t,
                                        const NonDeduced<JointVector<Scalar>>& omega) noexcept {
  const InertialConstants<Scalar>& k = model.inertial();
  const Scalar A = k.p12 * t.s2;
  const Scalar B = k.p13 * t.s23;
  const Scalar D = k.p23 * t.s3;
  const Scalar w1 = omega(0);
  const Scalar w2 = w1 + omega(1);
  const Scalar w3 = w2 + omega(2);
  const Scalar d23 = D * omega(2) * (w2 + w3);
  JointVector<Scalar> c;
  c(0) = -A * omega(1) * (w1 + w2) - B * (omega(1) + omega(2)) * (w1 + w3) - d23;
  c(1) = (A + B) * w1 * w1 - d23;
  c(2) = B * w1 * w1 + D * w2 * w2;
  return c;
}

/// Viscous joint friction b_i th_i' on the relative joint rates (spec 2).
template <class Scalar>
JointVector<Scalar> viscousFriction(const Model<Scalar>& model,
                                    const NonDeduced<JointVector<Scalar>>& omega) noexcept {
  return model.params().viscous_Nms.cwiseProduct(omega);
}

/// The paper's C(th, th'): Coriolis, centrifugal and viscous friction.
template <class Scalar>
JointVector<Scalar> coriolisVector(const Model<Scalar>& model, const RelativeTrig<Scalar>& t,
                                   const NonDeduced<JointVector<Scalar>>& omega) noexcept {
  return coriolisCentrifugal(model, t, omega) + viscousFriction(model, omega);
}

/// A Coriolis matrix N(th, th') from the Christoffel symbols of M, so that
/// N th' = coriolisCentrifugal() and M' - 2N is skew-symmetric (the
/// passivity property). Not on the hot path: it forms dM/dth explicitly.
template <class Scalar>
JointMatrix<Scalar> coriolisMatrix(const Model<Scalar>& model, const RelativeTrig<Scalar>& t,
                                   const NonDeduced<JointVector<Scalar>>& omega) noexcept {
  const InertialConstants<Scalar>& k = model.inertial();
  const Scalar A = k.p12 * t.s2;
  const Scalar B = k.p13 * t.s23;
  const Scalar D = k.p23 * t.s3;
  // dM/dth_1 = 0; dM/dth_2 and dM/dth_3 from differentiating massMatrix().
  JointMatrix<Scalar> dM2, dM3;
  dM2 << Scalar(-2) * (A + B), -(A + B), -B,  //
      -(A + B), Scalar(0), Scalar(0),         //
      -B, Scalar(0), Scalar(0);
  dM3 << Scalar(-2) * (B + D), -(B + Scalar(2) * D), -(B + D),  //
      -(B + Scalar(2) * D), Scalar(-2) * D, -D,                 //
      -(B + D), -D, Scalar(0);
  const JointMatrix<Scalar> Mdot = dM2 * omega(1) + dM3 * omega(2);
  // X_ij = (dM/dth_j th')_i; N_ij = 1/2 (M'_ij + X_ij - X_ji).
  JointMatrix<Scalar> X = JointMatrix<Scalar>::Zero();
  X.col(1) = dM2 * omega;
  X.col(2) = dM3 * omega;
  return Scalar(0.5) * (Mdot + X - X.transpose());
}

/// Gravity torques G = dV/dth for the model's gravity vector g (spec 3).
/// With n_k the normal of link k and m_k its first mass moment:
///   G3 = -m3 g.n123,  G2 = -m2 g.n12 + G3,  G1 = -m1 g.n1 + G2.
template <class Scalar>
JointVector<Scalar> gravityVector(const Model<Scalar>& model, const Trig<Scalar>& t) noexcept {
  const InertialConstants<Scalar>& k = model.inertial();
  const Scalar gx = model.gravity().x();
  const Scalar gy = model.gravity().y();
  JointVector<Scalar> G;
  G(2) = -k.moment3 * (gy * t.c123 - gx * t.s123);
  G(1) = -k.moment2 * (gy * t.c12 - gx * t.s12) + G(2);
  G(0) = -k.moment1 * (gy * t.c1 - gx * t.s1) + G(1);
  return G;
}

/// M, C and G at one state, sharing one Trig.
template <class Scalar>
struct DynamicsTerms {
  JointMatrix<Scalar> M;  ///< mass matrix [kg m^2]
  JointVector<Scalar> C;  ///< Coriolis, centrifugal and viscous torques [N m]
  JointVector<Scalar> G;  ///< gravity torques [N m]
};

template <class Scalar>
DynamicsTerms<Scalar> dynamicsTerms(const Model<Scalar>& model, const Trig<Scalar>& t,
                                    const NonDeduced<JointVector<Scalar>>& omega) noexcept {
  return DynamicsTerms<Scalar>{massMatrix(model, t), coriolisVector(model, t, omega),
                               gravityVector(model, t)};
}

/// Forward dynamics th'' = M^-1 (u + tau_d - C - G), paper eq. (1).
/// Flattened where the build has lanes (trig.hpp): the sines and
/// cosines stay in registers on their way to C, G and M.
template <class Scalar>
FINGERSMC_LANES_FLATTEN JointVector<Scalar> forwardDynamics(
    const Model<Scalar>& model, const NonDeduced<JointVector<Scalar>>& theta,
    const NonDeduced<JointVector<Scalar>>& omega, const NonDeduced<JointVector<Scalar>>& u,
    const NonDeduced<JointVector<Scalar>>& tau_d = JointVector<Scalar>::Zero()) noexcept {
  const Trig<Scalar> t(theta);
  const JointVector<Scalar> h = u + tau_d - coriolisVector(model, t, omega) - gravityVector(model, t);
  return solveSpd3(massMatrix(model, t), h);
}

/// Inverse dynamics u = M th'' + C + G - tau_d, paper eq. (1).
template <class Scalar>
JointVector<Scalar> inverseDynamics(
    const Model<Scalar>& model, const NonDeduced<JointVector<Scalar>>& theta,
    const NonDeduced<JointVector<Scalar>>& omega, const NonDeduced<JointVector<Scalar>>& alpha,
    const NonDeduced<JointVector<Scalar>>& tau_d = JointVector<Scalar>::Zero()) noexcept {
  const Trig<Scalar> t(theta);
  return massMatrix(model, t) * alpha + coriolisVector(model, t, omega) + gravityVector(model, t) - tau_d;
}

/// Kinetic energy T = 1/2 th'^T M th' [J] (spec 3).
template <class Scalar>
Scalar kineticEnergy(const Model<Scalar>& model, const NonDeduced<JointVector<Scalar>>& theta,
                     const NonDeduced<JointVector<Scalar>>& omega) noexcept {
  return Scalar(0.5) * omega.dot(massMatrix(model, Trig<Scalar>(theta)) * omega);
}

/// Potential energy V = -sum_i M_i g . p_ci [J] (spec 3), zero at the MCP.
template <class Scalar>
Scalar potentialEnergy(const Model<Scalar>& model, const NonDeduced<JointVector<Scalar>>& theta) noexcept {
  const Trig<Scalar> t(theta);
  const InertialConstants<Scalar>& k = model.inertial();
  // sum_i M_i p_ci = m1 e1 + m2 e12 + m3 e123 (docs/model.md).
  const Scalar x = k.moment1 * t.c1 + k.moment2 * t.c12 + k.moment3 * t.c123;
  const Scalar y = k.moment1 * t.s1 + k.moment2 * t.s12 + k.moment3 * t.s123;
  return -(model.gravity().x() * x + model.gravity().y() * y);
}

}  // namespace fingersmc
