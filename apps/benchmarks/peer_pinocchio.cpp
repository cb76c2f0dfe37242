// SPDX-License-Identifier: BSD-3-Clause
// Pinocchio on the finger: three revolute joints about z (spec 1), each
// link's mass, centre of mass on its axis and inertia about its centre of
// mass (spec 2), gravity in the plane. Pinocchio has no joint damping in
// rnea/aba, so the viscous torque b th' (spec 3, part of fingersmc's C) is
// added to its nonlinear effects and taken from the torque given to aba.
#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "input_pool.hpp"
#include "peer.hpp"

namespace fingersmc::bench {
namespace {

struct PinocchioState {
  pinocchio::Model model;
  std::unique_ptr<pinocchio::Data> data;
  Eigen::Vector3d viscous_Nms;
};

PinocchioState& pin() {
  static PinocchioState s;
  return s;
}

bool build(const Model<double>& fm, std::string& why) {
  const Params<double>& p = fm.params();
  PinocchioState& s = pin();
  s.model = pinocchio::Model();
  pinocchio::JointIndex parent = 0;
  for (int i = 0; i < kJoints; ++i) {
    pinocchio::SE3 placement = pinocchio::SE3::Identity();
    placement.translation() << (i == 0 ? 0.0 : p.length_m(i - 1)), 0.0, 0.0;
    const pinocchio::JointIndex j =
        s.model.addJoint(parent, pinocchio::JointModelRZ(), placement, "joint" + std::to_string(i + 1));
    // Only I_zz matters for rotations about z; a valid isotropic inertia.
    s.model.appendBodyToJoint(j,
                              pinocchio::Inertia(p.mass_kg(i), Eigen::Vector3d(p.com_m(i), 0.0, 0.0),
                                                 Eigen::Matrix3d::Identity() * p.inertia_kgm2(i)),
                              pinocchio::SE3::Identity());
    parent = j;
  }
  s.model.gravity.linear(Eigen::Vector3d(p.gravity_mps2.x(), p.gravity_mps2.y(), 0.0));
  s.data = std::make_unique<pinocchio::Data>(s.model);
  s.viscous_Nms = p.viscous_Nms;
  if (s.model.nq != kJoints || s.model.nv != kJoints) {
    why = "the Pinocchio model does not have three degrees of freedom";
    return false;
  }
  return true;
}

PeerTerms terms(const JointVector<double>& th, const JointVector<double>& om, const JointVector<double>& u) {
  PinocchioState& s = pin();
  pinocchio::Data& d = *s.data;
  PeerTerms t;
  pinocchio::crba(s.model, d, th);
  d.M.triangularView<Eigen::StrictlyLower>() = d.M.transpose().triangularView<Eigen::StrictlyLower>();
  t.M = d.M;
  t.G = pinocchio::computeGeneralizedGravity(s.model, d, th);
  t.C = pinocchio::nonLinearEffects(s.model, d, th, om) - t.G + s.viscous_Nms.cwiseProduct(om);
  const Eigen::Vector3d tau = u - s.viscous_Nms.cwiseProduct(om);
  t.dd = pinocchio::aba(s.model, d, th, om, tau);
  return t;
}

void BM_pinocchio_crba(benchmark::State& st) {
  PinocchioState& s = pin();
  const auto pool = makeInputPool<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(pinocchio::crba(s.model, *s.data, pool[i++ & kPoolMask].state.theta).data());
    benchmark::ClobberMemory();
  }
}

void BM_pinocchio_nonLinearEffects(benchmark::State& st) {
  PinocchioState& s = pin();
  const auto pool = makeInputPool<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<double>& x = pool[i++ & kPoolMask];
    benchmark::DoNotOptimize(
        pinocchio::nonLinearEffects(s.model, *s.data, x.state.theta, x.state.omega).data());
    benchmark::ClobberMemory();
  }
}

void BM_pinocchio_rnea(benchmark::State& st) {
  PinocchioState& s = pin();
  const auto pool = makeInputPool<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<double>& x = pool[i++ & kPoolMask];
    benchmark::DoNotOptimize(
        pinocchio::rnea(s.model, *s.data, x.state.theta, x.state.omega, x.ref.alpha).data());
    benchmark::ClobberMemory();
  }
}

void BM_pinocchio_aba(benchmark::State& st) {
  PinocchioState& s = pin();
  const auto pool = makeInputPool<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<double>& x = pool[i++ & kPoolMask];
    benchmark::DoNotOptimize(pinocchio::aba(s.model, *s.data, x.state.theta, x.state.omega, x.u_Nm).data());
    benchmark::ClobberMemory();
  }
}

void registerBenchmarks() {
  benchmark::RegisterBenchmark("BM_pinocchio_crba", BM_pinocchio_crba);
  benchmark::RegisterBenchmark("BM_pinocchio_nonLinearEffects", BM_pinocchio_nonLinearEffects);
  benchmark::RegisterBenchmark("BM_pinocchio_rnea", BM_pinocchio_rnea);
  benchmark::RegisterBenchmark("BM_pinocchio_aba", BM_pinocchio_aba);
}

}  // namespace

Peer pinocchioPeer() { return Peer{"Pinocchio " PINOCCHIO_VERSION, build, terms, registerBenchmarks}; }

}  // namespace fingersmc::bench
