// SPDX-License-Identifier: BSD-3-Clause
// MuJoCo on the finger, from an MJCF string written here: three hinges about
// z (spec 1), explicit inertials (mass, centre of mass on the link axis,
// inertia about it; spec 2), joint damping b (MuJoCo's passive force
// -b th', fingersmc's viscous part of C), no armature, no contacts, gravity
// in the plane, RK4 at 1 ms (spec 7's sampling time). With RK4 MuJoCo
// treats damping explicitly, like fingersmc's forward dynamics.
#include <mujoco/mujoco.h>

#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "input_pool.hpp"
#include "peer.hpp"

namespace fingersmc::bench {
namespace {

struct MujocoState {
  mjModel* model = nullptr;
  mjData* data = nullptr;
};

MujocoState& mj() {
  static MujocoState s;
  return s;
}

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

/// The MJCF of the finger with fingersmc's parameters.
std::string fingerMjcf(const Params<double>& p) {
  std::string x =
      "<mujoco model=\"finger\">\n"
      "  <compiler inertiafromgeom=\"false\" angle=\"radian\"/>\n"
      "  <option timestep=\"0.001\" integrator=\"RK4\" gravity=\"" +
      num(p.gravity_mps2.x()) + " " + num(p.gravity_mps2.y()) +
      " 0\">\n"
      "    <flag contact=\"disable\"/>\n"
      "  </option>\n"
      "  <worldbody>\n";
  std::string close;
  for (int i = 0; i < kJoints; ++i) {
    const double at = i == 0 ? 0.0 : p.length_m(i - 1);
    const std::string I = num(p.inertia_kgm2(i));
    x += "<body name=\"link" + std::to_string(i + 1) + "\" pos=\"" + num(at) + " 0 0\">\n";
    x += "<joint name=\"joint" + std::to_string(i + 1) + "\" type=\"hinge\" axis=\"0 0 1\" damping=\"" +
         num(p.viscous_Nms(i)) + "\" armature=\"0\" frictionloss=\"0\"/>\n";
    x += "<inertial pos=\"" + num(p.com_m(i)) + " 0 0\" mass=\"" + num(p.mass_kg(i)) + "\" diaginertia=\"" +
         I + " " + I + " " + I + "\"/>\n";
    close += "</body>\n";
  }
  return x + close + "  </worldbody>\n</mujoco>\n";
}

bool build(const Model<double>& fm, std::string& why) {
  const std::string xml = fingerMjcf(fm.params());
  // mjVFS holds the file table inline (megabytes): keep it off the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "finger.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0) {
    why = "mj_makeEmptyFileVFS failed";
    return false;
  }
  const int f = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[f], xml.data(), xml.size());
  char error[1000] = "";
  MujocoState& s = mj();
  s.model = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!s.model) {
    why = std::string("mj_loadXML: ") + error;
    return false;
  }
  s.data = mj_makeData(s.model);
  if (s.model->nq != kJoints || s.model->nv != kJoints) {
    why = "the MuJoCo model does not have three degrees of freedom";
    return false;
  }
  return true;
}

void setState(const MujocoState& s, const JointVector<double>& th, const JointVector<double>& om,
              const JointVector<double>& u) {
  for (int i = 0; i < kJoints; ++i) {
    s.data->qpos[i] = th(i);
    s.data->qvel[i] = om(i);
    s.data->qfrc_applied[i] = u(i);
  }
}

PeerTerms terms(const JointVector<double>& th, const JointVector<double>& om, const JointVector<double>& u) {
  MujocoState& s = mj();
  PeerTerms t;
  // G: the bias force at rest.
  setState(s, th, JointVector<double>::Zero(), u);
  mj_forward(s.model, s.data);
  for (int i = 0; i < kJoints; ++i) t.G(i) = s.data->qfrc_bias[i];
  setState(s, th, om, u);
  mj_forward(s.model, s.data);
  Eigen::Matrix<double, kJoints, kJoints, Eigen::RowMajor> M;
  mj_fullM(s.model, M.data(), s.data->qM);
  t.M = M;
  for (int i = 0; i < kJoints; ++i) {
    // C = Coriolis/centrifugal (bias minus gravity) minus the passive force.
    t.C(i) = s.data->qfrc_bias[i] - t.G(i) - s.data->qfrc_passive[i];
    t.dd(i) = s.data->qacc[i];
  }
  return t;
}

/// The whole forward pipeline (kinematics, CRB, factorization, RNE,
/// passive forces, constraint stage with nothing to do, acceleration).
void BM_mujoco_mj_forward(benchmark::State& st) {
  MujocoState& s = mj();
  const auto pool = makeInputPool<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<double>& x = pool[i++ & kPoolMask];
    setState(s, x.state.theta, x.state.omega, x.u_Nm);
    mj_forward(s.model, s.data);
    benchmark::DoNotOptimize(s.data->qacc);
    benchmark::ClobberMemory();
  }
}

/// The mass matrix: MuJoCo's position stages that M needs (mj_kinematics,
/// mj_comPos, mj_crb) and mj_fullM to the dense 3x3.
void BM_mujoco_crb_fullM(benchmark::State& st) {
  MujocoState& s = mj();
  const auto pool = makeInputPool<double>();
  double M[kJoints * kJoints];
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<double>& x = pool[i++ & kPoolMask];
    for (int j = 0; j < kJoints; ++j) s.data->qpos[j] = x.state.theta(j);
    mj_kinematics(s.model, s.data);
    mj_comPos(s.model, s.data);
    mj_crb(s.model, s.data);
    mj_fullM(s.model, M, s.data->qM);
    benchmark::DoNotOptimize(M);
    benchmark::ClobberMemory();
  }
}

/// mj_fullM alone: the sparse-to-dense copy of an already computed M.
void BM_mujoco_mj_fullM(benchmark::State& st) {
  MujocoState& s = mj();
  double M[kJoints * kJoints];
  mj_forward(s.model, s.data);
  for (auto _ : st) {
    mj_fullM(s.model, M, s.data->qM);
    benchmark::DoNotOptimize(M);
    benchmark::ClobberMemory();
  }
}

/// One RK4 step of 1 ms (four mj_forward-like evaluations).
void BM_mujoco_mj_step_rk4(benchmark::State& st) {
  MujocoState& s = mj();
  const auto pool = makeInputPool<double>();
  std::size_t i = 0;
  for (auto _ : st) {
    const InputSample<double>& x = pool[i++ & kPoolMask];
    setState(s, x.state.theta, x.state.omega, x.u_Nm);
    mj_step(s.model, s.data);
    benchmark::DoNotOptimize(s.data->qpos);
    benchmark::ClobberMemory();
  }
}

void registerBenchmarks() {
  benchmark::RegisterBenchmark("BM_mujoco_mj_forward", BM_mujoco_mj_forward);
  benchmark::RegisterBenchmark("BM_mujoco_crb_fullM", BM_mujoco_crb_fullM);
  benchmark::RegisterBenchmark("BM_mujoco_mj_fullM", BM_mujoco_mj_fullM);
  benchmark::RegisterBenchmark("BM_mujoco_mj_step_rk4", BM_mujoco_mj_step_rk4);
}

}  // namespace

Peer mujocoPeer() {
  static const std::string name = std::string("MuJoCo ") + mj_versionString();
  return Peer{name.c_str(), build, terms, registerBenchmarks};
}

}  // namespace fingersmc::bench
