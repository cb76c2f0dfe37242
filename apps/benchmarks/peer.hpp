// SPDX-License-Identifier: BSD-3-Clause
// What a peer dynamics library (Pinocchio, MuJoCo) provides to the peer
// benchmark: the same finger built in its own terms, its M, C, G and forward
// dynamics for the agreement check, and its benchmarks. Each peer lives in
// its own translation unit so that its headers never meet another's.
#pragma once

#include <string>

#include "fingersmc/model.hpp"

namespace fingersmc::bench {

/// The peer's dynamics at one state, in fingersmc's terms (spec 3).
struct PeerTerms {
  JointMatrix<double> M;   ///< mass matrix [kg m^2]
  JointVector<double> C;   ///< Coriolis, centrifugal and viscous torques [N m]
  JointVector<double> G;   ///< gravity torques [N m]
  JointVector<double> dd;  ///< forward dynamics th'' for the torque u [rad/s^2]
};

/// One peer: a name, its terms at a state, and its benchmarks (registered
/// only after the agreement check passed).
struct Peer {
  const char* name;
  /// Builds the peer's model of `model` (spec 2 parameters); false with a
  /// reason when the peer refuses it.
  bool (*build)(const Model<double>& model, std::string& why);
  /// The peer's M, C, G and th'' at (theta, omega) under torque u.
  PeerTerms (*terms)(const JointVector<double>& theta, const JointVector<double>& omega,
                     const JointVector<double>& u);
  /// Registers the peer's benchmarks with Google Benchmark.
  void (*registerBenchmarks)();
};

#if defined(FINGERSMC_BENCH_HAVE_PINOCCHIO)
Peer pinocchioPeer();
#endif
#if defined(FINGERSMC_BENCH_HAVE_MUJOCO)
Peer mujocoPeer();
#endif

}  // namespace fingersmc::bench
