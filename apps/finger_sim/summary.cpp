// SPDX-License-Identifier: BSD-3-Clause
#include "summary.hpp"

#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>
#include <variant>

namespace finger_sim {
namespace {

constexpr double kRadToDeg = 57.295779513082320876798154814105;

std::string fmt(const char* f, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

std::string list3(const fingersmc::JointVector<double>& v, const char* f = "%g") {
  return fmt(f, v(0)) + "," + fmt(f, v(1)) + "," + fmt(f, v(2));
}

void row(std::ostream& os, const char* label, const fingersmc::JointVector<double>& v, const char* f) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "  %-24s %10s %10s %10s\n", label, fmt(f, v(0)).c_str(),
                fmt(f, v(1)).c_str(), fmt(f, v(2)).c_str());
  os << buf;
}

/// The selected controller's tunable fields, as ControllerTraits lists them.
void printGains(std::ostream& os, const fingersmc::sim::ControllerOptions& controller) {
  std::visit(
      [&os](const auto& own) {
        using Options = std::decay_t<decltype(own)>;
        using C = typename fingersmc::ControllerForOptions<Options, fingersmc::ControllerTypes<double>>::type;
        const char* sep = "";
        fingersmc::forEachTunable<C>([&](const auto& f) {
          using Field = std::decay_t<decltype(f)>;
          os << sep << f.symbol << " ";
          sep = ", ";
          if constexpr (std::is_same_v<Field, fingersmc::SwitchField<Options>>) {
            os << (own.*f.member ? "on" : "off");
          } else {
            using T = std::decay_t<decltype(own.*f.member)>;
            if constexpr (std::is_same_v<T, fingersmc::JointVector<double>>) {
              os << list3(own.*f.member);
            } else if constexpr (std::is_same_v<T, double>) {
              os << fmt("%g", own.*f.member);
            } else {
              for (const auto& e : fingersmc::EnumNames<T>::entries) {
                if (e.value == own.*f.member) os << e.name;
              }
            }
            if (f.unit[0] != '\0') os << " " << f.unit;
          }
        });
      },
      controller);
}

/// The firmware's line: where it ran, its step's mean and largest cycles
/// and their share of the sample period at the assumed processor clock.
void printPil(std::ostream& os, const PilFacts& p, double dt_s, double clock_hz) {
  char build[16];
  std::snprintf(build, sizeof build, "0x%08x", static_cast<unsigned>(p.build_id));
  const double period_cycles = dt_s * clock_hz;
  os << "firmware   " << p.target << " (build " << build << "), " << p.samples << " samples: step mean "
     << fmt("%.1f", p.mean_cycles) << ", max " << fmt("%.0f", p.max_cycles) << " cycles"
     << (p.instructions ? " (instructions, -icount shift=0)" : "") << ", "
     << fmt("%.2f", 100.0 * p.mean_cycles / period_cycles) << " % mean, "
     << fmt("%.2f", 100.0 * p.max_cycles / period_cycles) << " % max of the " << fmt("%g", dt_s * 1e3)
     << " ms sample period at " << fmt("%g", clock_hz * 1e-6) << " MHz\n";
}

}  // namespace

void printSummary(std::ostream& os, const RunFacts& facts, const fingersmc::sim::ScenarioResult& result,
                  const fingersmc::sim::TrackingSummary& tracking) {
  const CliOptions& c = *facts.cli;
  const fingersmc::sim::ScenarioOptions& o = *facts.options;
  const fingersmc::sim::SolverStats& s = result.stats;

  const bool is_float = o.controller_scalar == fingersmc::sim::ControllerScalar::float32;
  os << "finger_sim: " << fingersmc::cli::controllerName(c.controller) << " controller"
     << (facts.pil != nullptr ? " (float, on the firmware)"
         : is_float           ? " (float)"
                              : "")
     << ", " << fingersmc::cli::integratorName(c.integrator) << " plant, "
     << (c.fault_enabled && c.fault_mu_Nm > 0.0
             ? "PIP fault mu " + fmt("%g", c.fault_mu_Nm) + " N m from " + fmt("%g", c.fault_time_s) +
                   " s (" + fingersmc::cli::frictionName(c.friction) + ")"
             : std::string("no fault"))
     << "\n";
  os << "  reference  " << c.reference_path << ": " << facts.reference_samples << " samples, order-"
     << c.fit_order << " fit, RMS residual " << list3(facts.fit_rms_residual_rad * kRadToDeg, "%.3f")
     << " deg\n";
  os << "  gains      ";
  printGains(os, o.controller);
  os << ", model scale " << fmt("%g", c.model_scale) << "\n";
  std::string accuracy = "rtol " + fmt("%g", o.plant.rtol) + ", atol " + fmt("%g", o.plant.atol);
  if (o.plant.integrator == fingersmc::sim::Integrator::etd)
    accuracy = std::to_string(o.plant.etd_steps_per_sample) + " exponential steps per sample";
  else if (o.plant.erk_fixed_steps_per_sample > 0)
    accuracy = std::to_string(o.plant.erk_fixed_steps_per_sample) + " fixed steps per sample";
  os << "  run        " << fmt("%g", result.simulated_time_s) << " s at dt " << fmt("%g", o.dt_s) << " s, "
     << accuracy << ", gravity " << fmt("%g", o.plant.params.gravity_mps2(0)) << ","
     << fmt("%g", o.plant.params.gravity_mps2(1)) << " m/s^2: " << facts.rows_written << " rows -> "
     << c.out_path << "\n";

  if (facts.pil != nullptr) printPil(os, *facts.pil, o.dt_s, c.pil_clock_hz);

  char head[160];
  std::snprintf(head, sizeof head, "%-26s %10s %10s %10s\n", "tracking error [deg]", "MCP", "PIP", "DIP");
  os << head;
  row(os, "max, whole run", tracking.max_error_deg, "%.4f");
  row(os, "RMS, whole run", tracking.rms_error_deg, "%.4f");
  if (tracking.rows_after_fault > 0) {
    const std::string from = "t >= " + fmt("%g", facts.fault_from_s) + " s";
    row(os, ("max, " + from).c_str(), tracking.max_error_after_fault_deg, "%.4f");
    row(os, ("RMS, " + from).c_str(), tracking.rms_error_after_fault_deg, "%.4f");
  } else {
    os << "  after the fault: no rows (no fault, or it starts after the run)\n";
  }
  bool within = true;
  for (int i = 0; i < 3; ++i) within = within && tracking.max_error_deg(i) <= kPaperMaxErrorDeg[i];
  char paper[160];
  std::snprintf(paper, sizeof paper, "  %-24s %10s %10s %10s   max, whole run %s\n", "paper's maxima (fault)",
                "< 0.1", "0.8", "0.8", within ? "within" : "NOT within");
  os << paper;
  os << "peak tendon force [N]\n";
  row(os, "flexor", tracking.peak_flexor_N, "%.4f");
  row(os, "extensor", tracking.peak_extensor_N, "%.4f");

  const double per_sample =
      s.samples > 0 ? static_cast<double>(s.steps) / static_cast<double>(s.samples) : 0.0;
  os << "solver: " << s.steps << " steps (" << fmt("%.1f", per_sample) << " per sample, at most "
     << s.max_steps_in_sample << "), " << s.rhs_evals << " rhs evaluations, " << s.error_test_failures
     << " error-test failures, " << s.root_events << " root events (" << s.stick_events << " stick, "
     << s.slip_events << " slip), " << s.restarts << " restarts\n";
  if (s.adaptive_segments > 0) {
    os << "note: the finger moved so fast that ETD handed the run to adaptive ERK for its last "
       << s.adaptive_segments << " segments\n";
  }
  if (result.controller_faults > 0) {
    os << "warning: the controller rejected " << result.controller_faults << " measurements (fault flag)\n";
  }
  if (result.clipped_samples > 0) {
    os << "note: a torque or force limit was active in " << result.clipped_samples << " samples\n";
  }
  const double rtf = facts.wall_time_s > 0 ? result.simulated_time_s / facts.wall_time_s : 0.0;
  os << "time: wall " << fmt("%.1f", facts.wall_time_s * 1e3) << " ms (loop "
     << fmt("%.1f", result.wall_time_s * 1e3) << " ms) for " << fmt("%g", result.simulated_time_s)
     << " s simulated, " << fmt("%.1f", facts.wall_time_s / result.simulated_time_s * 1e3)
     << " ms per simulated second, real-time factor " << fmt("%.1f", rtf) << "\n";
}

}  // namespace finger_sim
