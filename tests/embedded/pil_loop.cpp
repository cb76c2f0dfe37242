// SPDX-License-Identifier: BSD-3-Clause
// Closed-loop processor-in-the-loop test driver: the paper scenario with
// the simulated finger on the host and the SMC running as firmware (QEMU
// or a serial port), then the same loop with the host's own
// SlidingModeController<float>, compared. finger_sim --pil is the program
// that runs it; this driver keeps what the tests need beyond it: the relay
// that injects link faults, repeated runs whose step timing must agree,
// and the firmware's C interface.
//
//   pil_loop --csv REF.csv (--qemu IMAGE.elf | --serial TTY [--baud N])
//            [--fault-mu MU] [--model-scale K] [--expect exact|tolerance]
//            [--timeout-ms MS] [--repeat N] [--interface cpp|c]
//            [--inject FAULT --at K [--delay-ms MS]]
//
// --expect exact: every u, force, sigma and u_eq_hat of every sample and the
// whole trajectory must equal the host's bit for bit (both built with
// -ffp-contract=off); tolerance: within the bounds of docs/embedded.md.
// --repeat N: N firmware runs whose SysTick counts must all be equal.
// --interface c: the firmware runs the controller through its C interface
// (compared with the same host C++ controller).
// --inject: the fault tests (pil_fault_target.hpp).
// Exit status: 0 ok, 1 comparison failed, 2 bad usage, 3 link fault (one
// line on stderr naming it and the sample).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "fingersmc/io/reference_csv.hpp"
#include "fingersmc/io/reference_fit.hpp"
#include "fingersmc/pil/link.hpp"
#include "fingersmc/pil/scenario_link.hpp"
#include "pil_closed_loop.hpp"
#include "pil_compare.hpp"
#include "pil_fault_target.hpp"

namespace {

using namespace fingersmc;
using pil::test::checkTicks;
using pil::test::compare;
using pil::test::LoopRow;
using pil::test::StepOutput;

struct Args {
  std::string csv, image, serial;
  long baud = 115200;
  double fault_mu = -1, model_scale = 1;
  std::string expect = "none";
  pil::PilInterface interface = pil::PilInterface::cpp;
  long timeout_ms = 2000, repeat = 1, inject_at = -1, delay_ms = 0;
  std::optional<pil::test::InjectedFault> inject;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double number(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(v))
    throw UsageError(flag + ": '" + text + "' is not a number");
  return v;
}

Args parse(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    if (i + 1 >= argc) throw UsageError(f + ": needs a value (or is unknown)");
    const char* v = argv[++i];
    if (f == "--csv")
      a.csv = v;
    else if (f == "--qemu")
      a.image = v;
    else if (f == "--serial")
      a.serial = v;
    else if (f == "--baud")
      a.baud = static_cast<long>(number(f, v));
    else if (f == "--fault-mu")
      a.fault_mu = number(f, v);
    else if (f == "--model-scale")
      a.model_scale = number(f, v);
    else if (f == "--expect")
      a.expect = v;
    else if (f == "--timeout-ms")
      a.timeout_ms = static_cast<long>(number(f, v));
    else if (f == "--repeat")
      a.repeat = static_cast<long>(number(f, v));
    else if (f == "--at")
      a.inject_at = static_cast<long>(number(f, v));
    else if (f == "--delay-ms")
      a.delay_ms = static_cast<long>(number(f, v));
    else if (f == "--interface") {
      const std::string name = v;
      if (name != "cpp" && name != "c") throw UsageError("--interface: '" + name + "' is not cpp or c");
      a.interface = name == "c" ? pil::PilInterface::c : pil::PilInterface::cpp;
    } else if (f == "--inject") {
      pil::test::InjectedFault fault;
      if (!pil::test::parseInjectedFault(v, fault))
        throw UsageError(std::string("--inject: unknown fault '") + v + "'");
      a.inject = fault;
    } else {
      throw UsageError("unknown option " + f);
    }
  }
  if (a.csv.empty()) throw UsageError("--csv is required");
  if (a.image.empty() == a.serial.empty())
    throw UsageError("give exactly one of --qemu IMAGE and --serial TTY");
  if (a.expect != "none" && a.expect != "exact" && a.expect != "tolerance")
    throw UsageError("--expect: '" + a.expect + "' is not exact, tolerance or none");
  if (a.inject && a.inject_at < 0) throw UsageError("--inject needs --at SAMPLE");
  if (a.repeat < 1 || a.timeout_ms < 1) throw UsageError("--repeat and --timeout-ms must be at least 1");
  return a;
}

StepOutput fromCommand(const pil::PilCommand& c) {
  const sim::ExternalStep e = pil::externalStepOf(c);
  StepOutput s;
  s.u = e.u;
  s.forces = e.forces;
  s.sigma = e.sigma;
  s.u_eq_hat = e.u_eq_hat;
  s.fault = e.fault;
  s.clipped = e.clipped;
  s.step_ticks = c.step_ticks;
  return s;
}

/// One run with the controller on the target; the wall time of the loop
/// (handshake excluded) goes to `loop_s`.
std::vector<LoopRow> runFirmware(const Args& a, const sim::ScenarioOptions& o, double& loop_s,
                                 std::uint32_t& build) {
  std::unique_ptr<pil::Target> target;
  if (!a.image.empty()) {
    pil::QemuOptions q;
    q.image = a.image;
    target = std::make_unique<pil::QemuTarget>(q);
  } else {
    target = std::make_unique<pil::SerialTarget>(a.serial, a.baud);
  }
  std::unique_ptr<pil::test::FaultInjectingTarget> relay;
  pil::Target* link = target.get();
  if (a.inject) {
    relay = std::make_unique<pil::test::FaultInjectingTarget>(*target, *a.inject, a.inject_at,
                                                              std::chrono::milliseconds(a.delay_ms));
    link = relay.get();
  }
  pil::PilController controller(*link, std::chrono::milliseconds(a.timeout_ms));
  build = pil::configureFirmware(controller, o, a.interface).build_id;
  const auto start = std::chrono::steady_clock::now();
  std::vector<LoopRow> rows = pil::test::runClosedLoop(
      o, [&](long k, const JointState<double>& seen, const ReferenceSample<double>&) {
        if (k == 0) controller.reset(seen.theta.cast<float>());
        return fromCommand(controller.step(k, seen.cast<float>()));
      });
  loop_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return rows;
}

std::vector<LoopRow> runHost(const sim::ScenarioOptions& o) {
  SlidingModeController<float> c(pil::effectiveSmcOptions(o));
  return pil::test::runClosedLoop(
      o, [&](long k, const JointState<double>& seen, const ReferenceSample<double>& ref) {
        const JointState<float> x = seen.cast<float>();
        if (k == 0) c.reset(x.theta);
        TendonForces<float> f;
        StepOutput s;
        s.u = c.step(x, ref.cast<float>(), f).cast<double>();
        s.forces.flexor = f.flexor.cast<double>();
        s.forces.extensor = f.extensor.cast<double>();
        s.sigma = c.sigma().cast<double>();
        s.u_eq_hat = c.uEqHat().cast<double>();
        s.fault = c.fault();
        s.clipped = c.status() == Status::clipped || c.allocationStatus() == Status::clipped;
        return s;
      });
}

}  // namespace

/// The scenario's own float run (runScenario with controller_scalar
/// float32, as finger_sim runs it), in the driver's row form.
std::vector<LoopRow> runInternalFloat(sim::ScenarioOptions o) {
  o.controller_scalar = sim::ControllerScalar::float32;
  std::vector<LoopRow> rows;
  for (const sim::TraceRow& r : sim::runScenario(o).rows) {
    LoopRow row;
    row.x.theta = r.theta;
    row.x.omega = r.omega;
    row.out.u = r.u;
    row.out.forces = r.forces;
    row.out.sigma = r.sigma;
    row.out.u_eq_hat = r.u_eq_hat;
    rows.push_back(row);
  }
  return rows;
}

int main(int argc, char** argv) {
  Args a;
  try {
    a = parse(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "pil_loop: %s\n", e.what());
    return 2;
  }
  try {
    const io::ReferenceFit fit = io::fitReference(io::readReferenceCsv(a.csv));
    sim::ScenarioOptions o = sim::defaultScenario(fit.polynomial);
    if (a.fault_mu >= 0) o.plant.fault.mu_Nm = a.fault_mu;
    o.model_scale = a.model_scale;

    std::vector<std::vector<LoopRow>> runs;
    double loop_s = 0;
    std::uint32_t build = 0;
    const auto start = std::chrono::steady_clock::now();
    for (long r = 0; r < a.repeat; ++r) runs.push_back(runFirmware(a, o, loop_s, build));
    const double total_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const std::size_t n = runs[0].size();
    std::printf(
        "pil_loop: build id 0x%08x, %zu samples, %ld run(s): %.2f s wall in all, last loop %.2f s (%.0f "
        "samples/s)\n",
        static_cast<unsigned>(build), n, a.repeat, total_s, loop_s, static_cast<double>(n) / loop_s);
    if (!checkTicks(runs)) return 1;
    if (a.expect == "none") return 0;
    if (!compare("pil_loop", runs[0], runHost(o), a.expect == "exact")) return 1;
    // Exact: the firmware also equals the simulator's own float run, as
    // long as the simulator library cannot fuse a*b+c (it is built with the
    // project's flags; a target with FMA, e.g. -march=native, may fuse).
    if (a.expect == "exact") {
      const bool same =
          compare("pil_loop", runs[0], runInternalFloat(o), true, "runScenario's float32 controller");
#ifndef __FMA__
      if (!same) return 1;
#endif
    }
    return 0;
  } catch (const pil::PilError& e) {
    std::fprintf(stderr, "pil_loop: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pil_loop: %s\n", e.what());
    return 2;
  }
}
