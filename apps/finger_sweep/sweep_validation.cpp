// SPDX-License-Identifier: BSD-3-Clause
#include "sweep_validation.hpp"

#include <string>

#include "library_refusal.hpp"
#include "sweep_runner.hpp"

namespace finger_sweep {

namespace sim = fingersmc::sim;

void validateScenarios(const SweepOptions& options, const fingersmc::PolynomialReference<double>& reference) {
  RunDraw draw = drawRun(options.ranges, options.seed, 0);
  for (int corner = 0; corner < 2; ++corner) {
    const auto& r = options.ranges;
    auto pick = [corner](const Range& range) { return corner == 0 ? range.min : range.max; };
    const double scale = corner == 0 ? 1.0 - r.model_error_fraction : 1.0 + r.model_error_fraction;
    for (fingersmc::JointVector<double>* v :
         {&draw.mass_scale, &draw.inertia_scale, &draw.length_scale, &draw.viscous_scale}) {
      v->setConstant(scale);
    }
    draw.fault_mu_Nm = pick(r.fault_mu_Nm);
    draw.fault_time_s = pick(r.fault_time_s);
    draw.angle_noise_std_rad = pick(r.angle_noise_std_rad);
    draw.rate_noise_std_rad_s = pick(r.rate_noise_std_rad_s);
    draw.angle_quantum_rad = pick(r.angle_quantum_rad);
    if (r.force_limited) draw.force_limit_N = pick(r.force_limit_N);
    const sim::ScenarioOptions o = scenarioForRun(options, reference, draw);
    const fingersmc::ValidationReport report = sim::ScenarioOptions::validate(o);
    if (!report.ok()) {
      const std::string field = report[0].field;
      if (field == "controller") {
        throw UsageError(std::string("--controller: ") + sim::controllerName(options.controller) + ": " +
                         report[0].problem);
      }
      // A field an option sets is named by its flag; the others (a drawn
      // model out of the library's bounds) by the scenario's field.
      if (!fingersmc::cli::flagOfField(sweepOptionInfos(), field).empty()) {
        throw UsageError(fingersmc::cli::refusalLine(sweepOptionInfos(), report));
      }
      throw UsageError("the scenario does not validate: " + sim::describe(report));
    }
  }
}

}  // namespace finger_sweep
