// SPDX-License-Identifier: BSD-3-Clause
#include "summary.hpp"

#include <cmath>
#include <cstdio>
#include <string>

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

void printGains(std::ostream& os, const CliOptions& c, const fingersmc::sim::ScenarioOptions& o) {
  switch (c.controller) {
    case fingersmc::sim::ControllerKind::smc:
      os << "lambda " << list3(c.lambda_per_s) << " 1/s, gamma " << list3(c.gamma_per_s) << " 1/s, T "
         << fmt("%g", c.filter_tau_s) << " s, filter start " << filterStartName(c.init_ueq);
      break;
    case fingersmc::sim::ControllerKind::smc_model:
      os << "lambda " << list3(o.smc_model.lambda_per_s) << " 1/s, gamma " << list3(o.smc_model.gamma_per_s)
         << " 1/s, boundary layer " << list3(o.smc_model.boundary_layer_rad_s) << " rad/s";
      break;
    case fingersmc::sim::ControllerKind::ctc:
      os << "Kp " << list3(o.ctc.kp_per_s2) << " 1/s^2, Kd " << list3(o.ctc.kd_per_s) << " 1/s";
      break;
    case fingersmc::sim::ControllerKind::pid:
      os << "Kp " << list3(o.pid.kp_Nm_per_rad) << " N m/rad, Ki " << list3(o.pid.ki_Nm_per_rad_s)
         << " N m/(rad s), Kd " << list3(o.pid.kd_Nms_per_rad) << " N m s/rad, I_max "
         << list3(o.pid.integral_limit_Nm) << " N m, gravity feed-forward "
         << (o.pid.gravity_feedforward ? "on" : "off");
      break;
  }
}

}  // namespace

void printSummary(std::ostream& os, const RunFacts& facts, const fingersmc::sim::ScenarioResult& result,
                  const fingersmc::sim::TrackingSummary& tracking) {
  const CliOptions& c = *facts.cli;
  const fingersmc::sim::ScenarioOptions& o = *facts.options;
  const fingersmc::sim::SolverStats& s = result.stats;

  os << "finger_sim: " << fingersmc::cli::controllerName(c.controller) << " controller, "
     << fingersmc::cli::integratorName(c.integrator) << " plant, "
     << (c.fault_enabled && c.fault_mu_Nm > 0.0
             ? "PIP fault mu " + fmt("%g", c.fault_mu_Nm) + " N m from " + fmt("%g", c.fault_time_s) +
                   " s (" + fingersmc::cli::frictionName(c.friction) + ")"
             : std::string("no fault"))
     << "\n";
  os << "  reference  " << c.reference_path << ": " << facts.reference_samples << " samples, order-"
     << c.fit_order << " fit, RMS residual " << list3(facts.fit_rms_residual_rad * kRadToDeg, "%.3f")
     << " deg\n";
  os << "  gains      ";
  printGains(os, c, o);
  os << ", model scale " << fmt("%g", c.model_scale) << "\n";
  const std::string accuracy =
      o.plant.erk_fixed_steps_per_sample > 0
          ? std::to_string(o.plant.erk_fixed_steps_per_sample) + " fixed steps per sample"
          : "rtol " + fmt("%g", o.plant.rtol) + ", atol " + fmt("%g", o.plant.atol);
  os << "  run        " << fmt("%g", result.simulated_time_s) << " s at dt " << fmt("%g", o.dt_s) << " s, "
     << accuracy << ", gravity " << fmt("%g", o.plant.params.gravity_mps2(0)) << ","
     << fmt("%g", o.plant.params.gravity_mps2(1)) << " m/s^2: " << facts.rows_written << " rows -> "
     << c.out_path << "\n";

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
