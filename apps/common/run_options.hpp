// SPDX-License-Identifier: BSD-3-Clause
// The options both command lines share (run length, controller,
// integrator and its tolerances, reference, output, fault switch, quiet),
// each declared once as a row builder for either program's options struct,
// which derives from RunSettings; each program adds them in its order.
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "controller_options.hpp"
#include "fingersmc/sim/plant.hpp"
#include "fingersmc/sim/scenario.hpp"
#include "option_table.hpp"

namespace fingersmc::cli {

/// The settings of a run both programs have, SI units. The defaults are the
/// library's (the paper scenario, spec 7); tolerances without a value keep
/// the simulator's own.
struct RunSettings {
  std::string reference_path;  ///< resolved: --reference or the shipped data
  bool reference_given = false;
  std::string out_path;  ///< the program sets its default
  double duration_s = sim::ScenarioOptions{}.duration_s;
  double dt_s = sim::ScenarioOptions{}.dt_s;
  sim::ControllerOptions
      controller{};  ///< the controller and its gains (the registry's first: the paper's SMC)
  sim::Integrator integrator = sim::PlantOptions{}.integrator;
  std::optional<double> rtol;  ///< empty: sim::PlantOptions' default
  std::optional<double> atol;  ///< empty: sim::PlantOptions' default
  int erk_fixed_steps = sim::PlantOptions{}.erk_fixed_steps_per_sample;  ///< 0: adaptive
  int etd_steps = sim::PlantOptions{}.etd_steps_per_sample;
  bool fault_enabled = true;            ///< false with --no-fault
  sim::DivergenceOptions divergence{};  ///< when a run counts as diverged and stops
  bool quiet = false;                   ///< no summary
};

// The names of the plant's enums on the command line, from plant.hpp's
// name tables (kIntegratorNames, kFrictionModelNames).
const ChoiceTable<sim::Integrator>& integratorChoices();
const ChoiceTable<sim::FrictionModel>& frictionChoices();

/// "erk", "tanh": a value's name as on the command line.
inline const char* integratorName(sim::Integrator i) { return choiceName(integratorChoices(), i); }
inline const char* frictionName(sim::FrictionModel f) { return choiceName(frictionChoices(), f); }

/// Refuses --no-fault given with --fault-mu or --fault-time at the same
/// level (both on the command line, or both in one file).
void refuseFaultConflict(const RawValues& level);

/// "6.283185307179586" or "none" (infinity).
std::string maxAngleText(double max_abs_angle_rad);

/// The relative tolerance's domain: the simulator's (PlantOptions::validate).
Domain rtolDomain();

// The shared rows, for a Target derived from RunSettings; each program
// adds them in its --help order.

template <class T>
Option<T> referenceOption() {
  Option<T> o =
      pathOption<T>("reference", member(&RunSettings::reference_path))
          .summary("Reference CSV (t_s,mcp_deg,pip_deg,dip_deg; data/README.md), fitted by a polynomial")
          .defaultText("the shipped index_finger_closing.csv (see DEFAULT REFERENCE below)")
          .example("\"index_finger_closing.csv\"")
          .fields({"reference"});
  o.apply = [](const RawValue& r, T& t) {
    if (trimmed(r.text).empty()) fail(r.source, "expected a file name (got an empty value)");
    t.reference_path = r.text;
    t.reference_given = true;
  };
  return o;
}

template <class T>
Option<T> durationOption() {
  return numberOption<T>("duration", "S", member(&RunSettings::duration_s), Domain::positive())
      .summary("Simulated time")
      .unit("s")
      .note("the last data sample, spec 7")
      .fields({"duration_s"});
}

template <class T>
Option<T> dtOption() {
  return numberOption<T>("dt", "S", member(&RunSettings::dt_s), Domain::positive())
      .summary("Control sampling time")
      .unit("s")
      .detail(", at most the duration")
      .note("1 kHz, spec 7")
      .fields({"dt_s", "smc.dt_s", "smc_model.dt_s", "ctc.dt_s", "pid.dt_s"});
}

/// --max-angle: the largest |theta| a run may reach before it counts as
/// diverged; "none" for no limit.
template <class T>
Option<T> maxAngleOption() {
  Option<T> o;
  o.info.key = "max-angle";
  o.info.metavar = "RAD|none";
  o.info.domain = "RAD > 0, or none";
  o.apply = [](const RawValue& r, T& t) {
    t.divergence.max_abs_angle_rad = trimmed(r.text) == "none" ? std::numeric_limits<double>::infinity()
                                                               : parseNumber(r, Domain::positive());
  };
  o.show_default = [](const T& t) { return maxAngleText(t.divergence.max_abs_angle_rad); };
  o.show_example = [](const T& t) { return "\"" + maxAngleText(t.divergence.max_abs_angle_rad) + "\""; };
  return std::move(o)
      .summary(
          "A run whose joint angle leaves [-RAD, RAD] has diverged: it stops with one line naming the "
          "sample, "
          "joint and angle")
      .unit("rad")
      .note("2 pi: a finger joint never turns a whole revolution")
      .fields({"divergence.max_abs_angle_rad"});
}

/// The largest --max-faults accepted: far beyond any run's length in samples.
inline constexpr long kMaxFaultLimit = 1'000'000'000L;

/// --max-faults: consecutive rejected measurements before a run counts as
/// diverged; 0 for no limit.
template <class T>
Option<T> maxFaultsOption() {
  return wholeOption<T>(
             "max-faults", "N", [](auto& t) -> auto& { return t.divergence.max_consecutive_faults; }, 0L,
             kMaxFaultLimit)
      .summary(
          "A run whose controller rejects N measurements in a row (holding its last output) has diverged; "
          "0: no limit")
      .fields({"divergence.max_consecutive_faults"});
}

template <class T>
Option<T> integratorOption() {
  return choiceOption<T>("integrator", integratorChoices(), member(&RunSettings::integrator))
      .group(Group::plant)
      .summary(
          "Plant integrator: CVODE (the reference path); Dormand-Prince ERK stepped by fingersmc's own "
          "loop, adaptive (error-controlled with --rtol and --atol) or with --erk-steps N fixed steps; or "
          "the exponential ETDRK4, which integrates the fast viscous mode exactly, with --etd-steps N fixed "
          "steps until the finger moves fast, then adaptive ERK for the rest of the run")
      .fields({"plant.integrator"});
}

/// --rtol or --atol: the simulator's default (sim::PlantOptions) unless given.
template <class T>
Option<T> toleranceOption(const char* key, const char* metavar, std::optional<double> RunSettings::*m,
                          const Domain& d, double library_default) {
  return numberOption<T>(key, metavar, member(m), d)
      .group(Group::plant)
      .defaultText(compactNumber(library_default))
      .note("sim::PlantOptions")
      .example(compactNumber(library_default));
}

template <class T>
Option<T> rtolOption() {
  return toleranceOption<T>("rtol", "R", &RunSettings::rtol, rtolDomain(), sim::PlantOptions{}.rtol)
      .summary("Relative tolerance of the integrator")
      .fields({"plant.rtol"});
}

template <class T>
Option<T> atolOption() {
  return toleranceOption<T>("atol", "A", &RunSettings::atol, Domain::positive(), sim::PlantOptions{}.atol)
      .summary("Absolute tolerance of the integrator")
      .unit("rad, rad/s")
      .fields({"plant.atol"});
}

template <class T>
Option<T> erkStepsOption() {
  return wholeOption<T>("erk-steps", "N", member(&RunSettings::erk_fixed_steps), 0,
                        sim::kMaxErkFixedStepsPerSample)
      .group(Group::plant)
      .integrators({"erk"})
      .summary(
          "N fixed, equal Dormand-Prince steps per sample instead of adaptive ones (no error control: "
          "rtol and atol are not used; docs/performance.md compares cost and accuracy)")
      .detail("; 0: adaptive")
      .fields({"plant.erk_fixed_steps_per_sample"});
}

template <class T>
Option<T> etdStepsOption() {
  return wholeOption<T>("etd-steps", "N", member(&RunSettings::etd_steps), 1, sim::kMaxErkFixedStepsPerSample)
      .group(Group::plant)
      .integrators({"etd"})
      .summary(
          "N fixed, equal exponential steps per sample, no error control (the error falls as 1/N^4; "
          "rtol and atol apply once the finger moves so fast that the run switches to adaptive ERK; "
          "docs/performance.md compares cost and accuracy)")
      .fields({"plant.etd_steps_per_sample"});
}

template <class T>
Option<T> noFaultOption() {
  return switchOption<T>("no-fault", member(&RunSettings::fault_enabled), true)
      .group(Group::fault)
      .summary("Run without the PIP fault (conflicts with --fault-mu and --fault-time)")
      .fields({"plant.fault.enabled"});
}

/// --out: `what` says what the file holds.
template <class T>
Option<T> outOption(const std::string& what) {
  return pathOption<T>("out", member(&RunSettings::out_path))
      .group(Group::output)
      .summary(what + "; - writes it to standard output (the summary then goes to stderr)");
}

template <class T>
Option<T> quietOption() {
  return switchOption<T>("quiet", member(&RunSettings::quiet))
      .group(Group::output)
      .summary("Print no summary (errors still go to stderr)");
}

}  // namespace fingersmc::cli
