// SPDX-License-Identifier: BSD-3-Clause
// Every template of the core instantiated for float and double in one file
// (Sophus' habit: a float-only breakage, or a float warning under
// -Wconversion -Wdouble-promotion -Werror, shows at once), and float
// results compared with double ones at random states.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "fingersmc/dynamics.hpp"
#include "fingersmc/kinematics.hpp"
#include "fingersmc/sliding_mode.hpp"
#include "fingersmc/tendons.hpp"

// ---- explicit instantiation of every class and function, both scalars ----
#define FINGERSMC_INSTANTIATE(S)                                                                             \
  template struct fingersmc::Params<S>;                                                                      \
  template class fingersmc::Model<S>;                                                                        \
  template struct fingersmc::Trig<S>;                                                                        \
  template struct fingersmc::RelativeTrig<S>;                                                                \
  template struct fingersmc::Ldlt3<S>;                                                                       \
  template struct fingersmc::TendonMap<S>;                                                                   \
  template struct fingersmc::AllocationOptions<S>;                                                           \
  template struct fingersmc::TendonForces<S>;                                                                \
  template struct fingersmc::JointState<S>;                                                                  \
  template struct fingersmc::ReferenceSample<S>;                                                             \
  template class fingersmc::SlidingModeController<S>;                                                        \
  template S fingersmc::tendonLeverArm<S>(const Params<S>&, int);                                            \
  template fingersmc::ValidationReport fingersmc::validate<S>(const Params<S>&);                             \
  template fingersmc::ValidationReport fingersmc::validate<S>(const AllocationOptions<S>&);                  \
  template fingersmc::FingerPoints<S> fingersmc::jointPositions<S>(const Model<S>&, const Trig<S>&);         \
  template fingersmc::Vector2<S> fingersmc::fingertipPosition<S>(const Model<S>&, const Trig<S>&);           \
  template fingersmc::Vector2<S> fingersmc::linkPoint<S>(const Model<S>&, const Trig<S>&, int, S, S);        \
  template fingersmc::PointJacobian<S> fingersmc::linkPointJacobian<S>(const Model<S>&, const Trig<S>&, int, \
                                                                       S, S);                                \
  template fingersmc::Vector2<S> fingersmc::centreOfMass<S>(const Model<S>&, const Trig<S>&, int);           \
  template fingersmc::Vector2<S> fingersmc::flexorAttachment<S>(const Model<S>&, const Trig<S>&, int);       \
  template fingersmc::Vector2<S> fingersmc::extensorAttachment<S>(const Model<S>&, const Trig<S>&, int);     \
  template fingersmc::PointJacobian<S> fingersmc::fingertipJacobian<S>(const Model<S>&, const Trig<S>&);     \
  template fingersmc::PointJacobian<S> fingersmc::centreOfMassJacobian<S>(const Model<S>&, const Trig<S>&,   \
                                                                          int);                              \
  template fingersmc::PointJacobian<S> fingersmc::flexorAttachmentJacobian<S>(const Model<S>&,               \
                                                                              const Trig<S>&, int);          \
  template fingersmc::PointJacobian<S> fingersmc::extensorAttachmentJacobian<S>(const Model<S>&,             \
                                                                                const Trig<S>&, int);        \
  template fingersmc::JointMatrix<S> fingersmc::massMatrix<S>(const Model<S>&,                               \
                                                              const fingersmc::RelativeTrig<S>&);            \
  template fingersmc::JointVector<S> fingersmc::coriolisCentrifugal<S>(                                      \
      const Model<S>&, const fingersmc::RelativeTrig<S>&, const JointVector<S>&);                            \
  template fingersmc::JointVector<S> fingersmc::viscousFriction<S>(const Model<S>&, const JointVector<S>&);  \
  template fingersmc::JointVector<S> fingersmc::coriolisVector<S>(                                           \
      const Model<S>&, const fingersmc::RelativeTrig<S>&, const JointVector<S>&);                            \
  template fingersmc::JointMatrix<S> fingersmc::coriolisMatrix<S>(                                           \
      const Model<S>&, const fingersmc::RelativeTrig<S>&, const JointVector<S>&);                            \
  template fingersmc::JointVector<S> fingersmc::gravityVector<S>(const Model<S>&, const Trig<S>&);           \
  template fingersmc::DynamicsTerms<S> fingersmc::dynamicsTerms<S>(const Model<S>&, const Trig<S>&,          \
                                                                   const JointVector<S>&);                   \
  template fingersmc::JointVector<S> fingersmc::forwardDynamics<S>(                                          \
      const Model<S>&, const JointVector<S>&, const JointVector<S>&, const JointVector<S>&,                  \
      const JointVector<S>&);                                                                                \
  template fingersmc::JointVector<S> fingersmc::inverseDynamics<S>(                                          \
      const Model<S>&, const JointVector<S>&, const JointVector<S>&, const JointVector<S>&,                  \
      const JointVector<S>&);                                                                                \
  template S fingersmc::kineticEnergy<S>(const Model<S>&, const JointVector<S>&, const JointVector<S>&);     \
  template S fingersmc::potentialEnergy<S>(const Model<S>&, const JointVector<S>&);                          \
  template fingersmc::JointVector<S> fingersmc::solveSpd3<S>(const JointMatrix<S>&, const JointVector<S>&);  \
  template fingersmc::TendonMap<S> fingersmc::tendonMap<S>(const Model<S>&,                                  \
                                                           const fingersmc::RelativeTrig<S>&);               \
  template fingersmc::JointVector<S> fingersmc::flexorForcesAppendixB<S>(                                    \
      const Params<S>&, const JointVector<S>&, const JointVector<S>&);                                       \
  template fingersmc::JointVector<S> fingersmc::extensorForcesAppendixB<S>(                                  \
      const Params<S>&, const JointVector<S>&, const JointVector<S>&);                                       \
  template fingersmc::Status fingersmc::allocateTendonForces<S>(                                             \
      const TendonMap<S>&, const JointVector<S>&, const AllocationOptions<S>&, TendonForces<S>&);

namespace fingersmc {
FINGERSMC_INSTANTIATE(float)
FINGERSMC_INSTANTIATE(double)
}  // namespace fingersmc

namespace {

using fingersmc::JointVector;
using fingersmc::Model;
using fingersmc::Trig;
using VecD = JointVector<double>;
using VecF = JointVector<float>;

constexpr double kPi = 3.14159265358979323846;

/// Largest relative difference of a float result from the double one,
/// relative to the double result's norm (entries near zero are judged on
/// the scale of the whole result, not on their own).
template <class A, class B>
double relDiff(const A& f, const B& d) {
  const auto fd = f.template cast<double>();
  const double n = d.norm();
  return n == 0.0 ? fd.norm() : (fd - d).norm() / n;
}
double relDiff(float f, double d) { return std::abs(static_cast<double>(f) - d) / std::abs(d); }

/// Tracks the largest difference seen per quantity.
struct Worst {
  double positions = 0, jacobians = 0, mass = 0, coriolis = 0, coriolis_matrix = 0, gravity = 0, forward = 0,
         inverse = 0, energy = 0, tendon_map = 0, appendix_b = 0, allocation = 0, spd = 0, controller = 0;
};

/// One random state, drawn in float and widened to double, so both scalar
/// types see the same numbers and the comparison measures the float
/// arithmetic alone.
struct Inputs {
  VecF thf, omf, alf, uf;
  VecD th, om, al, u;
};

// The comparisons of the test case below, by part of the core; each widens
// the worst differences seen so far.
void compareKinematics(const Model<double>& md, const Model<float>& mf, const Inputs& in, Worst& w) {
  const Trig<double> td(in.th);
  const Trig<float> tf(in.thf);
  const auto pd = fingersmc::jointPositions(md, td);
  const auto pf = fingersmc::jointPositions(mf, tf);
  w.positions =
      std::max({w.positions, relDiff(pf.pip, pd.pip), relDiff(pf.dip, pd.dip), relDiff(pf.tip, pd.tip),
                relDiff(fingersmc::fingertipPosition(mf, tf), fingersmc::fingertipPosition(md, td))});
  for (int i = 0; i < 3; ++i) {
    w.positions = std::max(
        {w.positions, relDiff(fingersmc::centreOfMass(mf, tf, i), fingersmc::centreOfMass(md, td, i)),
         relDiff(fingersmc::flexorAttachment(mf, tf, i), fingersmc::flexorAttachment(md, td, i)),
         relDiff(fingersmc::extensorAttachment(mf, tf, i), fingersmc::extensorAttachment(md, td, i)),
         relDiff(fingersmc::linkPoint(mf, tf, i, 0.005f, -0.001f),
                 fingersmc::linkPoint(md, td, i, double(0.005f), double(-0.001f)))});
    w.jacobians = std::max(
        {w.jacobians,
         relDiff(fingersmc::centreOfMassJacobian(mf, tf, i), fingersmc::centreOfMassJacobian(md, td, i)),
         relDiff(fingersmc::flexorAttachmentJacobian(mf, tf, i),
                 fingersmc::flexorAttachmentJacobian(md, td, i)),
         relDiff(fingersmc::extensorAttachmentJacobian(mf, tf, i),
                 fingersmc::extensorAttachmentJacobian(md, td, i)),
         relDiff(fingersmc::linkPointJacobian(mf, tf, i, 0.005f, -0.001f),
                 fingersmc::linkPointJacobian(md, td, i, double(0.005f), double(-0.001f)))});
  }
  w.jacobians = std::max(w.jacobians,
                         relDiff(fingersmc::fingertipJacobian(mf, tf), fingersmc::fingertipJacobian(md, td)));
}

void compareDynamics(const Model<double>& md, const Model<float>& mf, const Inputs& in, Worst& w) {
  const Trig<double> td(in.th);
  const Trig<float> tf(in.thf);
  const VecD &th = in.th, &om = in.om, &al = in.al, &u = in.u;
  const VecF &thf = in.thf, &omf = in.omf, &alf = in.alf, &uf = in.uf;
  w.mass = std::max(w.mass, relDiff(fingersmc::massMatrix(mf, tf), fingersmc::massMatrix(md, td)));
  w.coriolis = std::max(
      {w.coriolis,
       relDiff(fingersmc::coriolisCentrifugal(mf, tf, omf), fingersmc::coriolisCentrifugal(md, td, om)),
       relDiff(fingersmc::coriolisVector(mf, tf, omf), fingersmc::coriolisVector(md, td, om)),
       relDiff(fingersmc::viscousFriction(mf, omf), fingersmc::viscousFriction(md, om))});
  w.coriolis_matrix = std::max(w.coriolis_matrix, relDiff(fingersmc::coriolisMatrix(mf, tf, omf),
                                                          fingersmc::coriolisMatrix(md, td, om)));
  w.gravity =
      std::max(w.gravity, relDiff(fingersmc::gravityVector(mf, tf), fingersmc::gravityVector(md, td)));
  const auto dtf = fingersmc::dynamicsTerms(mf, tf, omf);
  const auto dtd = fingersmc::dynamicsTerms(md, td, om);
  w.mass = std::max(w.mass, relDiff(dtf.M, dtd.M));
  w.coriolis = std::max(w.coriolis, relDiff(dtf.C, dtd.C));
  w.gravity = std::max(w.gravity, relDiff(dtf.G, dtd.G));
  w.forward = std::max(w.forward, relDiff(fingersmc::forwardDynamics(mf, thf, omf, uf),
                                          fingersmc::forwardDynamics(md, th, om, u)));
  w.inverse = std::max(w.inverse, relDiff(fingersmc::inverseDynamics(mf, thf, omf, alf),
                                          fingersmc::inverseDynamics(md, th, om, al)));
  w.energy = std::max(
      {w.energy, relDiff(fingersmc::kineticEnergy(mf, thf, omf), fingersmc::kineticEnergy(md, th, om)),
       // V is judged on the scale of g times the first moments (it crosses zero).
       std::abs(double(fingersmc::potentialEnergy(mf, thf)) - fingersmc::potentialEnergy(md, th)) / 3.7e-3});
}

void compareTendons(const Model<double>& md, const Model<float>& mf, const Inputs& in, Worst& w) {
  const Trig<double> td(in.th);
  const Trig<float> tf(in.thf);
  const VecD &th = in.th, &u = in.u;
  const VecF &thf = in.thf, &uf = in.uf;
  const auto Rf = fingersmc::tendonMap(mf, tf);
  const auto Rd = fingersmc::tendonMap(md, td);
  w.tendon_map = std::max({w.tendon_map, relDiff(Rf.flexor, Rd.flexor), relDiff(Rf.extensor, Rd.extensor)});
  w.appendix_b = std::max({w.appendix_b,
                           relDiff(fingersmc::flexorForcesAppendixB(mf.params(), thf, uf),
                                   fingersmc::flexorForcesAppendixB(md.params(), th, u)),
                           relDiff(fingersmc::extensorForcesAppendixB(mf.params(), thf, uf),
                                   fingersmc::extensorForcesAppendixB(md.params(), th, u))});
  fingersmc::TendonForces<float> ff;
  fingersmc::TendonForces<double> fd;
  REQUIRE(fingersmc::allocateTendonForces(Rf, uf, fingersmc::AllocationOptions<float>{}, ff) ==
          fingersmc::Status::ok);
  REQUIRE(fingersmc::allocateTendonForces(Rd, u, fingersmc::AllocationOptions<double>{}, fd) ==
          fingersmc::Status::ok);
  // Judged on the scale of all six forces (a force near zero may switch
  // between the flexor and the extensor by round-off).
  const double fscale = fd.flexor.norm() + fd.extensor.norm();
  w.allocation = std::max(w.allocation, ((ff.flexor.cast<double>() - fd.flexor).norm() +
                                         (ff.extensor.cast<double>() - fd.extensor).norm()) /
                                            fscale);
  w.allocation = std::max(w.allocation, relDiff(Rf.jointTorques(ff), Rd.jointTorques(fd)));
}

void compareSpdSolve(const Model<double>& md, const Model<float>& mf, const Inputs& in, Worst& w) {
  const Trig<double> td(in.th);
  const Trig<float> tf(in.thf);
  const VecD& u = in.u;
  const VecF& uf = in.uf;
  const auto Mf = fingersmc::massMatrix(mf, tf);
  const auto Md = fingersmc::massMatrix(md, td);
  // The solve in float of the float-rounded M against double of the same
  // (rounded) matrix: the solver's own float error.
  const fingersmc::JointMatrix<double> Mr = Mf.cast<double>();
  w.spd = std::max({w.spd, relDiff(fingersmc::solveSpd3(Mf, uf), fingersmc::solveSpd3(Mr, u)),
                    relDiff(fingersmc::Ldlt3<float>(Mf).inverse(), fingersmc::Ldlt3<double>(Mr).inverse())});
  (void)Md;
}

/// The controller over 200 samples of a moving reference, from the same
/// state: the largest relative difference of u.
double controllerDifference() {
  double worst = 0.0;
  fingersmc::SlidingModeController<double> cd;
  fingersmc::SlidingModeController<float> cf{fingersmc::SlidingModeController<float>::Options{}};
  REQUIRE(fingersmc::SlidingModeController<float>::validate(cf.options()).ok());
  fingersmc::JointState<double> xd;
  fingersmc::ReferenceSample<double> rd;
  xd.theta = VecD(0.2, 0.3, 0.1);
  cd.reset(xd.theta);
  cf.reset(xd.theta.cast<float>());
  for (int k = 0; k < 200; ++k) {
    const double t = 1e-3 * k;
    rd.theta = VecD(0.2 + 0.5 * t, 0.3 + t, 0.1 + 0.3 * t);
    rd.omega = VecD(0.5, 1.0, 0.3);
    xd.theta = VecD(0.2 + 0.45 * t, 0.3 + 0.9 * t, 0.1 + 0.31 * t);
    xd.omega = VecD(0.45, 0.9, 0.31);
    fingersmc::TendonForces<double> fd;
    fingersmc::TendonForces<float> ff;
    const VecD ud = cd.step(xd, rd, fd);
    const VecF uf = cf.step(xd.cast<float>(), rd.cast<float>(), ff);
    worst = std::max(worst, relDiff(uf, ud));
  }
  return worst;
}

}  // namespace

TEST_CASE("float results agree with double within stated tolerances") {
  const Model<double> md;
  const Model<float> mf = md.cast<float>();
  std::mt19937 rng(5u);
  std::uniform_real_distribution<double> ang(-0.5, 2.2), rate(-10, 10), acc(-300, 300), torque(-5e-3, 5e-3);
  Worst w;
  for (int n = 0; n < 2000; ++n) {
    Inputs in;
    in.thf = VecD(ang(rng), ang(rng), ang(rng)).cast<float>();
    in.omf = VecD(rate(rng), rate(rng), rate(rng)).cast<float>();
    in.alf = VecD(acc(rng), acc(rng), acc(rng)).cast<float>();
    in.uf = VecD(torque(rng), torque(rng), torque(rng)).cast<float>();
    in.th = in.thf.cast<double>();
    in.om = in.omf.cast<double>();
    in.al = in.alf.cast<double>();
    in.u = in.uf.cast<double>();
    compareKinematics(md, mf, in, w);
    compareDynamics(md, mf, in, w);
    compareTendons(md, mf, in, w);
    compareSpdSolve(md, mf, in, w);
  }
  w.controller = controllerDifference();
  // Tolerances: about 10 times the worst case measured over these 2000
  // states (float epsilon is 1.2e-7; measured values in brackets).
  // Positions, Jacobians, M, N and R are sums of a few rounded products of
  // rounded sines [2.6e-7 .. 3.4e-7]; C, the energies [5e-7] and G [3e-6,
  // relative to |G|, which nearly vanishes in some poses] add cancellations;
  // the solves multiply by cond(M) or cond(R) [spd 9e-7, forward 1.7e-6,
  // allocation 3.6e-6, Appendix B 6.3e-6]; inverse dynamics sums terms of
  // either sign [3.7e-6]; the controller amplifies the rounded tracking
  // error through M Gamma Lambda [1.4e-6].
  INFO("worst relative float/double differences: positions "
       << w.positions << ", jacobians " << w.jacobians << ", M " << w.mass << ", C " << w.coriolis << ", N "
       << w.coriolis_matrix << ", G " << w.gravity << ", forward " << w.forward << ", inverse " << w.inverse
       << ", energy " << w.energy << ", R " << w.tendon_map << ", appendix B " << w.appendix_b
       << ", allocation " << w.allocation << ", spd " << w.spd << ", controller " << w.controller);
  CHECK(w.positions < 3e-6);
  CHECK(w.jacobians < 3e-6);
  CHECK(w.mass < 3e-6);
  CHECK(w.coriolis < 5e-6);
  CHECK(w.coriolis_matrix < 3e-6);
  CHECK(w.gravity < 3e-5);
  CHECK(w.forward < 2e-5);
  CHECK(w.inverse < 4e-5);
  CHECK(w.energy < 5e-6);
  CHECK(w.tendon_map < 3e-6);
  CHECK(w.appendix_b < 6e-5);
  CHECK(w.allocation < 4e-5);
  CHECK(w.spd < 1e-5);
  CHECK(w.controller < 1.5e-5);
}

TEST_CASE("float validation flags the same fields as double") {
  fingersmc::Params<double> p;
  p.mass_kg(1) = 0;
  p.com_m(2) = 1.0;
  p.tendon_angle_rad(0) = std::numeric_limits<double>::quiet_NaN();
  const auto rd = fingersmc::validate(p);
  const auto rf = fingersmc::validate(p.cast<float>());
  REQUIRE(rd.total() == 3);
  REQUIRE(rf.total() == 3);
  for (int i = 0; i < 3; ++i) {
    CHECK(std::string(rf[i].field) == rd[i].field);
    CHECK(rf[i].index == rd[i].index);
  }
  (void)kPi;
}

TEST_CASE("a state and a reference sample cast entry by entry, every field") {
  // Nine distinct values, none a float, so a field left out or swapped in
  // cast() shows.
  fingersmc::JointState<double> x;
  fingersmc::ReferenceSample<double> r;
  for (int i = 0; i < 3; ++i) {
    x.theta(i) = 0.1 + 0.01 * i;
    x.omega(i) = -0.2 - 0.01 * i;
    r.theta(i) = 0.3 + 0.01 * i;
    r.omega(i) = -0.4 - 0.01 * i;
    r.alpha(i) = 0.5 + 0.01 * i;
  }
  const fingersmc::JointState<float> xf = x.cast<float>();
  const fingersmc::ReferenceSample<float> rf = r.cast<float>();
  for (int i = 0; i < 3; ++i) {
    CHECK(xf.theta(i) == static_cast<float>(x.theta(i)));
    CHECK(xf.omega(i) == static_cast<float>(x.omega(i)));
    CHECK(rf.theta(i) == static_cast<float>(r.theta(i)));
    CHECK(rf.omega(i) == static_cast<float>(r.omega(i)));
    CHECK(rf.alpha(i) == static_cast<float>(r.alpha(i)));
  }
  // Widening back is exact.
  CHECK(xf.cast<double>().theta == xf.theta.cast<double>());
  CHECK(rf.cast<double>().alpha == rf.alpha.cast<double>());
}
