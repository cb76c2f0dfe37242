// SPDX-License-Identifier: BSD-3-Clause
// fingersmc's exponential integrator (Integrator::etd): Cox and
// Matthews' fourth-order exponential time differencing Runge-Kutta
// method (ETDRK4, J. Comput. Phys. 176, 2002) with N equal steps per
// sample (PlantOptions::etd_steps_per_sample), until the finger moves so
// fast that the velocity terms ETD takes explicitly dominate: from then
// on the run is stepped by the adaptive Dormand-Prince loop (see "The
// switch" below).
//
// Why: the finger's fastest motion is linear. The viscous friction
// -M(th)^-1 B th' decays in a fraction of a millisecond (eigenvalues of
// M^-1 B near 2400-3600 1/s on the paper's finger), and the sampled input
// restarts that transient at every sample. An explicit method resolves
// the transient with short steps (docs/performance.md, "Where the
// adaptive step's time goes"); an exponential one integrates it exactly.
//
// The split: y' = L y + N(y), y = (th, th', energies), with the linear
// part L = [[0, I], [0, -A]] and A = M(th0)^-1 B frozen at a recent
// segment start th0 (kRelinearizeRad), in the phase of the segment (a
// stuck PIP is left out of both: A = M_ff^-1 B_ff over the free joints f,
// as the constrained dynamics of spec 3). N = f - L y is the rest: gravity, the
// input, Coriolis, the fault torque, and the change of M^-1 B within the
// segment, all slow while the joints move at the speeds of tracking (the
// Coriolis terms of a flailing finger are not: the switch below). Any A
// makes the split exact; the closer A is to the viscous Jacobian, the
// smaller and smoother N is.
//
// The switch: at the first segment that starts with the Coriolis rate
// (explicitRate()) above kFastRate_1_s, or above kExplicitRateStep / h,
// the stepper hands the run to the adaptive Dormand-Prince loop
// (erk_own_stepper.cpp, at the plant's rtol and atol) and keeps it there
// until clear() (the plant's reset). Such a finger has lost its track:
// it flails through stick-slip events, and its motion amplifies every
// error of the steps before (a chaotic run). Measured on the sweep
// (docs/performance.md, "The exponential integrator"): more ETD steps in
// the fast segments, adaptive steps in those alone, or a switch back once
// the finger slows all left runs over the sweep's 1e-7 deg; the switch for
// good left none of 5000, given 7 steps per sample before it.
//
// The matrix functions phi_k(-tau A) come from one eigen-decomposition
// per segment: A = M^-1 B is similar to the symmetric K = L^-1 B L^-T
// (M = L L^T), K = Q D Q^T, so A = V D V^-1 with V = L^-T Q, and
// phi_k(-tau A) = V phi_k(-tau D) V^-1 on the eigenvalues. A is then
// taken as V D V^-1 itself, so that L and its phi-functions are exactly
// consistent, whatever the decomposition's rounding. For the block L,
// phi_k(tau L) = [[I/k!, tau phi_(k+1)(-tau A)], [0, phi_k(-tau A)]], and
// the energy states (zero rows of L) see the scalars 1/k!: for them the
// method is the classical fourth-order Runge-Kutta quadrature. The stages
// are formed with the velocities in the eigenbasis, q = V^-1 omega, where
// each phi_k is a diagonal: two products with V per stage, whatever its
// number of terms (PhiSet), instead of two 3x3 matrices per term.
//
// Without the hand-over (PlantOptions::etd_hand_over = false), the
// segment where the switch would happen fails with the flag
// "ETD_FAST_FINGER" instead, for a caller that redoes the run another way.
//
// Events: located on the discrete solution as in the own ERK loop: a
// bracketed root solve in which each trial re-takes the step from its
// start with the shorter length (discrete_events.hpp).
#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "discrete_events.hpp"
#include "stage_trig.hpp"
#include "stepper.hpp"

namespace fingersmc::sim::detail {
namespace {

using State = Eigen::Matrix<double, kPaddedStates, 1>;
using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

constexpr int kPhis = 5;  // phi_0 .. phi_4
// A is recomputed when a joint has moved this far from where it was last
// computed, or the phase changed: the decomposition and the
// phi-functions cost about as much as a step, and a change of A over
// 0.002 rad leaves the error of the paper run as it is
// (docs/performance.md, "The exponential integrator").
constexpr double kRelinearizeRad = 0.002;
// The switch to the adaptive loop (above): a Coriolis rate above 60 1/s,
// about twice what a finger that tracks the paper's reference reaches, or
// above 0.02 / h, where ETDRK4's error, which grows with h * rate, would
// no longer be that of a tracking finger (docs/performance.md, "The
// exponential integrator").
constexpr double kFastRate_1_s = 60.0;
constexpr double kExplicitRateStep = 0.02;

constexpr double kInverseFactorial[kPhis + 1] = {1.0, 1.0, 0.5, 1.0 / 6.0, 1.0 / 24.0, 1.0 / 120.0};

/// 1/(j + 4)!, j = 0 .. kPhi4Terms - 1: the coefficients of phi_4's Taylor
/// series. 20 terms: for |z| < 2 the remainder is below 2^20 / 24! < 1e-17.
constexpr int kPhi4Terms = 20;
constexpr std::array<double, kPhi4Terms> phi4Coefficients() {
  std::array<double, kPhi4Terms> c{};
  double f = 24.0;  // 4!
  for (int j = 0; j < kPhi4Terms; ++j) {
    c[static_cast<std::size_t>(j)] = 1.0 / f;
    f *= static_cast<double>(j + 5);
  }
  return c;
}
constexpr std::array<double, kPhi4Terms> kPhi4Coefficients = phi4Coefficients();

/// phi_0(z) .. phi_4(z), phi_0 = exp, phi_(k+1)(z) = (phi_k(z) - 1/k!) / z.
/// For |z| < 2, where that recurrence would cancel: phi_4 by its Taylor
/// series, in Horner's form over the constant coefficients (no division:
/// a chain of divisions was most of a segment's set-up), then the others
/// downwards, phi_k = z phi_(k+1) + 1/k!, which does not cancel. Beyond,
/// the recurrence upwards from exp.
void phiFunctions(double z, double (&phi)[kPhis]) noexcept {
  if (std::abs(z) < 2.0) {
    double s = kPhi4Coefficients[kPhi4Terms - 1];
    for (int j = kPhi4Terms - 2; j >= 0; --j) s = kPhi4Coefficients[static_cast<std::size_t>(j)] + s * z;
    phi[kPhis - 1] = s;
    for (int k = kPhis - 2; k >= 0; --k) phi[k] = z * phi[k + 1] + kInverseFactorial[k];
    return;
  }
  phi[0] = std::exp(z);
  double inv_fact = 1.0;
  for (int k = 0; k + 1 < kPhis; ++k) {
    phi[k + 1] = (phi[k] - inv_fact) / z;
    inv_fact /= static_cast<double>(k + 1);
  }
}

/// The linear part of one segment: A = V diag(d) V^-1.
struct LinearPart {
  Mat3 v = Mat3::Identity(), v_inv = Mat3::Identity(), a = Mat3::Zero();
  Vec3 d = Vec3::Zero();
};

/// The phi-functions of one length tau in A's eigenbasis, phi_k(-tau A) =
/// V diag(f_k) V^-1, scaled as the stages use them. Every term of a stage
/// is s phi_k(tau L) v with the scale s = 1 for k = 0 and s = tau for k >= 1,
/// and with q = V^-1 v_omega its blocks are
///   theta:  s v_theta / k!  +  V (s tau f_(k+1) q),
///   omega:  V (s f_k q),
///   energy: s v_energy / k!  (the zero rows of L),
/// so the two factors below are all a term needs, and a stage takes two
/// products with V whatever its number of terms.
struct PhiSet {
  double tau = 0.0;
  Vec3 theta[kPhis - 1];  // s tau f_(k+1), k = 0 .. 3
  Vec3 omega[kPhis - 1];  // s f_k
};

/// The blocks of a vector of the state that the stages combine: its angles,
/// its energies and its velocities in A's eigenbasis.
struct Blocks {
  Vec3 theta, energy, q;
};

/// The options of the adaptive loop a fast finger is handed to.
PlantOptions adaptiveErk(PlantOptions o) {
  o.integrator = Integrator::erk;
  o.erk_fixed_steps_per_sample = 0;
  return o;
}

class EtdStepper final : public Stepper {
 public:
  EtdStepper(const PlantOptions& o, const PlantDynamics& dynamics)
      : dyn_(dynamics),
        steps_per_sample_(o.etd_steps_per_sample),
        hand_over_(o.etd_hand_over),
        adaptive_(makeOwnErkStepper(adaptiveErk(o), dynamics)) {
    clear();
  }

  double* state() noexcept override { return y_.data(); }

  void clear() noexcept override {
    y_.setZero();
    for (State& k : n_) k.setZero();
    for (State& u : u_) u.setZero();
    y_new_.setZero();
    first_valid_ = false;
    lin_valid_ = false;
    switched_ = false;
    too_fast_ = false;
    adaptive_->clear();
    flag_name_.clear();
  }

  void restart(const SegmentRequest& r) override {
    if (switched_) return restartAdaptive(r);
    t_ = r.t0_s;
    t0_ = r.t0_s;
    const double length = r.t_stop_s - r.t0_s;
    const JointVector<double> theta(y_[0], y_[1], y_[2]);
    const Trig<double>& trig = stage_trig_.rebase(y_.data());  // the stages' sines and cosines start here
    const Mat3 m = massMatrix(dyn_.model, trig);               // shared by the rate and A
    const double h_max = r.dt_sample_s / steps_per_sample_;
    const double rate = explicitRate(m, trig);
    too_fast_ = false;
    if (rate > kFastRate_1_s || rate * h_max > kExplicitRateStep) {
      if (!hand_over_) {  // advance() stops the run (PlantOptions::etd_hand_over)
        too_fast_ = true;
        return;
      }
      switched_ = true;  // for the rest of the run
      return restartAdaptive(r);
    }
    // Equal steps ending exactly at t_stop, none longer than dt / N.
    n_steps_ = equalSteps(length, h_max);
    h_ = length / static_cast<double>(n_steps_);
    if (!lin_valid_ || dyn_.phase != lin_phase_ ||
        (theta - lin_theta_).cwiseAbs().maxCoeff() > kRelinearizeRad) {
      linearize(m);
      lin_valid_ = true;
      lin_phase_ = dyn_.phase;
      lin_theta_ = theta;
      phi_full_.tau = 0.0;  // A changed: recompute the phi-functions
    }
    setPhis(h_);
    events_.start(r.roots);
    first_valid_ = false;
    counters_ = SegmentCounters{};
  }

  SegmentEnd advance(double t_stop_s, double& t_reached_s) override {
    if (switched_) {  // the adaptive loop integrates its copy of the state
      const SegmentEnd end = adaptive_->advance(t_stop_s, t_reached_s);
      std::copy(adaptive_->state(), adaptive_->state() + dyn_.n, y_.data());
      return end;
    }
    if (too_fast_) return fail(t_reached_s, "ETD_FAST_FINGER");
    double g_start[kRoots] = {0.0, 0.0};
    if (events_.watching()) dyn_.roots(y_.data(), g_start);
    for (long i = 0; i < n_steps_; ++i) {
      const double t_end = i + 1 == n_steps_ ? t_stop_s : t0_ + static_cast<double>(i + 1) * h_;
      // Every step is h_ long (one set of phi-functions per segment); the
      // clock ends exactly on t_stop, a difference of rounding only.
      const double h = h_;
      if (!ensureFirstStage() || !step(h, y_new_)) return fail(t_reached_s, "ETD_RHSFUNC_FAIL");
      double g_end[kRoots];
      if (events_.crossedInStep(dyn_, y_new_.data(), g_start, g_end))
        return locate(h, g_start, g_end, t_reached_s);
      acceptStep(h, t_end);
    }
    t_reached_s = t_;
    return SegmentEnd::reached;
  }

  double internalTime() override { return switched_ ? adaptive_->internalTime() : t_; }
  void rootsFound(int (&found)[kRoots]) override {
    if (switched_) return adaptive_->rootsFound(found);
    events_.found(found);
  }
  SegmentCounters counters() override {
    if (!switched_) return counters_;
    SegmentCounters c = adaptive_->counters();
    c.adaptive_after_fast = true;
    return c;
  }
  const char* name() const noexcept override {
    return switched_ ? "adaptive Dormand-Prince ERK (ETD's, after a fast segment)"
                     : "fixed-step exponential ETDRK4";
  }
  std::string flagName() const override { return switched_ ? adaptive_->flagName() : flag_name_; }
  const std::string& lastError() const noexcept override { return none_; }
  const std::string& lastWarning() const noexcept override { return none_; }

 private:
  void restartAdaptive(const SegmentRequest& r) {
    std::copy(y_.data(), y_.data() + dyn_.n, adaptive_->state());
    adaptive_->restart(r);
  }

  SegmentEnd fail(double& t_reached_s, const char* flag) {
    flag_name_ = flag;
    t_reached_s = t_;
    return SegmentEnd::failed;
  }

  /// A bound of the rate of the part the method takes explicitly, at the
  /// segment's start: the Coriolis and centrifugal torques' Jacobian in
  /// th', M^-1 d(N(th, th') th')/dth' = 2 M^-1 N(th, th') in the infinity
  /// norm (N the Coriolis matrix, linear in th'). On a finger that tracks
  /// its reference it is 1 % of the viscous rate; on one that flails after
  /// losing the track (hundreds of rad/s) it exceeds it.
  double explicitRate(const Mat3& mass, const RelativeTrig<double>& trig) const noexcept {
    const JointVector<double> omega(y_[3], y_[4], y_[5]);
    const Ldlt3<double> m(mass);
    const Mat3 c = coriolisMatrix(dyn_.model, trig, omega);
    Mat3 j;
    for (int col = 0; col < 3; ++col) j.col(col) = m.solve(JointVector<double>(c.col(col)));
    return 2.0 * j.cwiseAbs().rowwise().sum().maxCoeff();
  }

  /// A of the segment's start (mass matrix `mass`) and phase, and its
  /// eigen-decomposition. The triangular factor comes from the unrolled
  /// LDL^T, M = L_u D L_u^T, so L = L_u D^1/2 and L^-1 = D^-1/2 L_u^-1 in
  /// closed form (Eigen's triangular solves take a generic, dynamic-size
  /// kernel for these 3x3 products).
  void linearize(Mat3 m) {
    Vec3 b = dyn_.model.params().viscous_Nms;
    if (dyn_.phase == PipPhase::stuck) {  // the PIP is held: free joints only
      m.row(1).setZero();
      m.col(1).setZero();
      m(1, 1) = 1.0;
      b(1) = 0.0;
    }
    const Ldlt3<double> f(m);
    Mat3 lu_inv;
    lu_inv << 1.0, 0.0, 0.0,  //
        -f.l21, 1.0, 0.0,     //
        f.l21 * f.l32 - f.l31, -f.l32, 1.0;
    const Vec3 sqrt_d(std::sqrt(f.d1), std::sqrt(f.d2), std::sqrt(f.d3));
    const Mat3 l_inv = sqrt_d.cwiseInverse().asDiagonal() * lu_inv;
    Mat3 l_t;                                                // L^T = D^1/2 L_u^T
    l_t << sqrt_d(0), sqrt_d(0) * f.l21, sqrt_d(0) * f.l31,  //
        0.0, sqrt_d(1), sqrt_d(1) * f.l32,                   //
        0.0, 0.0, sqrt_d(2);
    // K = L^-1 B L^-T, symmetric positive semi-definite.
    Mat3 k = l_inv * b.asDiagonal() * l_inv.transpose();
    k = 0.5 * (k + k.transpose()).eval();
    Eigen::SelfAdjointEigenSolver<Mat3> es;
    es.computeDirect(k);
    lin_.d = es.eigenvalues().cwiseMax(0.0);
    lin_.v = l_inv.transpose() * es.eigenvectors();
    lin_.v_inv = es.eigenvectors().transpose() * l_t;
    lin_.a = lin_.v * lin_.d.asDiagonal() * lin_.v_inv;
  }

  void phiSet(double tau, PhiSet& out) const noexcept {
    out.tau = tau;
    double phi[3][kPhis];
    for (int i = 0; i < 3; ++i) phiFunctions(-tau * lin_.d[i], phi[i]);
    for (int k = 0; k + 1 < kPhis; ++k) {
      const double scale = k == 0 ? 1.0 : tau;
      out.theta[k] = scale * tau * Vec3(phi[0][k + 1], phi[1][k + 1], phi[2][k + 1]);
      out.omega[k] = scale * Vec3(phi[0][k], phi[1][k], phi[2][k]);
    }
  }

  void setPhis(double h) noexcept {
    if (h == phi_full_.tau) return;
    phiSet(h, phi_full_);
    phiSet(0.5 * h, phi_half_);
  }

  Blocks blocks(const State& v) const noexcept {
    return {v.segment<3>(0), v.segment<3>(6), lin_.v_inv * v.segment<3>(3)};
  }

  /// A stage's state from its blocks: the direct parts of theta and the
  /// energies, and the eigenbasis sums of theta and omega.
  void assemble(const Vec3& theta, const Vec3& energy, const Vec3& theta_modal, const Vec3& omega_modal,
                State& out) const noexcept {
    out.segment<3>(0) = theta + lin_.v * theta_modal;
    out.segment<3>(3) = lin_.v * omega_modal;
    out.segment<3>(6) = energy;
  }

  /// N(y) = f(y) - L y into out; false if the right-hand side failed.
  bool nonlinear(const State& y, State& out) {
    ++counters_.rhs_evals;
    // The stages stay within a sample's motion of the segment's start.
    if (dyn_.rhs(y.data(), out.data(), stage_trig_.at(y.data())) != 0) return false;
    out.segment<3>(0) -= y.segment<3>(3);
    out.segment<3>(3) += lin_.a * y.segment<3>(3);
    return true;
  }

  bool ensureFirstStage() {
    if (!first_valid_) first_valid_ = nonlinear(y_, n_[0]);
    return first_valid_;
  }

  void acceptStep(double h, double t_end) {
    ++counters_.steps;
    counters_.last_step_s = h;
    y_ = y_new_;
    t_ = t_end;
    first_valid_ = false;  // N at the new state: the next step's first stage
  }

  /// One ETDRK4 step of length h from y_ (n_[0] = N(y_) given) into out,
  /// by the blocks of PhiSet: a term s phi_k(tau L) v adds s v / k! to the
  /// direct parts, theta[k] q and omega[k] q to the eigenbasis sums.
  bool step(double h, State& out) {
    setPhis(h);
    const PhiSet& p = phi_half_;
    const double hh = 0.5 * h;
    const Blocks y = blocks(y_);
    Blocks n[4];
    n[0] = blocks(n_[0]);
    // a = phi_0(h/2 L) y + h/2 phi_1(h/2 L) N(y)
    const Vec3 y_theta = p.theta[0].cwiseProduct(y.q), y_omega = p.omega[0].cwiseProduct(y.q);  // shared by b
    Vec3 a_omega = y_omega + p.omega[1].cwiseProduct(n[0].q);
    assemble(y.theta + hh * n[0].theta, y.energy + hh * n[0].energy,
             y_theta + p.theta[1].cwiseProduct(n[0].q), a_omega, u_[0]);
    if (!nonlinear(u_[0], n_[1])) return false;
    n[1] = blocks(n_[1]);
    // b = phi_0(h/2 L) y + h/2 phi_1(h/2 L) N(a)
    assemble(y.theta + hh * n[1].theta, y.energy + hh * n[1].energy,
             y_theta + p.theta[1].cwiseProduct(n[1].q), y_omega + p.omega[1].cwiseProduct(n[1].q), u_[1]);
    if (!nonlinear(u_[1], n_[2])) return false;
    n[2] = blocks(n_[2]);
    // c = phi_0(h/2 L) a + h/2 phi_1(h/2 L) (2 N(b) - N(y)); a's q is
    // a_omega, the eigenbasis sum its velocities are V times.
    const Vec3 m_theta = 2.0 * n[2].theta - n[0].theta, m_q = 2.0 * n[2].q - n[0].q;
    assemble(u_[0].segment<3>(0) + hh * m_theta, u_[0].segment<3>(6) + hh * (2.0 * n[2].energy - n[0].energy),
             p.theta[0].cwiseProduct(a_omega) + p.theta[1].cwiseProduct(m_q),
             p.omega[0].cwiseProduct(a_omega) + p.omega[1].cwiseProduct(m_q), u_[2]);
    if (!nonlinear(u_[2], n_[3])) return false;
    n[3] = blocks(n_[3]);
    // y+ = phi_0(hL) y + h [phi_1 N(y) + phi_2 (-3 N(y) + 2 N(a) + 2 N(b) - N(c))
    //                       + phi_3 4 (N(y) - N(a) - N(b) + N(c))]
    const PhiSet& f = phi_full_;
    auto p2 = [&n](const Vec3 Blocks::*b) { return -3.0 * n[0].*b + 2.0 * (n[1].*b + n[2].*b) - n[3].*b; };
    auto p3 = [&n](const Vec3 Blocks::*b) { return 4.0 * (n[0].*b - n[1].*b - n[2].*b + n[3].*b); };
    const Vec3 q2 = p2(&Blocks::q), q3 = p3(&Blocks::q);
    assemble(y.theta + h * (n[0].theta + 0.5 * p2(&Blocks::theta) + (1.0 / 6.0) * p3(&Blocks::theta)),
             y.energy + h * (n[0].energy + 0.5 * p2(&Blocks::energy) + (1.0 / 6.0) * p3(&Blocks::energy)),
             f.theta[0].cwiseProduct(y.q) + f.theta[1].cwiseProduct(n[0].q) + f.theta[2].cwiseProduct(q2) +
                 f.theta[3].cwiseProduct(q3),
             f.omega[0].cwiseProduct(y.q) + f.omega[1].cwiseProduct(n[0].q) + f.omega[2].cwiseProduct(q2) +
                 f.omega[3].cwiseProduct(q3),
             out);
    return true;
  }

  /// The event in the step of length h from y_ that crossed (g0, g1: the
  /// root functions at its ends); the state is left just past it.
  SegmentEnd locate(double h, const double* g0, const double* g1, double& t_reached_s) {
    const double s_event = events_.locate(dyn_, h, t_ + h, g0, g1, [this](double s) {
      return step(s, y_new_) ? y_new_.data() : static_cast<const double*>(nullptr);
    });
    if (std::isnan(s_event)) return fail(t_reached_s, "ETD_RHSFUNC_FAIL");
    acceptStep(s_event, t_ + s_event);  // the plant restarts here: restart() sets the phi-functions again
    t_reached_s = t_;
    return SegmentEnd::root;
  }

  const PlantDynamics& dyn_;
  int steps_per_sample_;
  bool hand_over_;         // PlantOptions::etd_hand_over
  bool too_fast_ = false;  // without hand_over_: the segment to refuse
  State y_ = State::Zero();
  State y_new_ = State::Zero();
  State n_[4];  // N at the stage arguments y, a, b, c
  State u_[3];  // the stage arguments a, b, c
  bool first_valid_ = false;
  double t_ = 0.0, t0_ = 0.0, h_ = 0.0;
  long n_steps_ = 0;
  LinearPart lin_;
  bool lin_valid_ = false;
  PipPhase lin_phase_ = PipPhase::no_fault;
  JointVector<double> lin_theta_ = JointVector<double>::Zero();
  StageTrig stage_trig_;  // based at the segment's start

  PhiSet phi_full_, phi_half_;
  std::unique_ptr<Stepper> adaptive_;  // the run's stepper once switched_
  bool switched_ = false;
  DiscreteEvents events_;
  SegmentCounters counters_{};
  std::string flag_name_;
  std::string none_;
};

}  // namespace

std::unique_ptr<Stepper> makeEtdStepper(const PlantOptions& o, const PlantDynamics& dynamics) {
  return std::make_unique<EtdStepper>(o, dynamics);
}

}  // namespace fingersmc::sim::detail
