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

const cli::ChoiceTable<fingersmc::FilterStart>& filterStartChoices() {
  static const cli::ChoiceTable<fingersmc::FilterStart> table = {{"gravity", fingersmc::FilterStart::gravity},
                                                                 {"zero", fingersmc::FilterStart::zero}};
  return table;
}

/// A gain of one controller (one value or one per joint).
Option gain(const char* key, const char* metavar, fingersmc::JointVector<double> CliOptions::*m,
            const Domain& d, const char* controller, const char* field, const char* header) {
  return cli::jointOption<CliOptions>(key, metavar, member(m), d)
      .group(Group::controller)
      .controllers({controller})
      .fields({field})
      .note(header);
}

void addRunRows(cli::OptionTable<CliOptions>& t) {
  t.add(cli::referenceOption<CliOptions>());
  t.add(cli::durationOption<CliOptions>());
  t.add(cli::dtOption<CliOptions>());
  t.add(cli::wholeOption<CliOptions>("fit-order", "N", member(&CliOptions::fit_order), 0,
                                     fingersmc::PolynomialReference<double>::kMaxOrder)
            .summary("Order of the least-squares polynomial fitted to each joint")
            .note("paper section 4")
            .fields({"reference.order"}));
}

void addSmcRows(cli::OptionTable<CliOptions>& t) {
  t.add(cli::controllerOption<CliOptions>());
  t.add(cli::jointOption<CliOptions>("lambda", "L|L1,L2,L3", member(&CliOptions::lambda_per_s),
                                     Domain::positive())
            .group(Group::controller)
            .controllers({"smc", "smc-model"})
            .summary("Sliding-surface slopes Lambda")
            .unit("1/s")
            .note("spec 7")
            .fields({"smc.lambda_per_s", "smc_model.lambda_per_s"}));
  t.add(cli::jointOption<CliOptions>("gamma", "G|G1,G2,G3", member(&CliOptions::gamma_per_s),
                                     Domain::positive())
            .group(Group::controller)
            .controllers({"smc", "smc-model"})
            .summary("Reaching gains Gamma")
            .unit("1/s")
            .note("paper Table 2")
            .fields({"smc.gamma_per_s", "smc_model.gamma_per_s"}));
  t.add(cli::numberOption<CliOptions>("filter-tau", "S", member(&CliOptions::filter_tau_s),
                                      Domain::nonNegative())
            .group(Group::controller)
            .controllers({"smc"})
            .summary("Time constant T of the equivalent-control filter")
            .unit("s")
            .detail(" (0: no filtering)")
            .note("paper Table 2")
            .fields({"smc.filter_tau_s"}));
  t.add(
      cli::choiceOption<CliOptions>("init-ueq", filterStartChoices(), member(&CliOptions::init_ueq))
          .group(Group::controller)
          .controllers({"smc"})
          .summary("Start of the filter state u_eq_hat and u_-1: G(theta(0)) of the controller's model, or 0")
          .note("spec 7")
          .fields({"smc.filter_start"}));
}

void addBaselineRows(cli::OptionTable<CliOptions>& t) {
  const Domain pos = Domain::positive();
  const Domain nonneg = Domain::nonNegative();
  t.add(gain("boundary-layer", "PHI|P1,P2,P3", &CliOptions::boundary_layer_rad_s, pos, "smc-model",
             "smc_model.boundary_layer_rad_s", "model_sliding_mode.hpp")
            .summary("Boundary-layer widths Phi on sigma (paper eq. 14)")
            .unit("rad/s"));
  t.add(gain("ctc-kp", "KP|KP1,KP2,KP3", &CliOptions::ctc_kp_per_s2, pos, "ctc", "ctc.kp_per_s2",
             "computed_torque.hpp")
            .summary("Stiffness Kp of the error dynamics")
            .unit("1/s^2"));
  t.add(gain("ctc-kd", "KD|KD1,KD2,KD3", &CliOptions::ctc_kd_per_s, pos, "ctc", "ctc.kd_per_s",
             "computed_torque.hpp")
            .summary("Damping Kd of the error dynamics")
            .unit("1/s"));
  t.add(gain("pid-kp", "KP|KP1,KP2,KP3", &CliOptions::pid_kp_Nm_per_rad, nonneg, "pid", "pid.kp_Nm_per_rad",
             "pid.hpp")
            .summary("Proportional gains Kp")
            .unit("N m/rad"));
  t.add(gain("pid-ki", "KI|KI1,KI2,KI3", &CliOptions::pid_ki_Nm_per_rad_s, nonneg, "pid",
             "pid.ki_Nm_per_rad_s", "pid.hpp")
            .summary("Integral gains Ki")
            .unit("N m/(rad s)"));
  t.add(gain("pid-kd", "KD|KD1,KD2,KD3", &CliOptions::pid_kd_Nms_per_rad, nonneg, "pid", "pid.kd_Nms_per_rad",
             "pid.hpp")
            .summary("Derivative gains Kd on the error rate")
            .unit("N m s/rad"));
  t.add(gain("pid-integral-limit", "I|I1,I2,I3", &CliOptions::pid_integral_limit_Nm, nonneg, "pid",
             "pid.integral_limit_Nm", "pid.hpp")
            .summary("Bound on the integral torque |I_k| (anti-windup clamp)")
            .unit("N m"));
  t.add(cli::switchOption<CliOptions>("pid-no-gravity-ff", member(&CliOptions::pid_gravity_feedforward), true)
            .group(Group::controller)
            .controllers({"pid"})
            .summary("No gravity feed-forward G(theta) of the controller's model"));
  t.add(
      cli::numberOption<CliOptions>("model-scale", "K", member(&CliOptions::model_scale), Domain::positive())
          .group(Group::controller)
          .summary("The controller's model masses and inertias times K (the plant keeps Table 1)")
          .fields({"model_scale"}));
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
  addSmcRows(t);
  addBaselineRows(t);
  addPlantRows(t);
  addFaultRows(t);
  t.add(cli::outOption<CliOptions>("Trace CSV to write, one row per control sample"));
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

const char* filterStartName(fingersmc::FilterStart s) { return cli::choiceName(filterStartChoices(), s); }

}  // namespace finger_sim
