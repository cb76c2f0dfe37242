// SPDX-License-Identifier: BSD-3-Clause
// finger_sim's command line and config file: every flag of issue 4, parsed
// with CLI11 into strings and converted here, so that each bad value gets
// one line naming the flag (or file:line and key) and what is wrong.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "fingersmc/types.hpp"

namespace finger_sim {

/// Bad input on the command line or in a config file: what() is the whole
/// line to print after "finger_sim: " (exit status 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class ControllerKind { smc, smc_model, ctc, pid };
enum class FrictionKind { exact, tanh };
enum class IntegratorKind { cvode, erk };
enum class FilterStartKind { gravity, zero };

/// Everything one run needs, SI units. The defaults are the paper scenario
/// (spec 7); tolerances without a value on the command line keep the
/// simulator's own defaults (empty optional).
struct CliOptions {
  std::string reference_path;               ///< resolved: --reference or the shipped data
  bool reference_given = false;             ///< true when the user named a reference file
  std::string out_path = "finger_sim.csv";  ///< trace destination
  double duration_s = 0.96;                 ///< spec 7: the last data sample
  double dt_s = 0.001;                      ///< spec 7: 1 kHz
  fingersmc::JointVector<double> lambda_per_s = fingersmc::JointVector<double>::Constant(50.0);  // spec 7
  fingersmc::JointVector<double> gamma_per_s{200.0, 400.0, 600.0};  ///< paper Table 2
  double filter_tau_s = 0.001;                                      ///< paper Table 2
  double fault_mu_Nm = 5e-4;                                        ///< spec 7
  double fault_time_s = 0.5;                                        ///< paper section 4
  bool fault_enabled = true;                                        ///< false with --no-fault
  FrictionKind friction = FrictionKind::exact;
  FilterStartKind init_ueq = FilterStartKind::gravity;  ///< spec 7
  double model_scale = 1.0;                             ///< controller's masses and inertias times this
  fingersmc::Vector2<double> gravity_mps2{0.0, -9.81};  ///< spec 2
  ControllerKind controller = ControllerKind::smc;
  IntegratorKind integrator = IntegratorKind::cvode;
  std::optional<double> rtol;  ///< empty: the simulator's default
  std::optional<double> atol;  ///< empty: the simulator's default
  int erk_fixed_steps = 0;     ///< --erk-steps: fixed ERK steps per sample (0: adaptive)
  // Gains of the baselines (--boundary-layer, --ctc-*, --pid-*); empty: the
  // controller's own default (its Options in include/fingersmc/).
  std::optional<fingersmc::JointVector<double>> boundary_layer_rad_s;   ///< smc-model: Phi
  std::optional<fingersmc::JointVector<double>> ctc_kp_per_s2;          ///< ctc: Kp
  std::optional<fingersmc::JointVector<double>> ctc_kd_per_s;           ///< ctc: Kd
  std::optional<fingersmc::JointVector<double>> pid_kp_Nm_per_rad;      ///< pid: Kp
  std::optional<fingersmc::JointVector<double>> pid_ki_Nm_per_rad_s;    ///< pid: Ki
  std::optional<fingersmc::JointVector<double>> pid_kd_Nms_per_rad;     ///< pid: Kd
  std::optional<fingersmc::JointVector<double>> pid_integral_limit_Nm;  ///< pid: I_max
  bool pid_gravity_feedforward = true;                                  ///< false with --pid-no-gravity-ff
  int fit_order = 6;                                                    ///< paper section 4
  bool quiet = false;                                                   ///< no summary on stdout
  std::string config_path;                                              ///< the --config file, if any
};

/// What parseCommandLine() asks main to do.
enum class ParseOutcome { run, exit_success };

/// The largest number of sample intervals N accepted (the runner's
/// sim::sampleCount: N = ceil(duration / dt - 1e-9), rows k = 0..N): about
/// 6 GB of trace and several minutes of CVODE. A larger run is refused with
/// the estimate rather than left to run for hours or fill the disk.
inline constexpr long long kMaxSamples = 10'000'000;

/// Parses argv (and the --config file it names). On --help or --version the
/// text is printed to stdout and exit_success returned. Throws UsageError.
ParseOutcome parseCommandLine(int argc, const char* const* argv, CliOptions& out);

/// The default reference file: <exe>/../share/fingersmc/index_finger_closing.csv
/// when installed, else the source tree's data/ folder (compile definition
/// FINGERSMC_SOURCE_DATA_DIR). Empty when neither exists.
std::string defaultReferencePath();

/// Short names for the summary ("smc", "exact", ...).
const char* toString(ControllerKind k);
const char* toString(FrictionKind k);
const char* toString(IntegratorKind k);
const char* toString(FilterStartKind k);

}  // namespace finger_sim
