// SPDX-License-Identifier: BSD-3-Clause
// finger_sim's options, each described once, in --help's order: the rows
// shared with finger_sweep (run_options.hpp) and finger_sim's own.
#include "cli_options.hpp"
#include "fingersmc/reference.hpp"

namespace finger_sim {
namespace {

namespace cli = fingersmc::cli;
using cli::Domain;
using cli::Group;
using cli::member;
using Option = cli::Option<CliOptions>;

const cli::ChoiceTable<fingersmc::sim::ControllerScalar>& scalarChoices();

void addRunRows(cli::OptionTable<CliOptions>& t) {
  t.add(cli::referenceOption<CliOptions>());
  t.add(cli::durationOption<CliOptions>());
  t.add(cli::dtOption<CliOptions>());
  t.add(cli::wholeOption<CliOptions>("fit-order", "N", member(&CliOptions::fit_order), 0,
                                     fingersmc::PolynomialReference<double>::kMaxOrder)
            .summary("Order of the least-squares polynomial fitted to each joint")
            .note("paper section 4")
            .fields({"reference.order"}));
  t.add(cli::maxAngleOption<CliOptions>());
  t.add(cli::maxFaultsOption<CliOptions>());
}

void addControllerRows(cli::OptionTable<CliOptions>& t) {
  t.add(cli::controllerOption<CliOptions>());
  cli::addControllerGainRows(t);
  t.add(
      cli::numberOption<CliOptions>("model-scale", "K", member(&CliOptions::model_scale), Domain::positive())
          .group(Group::controller)
          .summary("The controller's model masses and inertias times K (the plant keeps Table 1)")
          .fields({"model_scale"}));
  t.add(cli::choiceOption<CliOptions>("scalar", scalarChoices(), member(&CliOptions::controller_scalar))
            .group(Group::controller)
            .summary("The controller's scalar type: double, or float as on a microcontroller's FPU (state "
                     "and reference rounded to float each sample; the plant stays double)")
            .fields({"controller_scalar"}));
}

const cli::ChoiceTable<fingersmc::sim::ControllerScalar>& scalarChoices() {
  using fingersmc::sim::ControllerScalar;
  static const cli::ChoiceTable<ControllerScalar> table = [] {
    cli::ChoiceTable<ControllerScalar> t;
    for (const auto& e : fingersmc::sim::kControllerScalarNames) t.push_back({e.name, e.value});
    return t;
  }();
  return table;
}

Option pilOption() {
  Option o;
  o.info.key = "pil";
  o.info.metavar = "qemu|serial:PATH";
  o.apply = [](const cli::RawValue& r, CliOptions& c) {
    const std::string t = cli::trimmed(r.text);
    const std::string serial = "serial:";
    if (t == "qemu") {
      c.pil = PilTarget::qemu;
    } else if (t.compare(0, serial.size(), serial) == 0 && t.size() > serial.size()) {
      c.pil = PilTarget::serial;
      c.pil_serial_path = t.substr(serial.size());
    } else {
      cli::fail(r.source, "expected qemu or serial:PATH (got '" + t + "')");
    }
  };
  // Not in all_keys.toml: a mutated config file must not start QEMU.
  o.show_example = [](const CliOptions&) { return std::string(); };
  return std::move(o)
      .group(Group::controller)
      .summary(
          "Processor-in-the-loop: the SMC runs as float firmware, lock-step, on QEMU's mps2-an386 "
          "(started and ended by finger_sim) or on a board behind the serial port PATH; the trace gets "
          "the column fw_step_cycles")
      .defaultText("off");
}

void addPilRows(cli::OptionTable<CliOptions>& t) {
  t.add(pilOption());
  t.add(cli::pathOption<CliOptions>("pil-image", member(&CliOptions::pil_image))
            .group(Group::controller)
            .summary("The firmware QEMU runs (--pil qemu)")
            .defaultText("the build tree's tests/pil-cm4/pil_firmware.elf")
            .example(""));
  t.add(cli::wholeOption<CliOptions>("baud", "N", member(&CliOptions::baud), 1L, 4000000L)
            .group(Group::controller)
            .summary("The serial port's rate (--pil serial:PATH), one termios knows")
            .unit("Bd")
            .example(""));
  t.add(cli::numberOption<CliOptions>("pil-timeout", "S", member(&CliOptions::pil_timeout_s),
                                      Domain::positive())
            .group(Group::controller)
            .summary("Longest wait for each of the firmware's answers (--pil)")
            .unit("s")
            .example(""));
  t.add(cli::numberOption<CliOptions>("pil-clock-hz", "HZ", member(&CliOptions::pil_clock_hz),
                                      Domain::positive())
            .group(Group::controller)
            .summary("Processor clock for the summary's share of the sample period (--pil)")
            .unit("Hz")
            .note("mps2-an386")
            .example(""));
}

Option gravityOption() {
  Option o;
  o.info.key = "gravity";
  o.info.metavar = "GX,GY";
  o.apply = [](const cli::RawValue& r, CliOptions& c) {
    const auto v = cli::parseList(r, 2, 2, Domain::any());
    c.gravity_mps2 = {v[0], v[1]};
  };
  auto text = [](const CliOptions& c) {
    return cli::compactNumber(c.gravity_mps2(0)) + "," + cli::compactNumber(c.gravity_mps2(1));
  };
  o.show_default = text;
  o.show_example = [text](const CliOptions& c) { return "[" + text(c) + "]"; };
  return std::move(o)
      .group(Group::plant)
      .summary(
          "Gravity in the base frame (x along the metacarpal, y to the palm side), for plant and controller")
      .unit("m/s^2")
      .note("spec 2")
      .fields({"plant.params.gravity_mps2"});
}

void addPlantRows(cli::OptionTable<CliOptions>& t) {
  t.add(cli::integratorOption<CliOptions>());
  t.add(cli::rtolOption<CliOptions>());
  t.add(cli::atolOption<CliOptions>());
  t.add(cli::erkStepsOption<CliOptions>());
  t.add(cli::etdStepsOption<CliOptions>());
  t.add(gravityOption());
}

void addFaultRows(cli::OptionTable<CliOptions>& t) {
  t.add(
      cli::numberOption<CliOptions>("fault-mu", "NM", member(&CliOptions::fault_mu_Nm), Domain::nonNegative())
          .group(Group::fault)
          .summary("Coulomb friction of the PIP fault (paper eq. 17)")
          .unit("N m")
          .note("spec 7")
          .fields({"plant.fault.mu_Nm"}));
  t.add(cli::numberOption<CliOptions>("fault-time", "S", member(&CliOptions::fault_time_s),
                                      Domain::nonNegative())
            .group(Group::fault)
            .summary("Time the PIP fault switches on")
            .unit("s")
            .note("paper section 4")
            .fields({"plant.fault.time_s"}));
  t.add(cli::noFaultOption<CliOptions>());
  t.add(cli::choiceOption<CliOptions>("friction", cli::frictionChoices(), member(&CliOptions::friction))
            .group(Group::fault)
            .summary("Fault friction model: exact stick-slip (spec 3) or a regularized tanh")
            .fields({"plant.fault.model"}));
}

cli::OptionTable<CliOptions> makeTable() {
  cli::OptionTable<CliOptions> t;
  addRunRows(t);
  addControllerRows(t);
  addPilRows(t);
  addPlantRows(t);
  addFaultRows(t);
  t.add(cli::outOption<CliOptions>("Trace CSV to write, one row per control sample"));
  t.add(
      cli::switchOption<CliOptions>("keep-partial", member(&CliOptions::keep_partial))
          .group(Group::output)
          .summary("When the run fails (diverged, integrator failure), keep the trace up to the last sample "
                   "for diagnosis instead of writing none"));
  t.add(cli::quietOption<CliOptions>());
  return t;
}

}  // namespace

const cli::OptionTable<CliOptions>& simOptionTable() {
  static const cli::OptionTable<CliOptions> table = makeTable();
  return table;
}

const std::vector<cli::OptionInfo>& simOptionInfos() {
  static const std::vector<cli::OptionInfo> infos = simOptionTable().infos(CliOptions{});
  return infos;
}

}  // namespace finger_sim
