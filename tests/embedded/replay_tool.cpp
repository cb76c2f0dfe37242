// SPDX-License-Identifier: BSD-3-Clause
// Host side of the embedded replay.
//
//   replay_tool generate <reference.csv> <replay_data.cpp>
//       Runs the default scenario (spec 7: sixth-order fit, 1 kHz, paper
//       gains, exact stick-slip PIP fault mu = 5e-4 N m from 0.5 s, CVODE
//       plant of fingersmc::sim) and writes, per sample k, the measured
//       state and the reference rounded to float as a C++ source file for
//       the firmware (tests/embedded/firmware/replay_data.hpp).
//   replay_tool compare <reference.csv> <qemu_output.txt> [max_mean_instructions] [--exact]
//       Runs the same scenario, re-runs the controller on the host in float
//       and in double on the same float inputs, parses the firmware's
//       output and checks it against them (tolerances below); prints the
//       agreement and the instruction counts per step. --exact: the image
//       was built with -ffp-contract=off, as this tool is, so its float
//       results must equal the host's bit for bit. Exit status 0 when
//       everything is within tolerance, 1 when not, 2 on bad input.
//
// Every error is one line naming the file (and line) and exits non-zero.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "fingersmc/io/reference_csv.hpp"
#include "fingersmc/io/reference_fit.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "fingersmc/sliding_mode.hpp"

namespace {

using fingersmc::JointState;
using fingersmc::JointVector;
using fingersmc::ReferenceSample;
using fingersmc::SlidingModeController;
using fingersmc::TendonForces;

/// Instructions per SysTick count with `-icount shift=0` on mps2-an386:
/// one instruction per nanosecond of virtual time, SysTick at the 25 MHz
/// processor clock, so 40 instructions per count.
constexpr double kInstructionsPerTick = 1e9 / 25e6;

/// Largest stack a step may use below its caller [bytes] (see reportStack()).
constexpr std::uint32_t kStackBudgetBytes = 512;

/// The recorded default scenario: inputs in double, the same rounded to
/// float (the firmware's inputs, stored: the host's double run widens
/// them, because GCC 12's SLP vectorizer, at -O2 and up, left elements of
/// a direct double -> float -> double copy unrounded), and the closed
/// loop's u_k.
struct Recording {
  std::vector<JointState<double>> state;
  std::vector<ReferenceSample<double>> reference;
  std::vector<JointState<float>> state_f;
  std::vector<ReferenceSample<float>> reference_f;
  std::vector<JointVector<double>> u_loop;  // u_k of the closed-loop run (double inputs)
};

Recording recordDefaultScenario(const std::string& csv) {
  const fingersmc::io::ReferenceFit fit = fingersmc::io::fitReference(fingersmc::io::readReferenceCsv(csv));
  const fingersmc::sim::ScenarioOptions options = fingersmc::sim::defaultScenario(fit.polynomial);
  const fingersmc::sim::ScenarioResult result = fingersmc::sim::runScenario(options);
  Recording r;
  for (long k = 0; k < static_cast<long>(result.rows.size()); ++k) {
    const fingersmc::sim::TraceRow& row = result.rows[static_cast<std::size_t>(k)];
    JointState<double> x;
    x.theta = row.theta;  // the default measurement is perfect: measured = true
    x.omega = row.omega;
    r.state.push_back(x);
    r.reference.push_back(
        options.reference.evaluate(static_cast<double>(k) * options.dt_s));  // spec 7: t_k = k dt
    r.u_loop.push_back(row.u);
    r.state_f.push_back(r.state.back().cast<float>());
    r.reference_f.push_back(r.reference.back().cast<float>());
  }
  return r;
}

/// u_k and the forces of a controller run over the recording's inputs
/// rounded to float (the firmware's inputs), computing in Scalar.
struct HostRun {
  std::vector<JointVector<double>> u;
  std::vector<TendonForces<double>> forces;
};

template <class Scalar>
HostRun runOnFloatInputs(const Recording& rec) {
  SlidingModeController<Scalar> c;  // default options (spec 7), as the firmware
  c.reset(rec.state_f[0].theta.template cast<Scalar>());
  HostRun out;
  for (std::size_t k = 0; k < rec.state.size(); ++k) {
    TendonForces<Scalar> f;
    const JointVector<Scalar> u =
        c.step(rec.state_f[k].template cast<Scalar>(), rec.reference_f[k].template cast<Scalar>(), f);
    out.u.push_back(u.template cast<double>());
    TendonForces<double> fd;
    fd.flexor = f.flexor.template cast<double>();
    fd.extensor = f.extensor.template cast<double>();
    out.forces.push_back(fd);
  }
  return out;
}

std::string hexFloat(float v) {
  std::ostringstream s;
  if (std::isfinite(v)) {
    s << std::hexfloat << v << 'f';
  } else {
    throw std::runtime_error("non-finite value in the recording");
  }
  return s.str();
}

int generate(const std::string& csv, const std::string& out_path) {
  const Recording rec = recordDefaultScenario(csv);
  std::ostringstream s;
  s << "// Generated by tests/embedded/replay_tool (generate) from " << csv << ".\n"
    << "// The default scenario (spec 7) recorded on the host: per sample k the\n"
    << "// measured state and the reference, rounded to float. Do not edit.\n"
    << "#include \"replay_data.hpp\"\n\n"
    << "const int kReplaySampleCount = " << rec.state.size() << ";\n\n"
    << "const ReplayInput kReplayInputs[] = {\n";
  for (std::size_t k = 0; k < rec.state.size(); ++k) {
    const JointState<float>& x = rec.state_f[k];
    const ReferenceSample<float>& r = rec.reference_f[k];
    s << "  {{";
    auto put = [&s](const JointVector<float>& v, bool last) {
      s << hexFloat(v(0)) << ", " << hexFloat(v(1)) << ", " << hexFloat(v(2)) << (last ? "}" : "}, {");
    };
    put(x.theta, false);
    put(x.omega, false);
    put(r.theta, false);
    put(r.omega, false);
    put(r.alpha, true);
    s << "},\n";
  }
  s << "};\n";
  const std::string tmp = out_path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << s.str();
    if (!f.good()) throw std::runtime_error(out_path + ": cannot write");
  }
  // Written whole, then renamed: never a half-written source for the build.
  if (std::rename(tmp.c_str(), out_path.c_str()) != 0)
    throw std::runtime_error(out_path + ": cannot rename into place");
  std::printf("replay_tool: wrote %zu samples to %s\n", rec.state.size(), out_path.c_str());
  return 0;
}

/// One sample line of the firmware: "S k" then hex words (replay_main.cpp).
struct FirmwareSample {
  JointVector<double> u_alone, u_tendons, u_c;
  TendonForces<double> forces, forces_c;
  unsigned status = 0, fault = 0;
  double ticks_alone = 0, ticks_tendons = 0, ticks_c = 0;
};

float bitsToFloat(std::uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

/// What the firmware's end line reports besides the samples.
struct FirmwareTotals {
  double overhead_ticks = 0;          ///< the cost of two SysTick reads
  std::uint32_t stack_cpp_bytes = 0;  ///< stack of step() and step() with tendon forces (high-water mark)
  std::uint32_t stack_c_bytes = 0;    ///< stack of the C interface's step_tendons
};

std::vector<FirmwareSample> parseFirmwareOutput(const std::string& path, std::size_t expected,
                                                FirmwareTotals& totals) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the firmware output");
  std::vector<FirmwareSample> samples;
  std::string line;
  bool ended = false;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    auto fail = [&](const std::string& what) {
      throw std::runtime_error(path + ":" + std::to_string(line_no) + ": " + what);
    };
    if (line.rfind("S ", 0) == 0) {
      std::istringstream s(line.substr(2));
      std::size_t k = 0;
      s >> std::dec >> k;
      std::uint32_t w[30];
      for (std::uint32_t& v : w) s >> std::hex >> v;
      if (!s) fail("a sample line needs its index and 30 hex words");
      if (k != samples.size()) fail("sample " + std::to_string(k) + " out of order");
      FirmwareSample f;
      for (int i = 0; i < 3; ++i) {
        f.u_alone(i) = bitsToFloat(w[i]);
        f.u_tendons(i) = bitsToFloat(w[3 + i]);
        f.forces.flexor(i) = bitsToFloat(w[6 + i]);
        f.forces.extensor(i) = bitsToFloat(w[9 + i]);
        f.u_c(i) = bitsToFloat(w[12 + i]);
        f.forces_c.flexor(i) = bitsToFloat(w[15 + i]);
        f.forces_c.extensor(i) = bitsToFloat(w[18 + i]);
      }
      f.status = w[21];
      f.fault = w[22];
      f.ticks_alone = w[23];
      f.ticks_tendons = w[24];
      f.ticks_c = w[25];
      samples.push_back(f);
    } else if (line.rfind("E ", 0) == 0) {
      std::istringstream s(line.substr(2));
      std::uint32_t overhead = 0;
      s >> std::hex >> overhead >> totals.stack_cpp_bytes >> totals.stack_c_bytes;
      if (!s) fail("the end line needs the timer overhead and the two stack depths");
      totals.overhead_ticks = overhead;
      ended = true;
    }
  }
  if (!ended) throw std::runtime_error(path + ": no end line: the firmware did not finish");
  if (samples.size() != expected) {
    throw std::runtime_error(path + ": " + std::to_string(samples.size()) + " samples, expected " +
                             std::to_string(expected));
  }
  return samples;
}

/// Largest |a - b| over the run per joint, divided by the largest |b|
/// over the run for that joint (a scale that does not blow up where u
/// crosses zero).
template <class Get>
double maxScaledDifference(std::size_t n, Get get) {
  double worst = 0.0;
  for (int i = 0; i < 3; ++i) {
    double scale = 0.0, diff = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
      double a, b;
      get(k, i, a, b);
      scale = std::fmax(scale, std::fabs(b));
      diff = std::fmax(diff, std::fabs(a - b));
    }
    if (scale > 0.0) worst = std::fmax(worst, diff / scale);
  }
  return worst;
}

struct InstructionStats {
  double mean = 0, max = 0;
};
template <class Get>
InstructionStats instructionStats(const std::vector<FirmwareSample>& s, double overhead_ticks, Get get) {
  InstructionStats st;
  for (const FirmwareSample& f : s) {
    const double n = (get(f) - overhead_ticks) * kInstructionsPerTick;
    st.mean += n;
    st.max = std::fmax(st.max, n);
  }
  st.mean /= static_cast<double>(s.size());
  return st;
}

/// The reconstruction of the loop's inputs is right when the double
/// controller on them (unrounded) reproduces the loop's own u_k: the
/// largest |du| over the run.
double loopReplayDifference(const Recording& rec) {
  SlidingModeController<double> replay_d;
  replay_d.reset(rec.state[0].theta);
  double loop_diff = 0.0;
  for (std::size_t k = 0; k < rec.state.size(); ++k) {
    const JointVector<double> u = replay_d.step(rec.state[k], rec.reference[k]);
    loop_diff = std::fmax(loop_diff, (u - rec.u_loop[k]).cwiseAbs().maxCoeff());
  }
  return loop_diff;
}

/// The C interface's u and forces against the C++ step() with forces, both
/// on the firmware.
double cInterfaceDifference(const std::vector<FirmwareSample>& fw) {
  const std::size_t n = fw.size();
  return std::fmax(maxScaledDifference(n,
                                       [&](std::size_t k, int i, double& a, double& b) {
                                         a = fw[k].u_c(i);
                                         b = fw[k].u_tendons(i);
                                       }),
                   std::fmax(maxScaledDifference(n,
                                                 [&](std::size_t k, int i, double& a, double& b) {
                                                   a = fw[k].forces_c.flexor(i);
                                                   b = fw[k].forces.flexor(i);
                                                 }),
                             maxScaledDifference(n, [&](std::size_t k, int i, double& a, double& b) {
                               a = fw[k].forces_c.extensor(i);
                               b = fw[k].forces.extensor(i);
                             })));
}

/// The firmware's u (step() with forces) against a host run.
double uDifference(const std::vector<FirmwareSample>& fw, const HostRun& h) {
  return maxScaledDifference(fw.size(), [&](std::size_t k, int i, double& a, double& b) {
    a = fw[k].u_tendons(i);
    b = h.u[k](i);
  });
}

/// The firmware's tendon forces against a host run.
double forceDifference(const std::vector<FirmwareSample>& fw, const HostRun& h) {
  const std::size_t n = fw.size();
  return std::fmax(maxScaledDifference(n,
                                       [&](std::size_t k, int i, double& a, double& b) {
                                         a = fw[k].forces.flexor(i);
                                         b = h.forces[k].flexor(i);
                                       }),
                   maxScaledDifference(n, [&](std::size_t k, int i, double& a, double& b) {
                     a = fw[k].forces.extensor(i);
                     b = h.forces[k].extensor(i);
                   }));
}

/// Every figure of agreement compare() reports, measured before any is
/// printed.
struct Agreement {
  double loop_diff = 0.0;   ///< host double replay vs the loop's u_k
  int status_bad = 0;       ///< firmware samples not ok or faulted
  double same_alone = 0.0;  ///< firmware step() alone vs step() with forces
  double c_vs_cpp = 0.0;
  double u_vs_float = 0.0, f_vs_float = 0.0;
  double u_vs_double = 0.0, f_vs_double = 0.0;
  double u_vs_loop = 0.0;
};

Agreement measureAgreement(const Recording& rec, const std::vector<FirmwareSample>& fw, const HostRun& host_f,
                           const HostRun& host_d) {
  Agreement a;
  a.loop_diff = loopReplayDifference(rec);
  for (std::size_t k = 0; k < fw.size(); ++k) {
    a.same_alone = std::fmax(a.same_alone, (fw[k].u_alone - fw[k].u_tendons).cwiseAbs().maxCoeff());
    a.status_bad += fw[k].status != 0 || fw[k].fault != 0;
  }
  // The C interface is a separate translation unit: the compiler may
  // contract other products into FMAs there, so it is held to the float
  // tolerance, not to bit equality.
  a.c_vs_cpp = cInterfaceDifference(fw);
  a.u_vs_float = uDifference(fw, host_f);
  a.f_vs_float = forceDifference(fw, host_f);
  a.u_vs_double = uDifference(fw, host_d);
  a.f_vs_double = forceDifference(fw, host_d);
  a.u_vs_loop = maxScaledDifference(fw.size(), [&](std::size_t k, int i, double& x, double& y) {
    x = fw[k].u_tendons(i);
    y = rec.u_loop[k](i);
  });
  return a;
}

/// Turns each check into "ok" or "FAILED" for its report line and counts
/// the failures for the exit status.
struct Verdicts {
  int failed = 0;
  const char* operator()(bool ok) {
    failed += ok ? 0 : 1;
    return ok ? "ok" : "FAILED";
  }
};

void reportAgreement(const Agreement& a, std::size_t n, bool exact, Verdicts& verdict) {
  // Tolerances, relative to the run's largest |u_i| (or force) per joint:
  // - host float vs firmware, 1e-5: the same float code; newlib's and
  //   glibc's sinf/cosf differ by an ulp on some inputs and the compilers
  //   contract a*b+c into FMAs differently (the M4 has VFMA), so each step
  //   differs by a few ulps; u_eq_hat integrates those differences over
  //   the run (its recursion is open-loop in a replay), which measured
  //   stays below 1e-6 (docs/embedded.md). 1e-5 is ~80 ulps of headroom.
  // - host double on the same float inputs vs firmware, 1e-4: float
  //   arithmetic against exact arithmetic, the same accumulation; a wrong
  //   option, formula or unit moves u by 1e-2 or more.
  // - the closed loop's own u_k (double inputs): also the input rounding
  //   (6e-8 rad of a 1 rad angle, times Lambda M Gamma), reported, 1e-3.
  // - --exact: no FMA contraction on either side and the core's own inline
  //   sin/cos (trig.hpp, no libm), so the float code is the same sequence
  //   of IEEE operations on both: 0.
  const double kTolFloat = exact ? 0.0 : 1e-5, kTolDouble = 1e-4, kTolLoop = 1e-3;
  std::printf("replay: %zu samples of the default scenario (spec 7, exact stick-slip fault)%s\n", n,
              exact ? ", image without FMA contraction: bit equality with the host float" : "");
  std::printf("  host double controller reproduces the loop's u_k: max |du| %.3g N m  %s\n", a.loop_diff,
              verdict(a.loop_diff <= 1e-12));
  std::printf("  firmware statuses: %d not ok or faulted  %s\n", a.status_bad, verdict(a.status_bad == 0));
  std::printf("  firmware step() alone == step() with forces: max |du| %.3g  %s\n", a.same_alone,
              verdict(a.same_alone == 0.0));
  std::printf("  C interface vs C++ step():  %.3g of max|u_i|, F (tol %.0e)  %s\n", a.c_vs_cpp, kTolFloat,
              verdict(a.c_vs_cpp <= kTolFloat));
  std::printf("  u vs host float:            %.3g of max|u_i| (tol %.0e)  %s\n", a.u_vs_float, kTolFloat,
              verdict(a.u_vs_float <= kTolFloat));
  std::printf("  forces vs host float:       %.3g of max F (tol %.0e)  %s\n", a.f_vs_float, kTolFloat,
              verdict(a.f_vs_float <= kTolFloat));
  std::printf("  u vs host double:           %.3g of max|u_i| (tol %.0e)  %s\n", a.u_vs_double, kTolDouble,
              verdict(a.u_vs_double <= kTolDouble));
  std::printf("  forces vs host double:      %.3g of max F (tol %.0e)  %s\n", a.f_vs_double, kTolDouble,
              verdict(a.f_vs_double <= kTolDouble));
  std::printf("  u vs closed loop (double):  %.3g of max|u_i| (tol %.0e)  %s\n", a.u_vs_loop, kTolLoop,
              verdict(a.u_vs_loop <= kTolLoop));
}

void reportInstructions(const std::vector<FirmwareSample>& fw, double overhead_ticks,
                        double max_mean_instructions, Verdicts& verdict) {
  const InstructionStats alone =
      instructionStats(fw, overhead_ticks, [](const FirmwareSample& f) { return f.ticks_alone; });
  const InstructionStats tendons =
      instructionStats(fw, overhead_ticks, [](const FirmwareSample& f) { return f.ticks_tendons; });
  const InstructionStats c_api =
      instructionStats(fw, overhead_ticks, [](const FirmwareSample& f) { return f.ticks_c; });
  std::printf(
      "instructions per step (QEMU -icount shift=0, SysTick at 25 MHz: %.0f instructions per count,\n"
      "so each figure is +-%.0f; QEMU models no cycle timing, these are instruction counts):\n",
      kInstructionsPerTick, kInstructionsPerTick);
  std::printf("  step()                      mean %6.0f  max %6.0f\n", alone.mean, alone.max);
  std::printf("  step() + tendon allocation  mean %6.0f  max %6.0f\n", tendons.mean, tendons.max);
  std::printf("  C interface step_tendons    mean %6.0f  max %6.0f\n", c_api.mean, c_api.max);
  std::printf("  (timer read overhead %.0f counts, subtracted)\n", overhead_ticks);
  if (max_mean_instructions > 0) {
    std::printf("  budget: mean of step() + allocation <= %.0f  %s\n", max_mean_instructions,
                verdict(tendons.mean <= max_mean_instructions));
  }
}

// Stack: the deepest the steps wrote below their caller over the run
// (painted stack, firmware/replay_main.cpp). The budget keeps room for a
// firmware's own frames and interrupts within a few KiB of stack; it
// fails when the control path starts to put large objects on the stack.
void reportStack(const FirmwareTotals& totals, Verdicts& verdict) {
  std::printf(
      "stack per step (high-water mark below the caller, painted stack):\n"
      "  step(), with or without allocation  %u B\n"
      "  C interface step_tendons            %u B\n"
      "  budget: each <= %u B  %s\n",
      totals.stack_cpp_bytes, totals.stack_c_bytes, kStackBudgetBytes,
      verdict(totals.stack_cpp_bytes <= kStackBudgetBytes && totals.stack_c_bytes <= kStackBudgetBytes));
}

int compare(const std::string& csv, const std::string& qemu_output, double max_mean_instructions,
            bool exact) {
  const Recording rec = recordDefaultScenario(csv);
  const std::size_t n = rec.state.size();
  FirmwareTotals totals;
  const std::vector<FirmwareSample> fw = parseFirmwareOutput(qemu_output, n, totals);
  const HostRun host_f = runOnFloatInputs<float>(rec);
  const HostRun host_d = runOnFloatInputs<double>(rec);

  const Agreement agreement = measureAgreement(rec, fw, host_f, host_d);
  Verdicts verdict;
  reportAgreement(agreement, n, exact, verdict);
  reportInstructions(fw, totals.overhead_ticks, max_mean_instructions, verdict);
  reportStack(totals, verdict);
  std::printf("replay: %s\n", verdict.failed == 0 ? "passed" : "FAILED");
  return verdict.failed == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  const char* usage =
      "usage: replay_tool generate <reference.csv> <replay_data.cpp>\n"
      "       replay_tool compare <reference.csv> <qemu_output.txt> [max_mean_instructions] [--exact]\n";
  try {
    if (argc == 4 && std::strcmp(argv[1], "generate") == 0) return generate(argv[2], argv[3]);
    if (argc >= 4 && argc <= 6 && std::strcmp(argv[1], "compare") == 0) {
      double budget = 0.0;
      bool exact = false;
      for (int i = 4; i < argc; ++i) {
        if (std::strcmp(argv[i], "--exact") == 0) {
          exact = true;
          continue;
        }
        char* end = nullptr;
        budget = std::strtod(argv[i], &end);
        if (end == argv[i] || *end != '\0' || !(budget > 0.0)) {
          std::fprintf(stderr, "replay_tool: max_mean_instructions '%s' is not a positive number\n", argv[i]);
          return 2;
        }
      }
      return compare(argv[2], argv[3], budget, exact);
    }
    std::fputs(usage, stderr);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "replay_tool: %s\n", e.what());
    return 2;
  }
}
