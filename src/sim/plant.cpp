// SPDX-License-Identifier: BSD-3-Clause
// The SUNDIALS plant: paper eq. (1) with the PIP Coulomb friction of paper
// eq. (17) and the stick-slip rules of spec 3. The sampled input is held
// constant; the integrator is restarted at every sample, at t_fault and at
// every stick/slip event, so no discontinuity is ever stepped over.
#include "fingersmc/sim/plant.hpp"

#include <arkode/arkode_erkstep.h>
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

#include "fingersmc/dynamics.hpp"

namespace fingersmc::sim {

const char* toString(Integrator v) noexcept { return v == Integrator::cvode ? "cvode" : "erk"; }
const char* toString(CvodeMethod v) noexcept {
  return v == CvodeMethod::adams_functional ? "adams_functional" : "bdf_newton";
}
const char* toString(FrictionModel v) noexcept { return v == FrictionModel::exact ? "exact" : "tanh"; }
const char* toString(PipPhase v) noexcept {
  switch (v) {
    case PipPhase::no_fault:
      return "no_fault";
    case PipPhase::sliding:
      return "sliding";
    case PipPhase::stuck:
      return "stuck";
  }
  return "unknown";
}

ValidationReport PlantOptions::validate(const PlantOptions& o) {
  ValidationReport r;
  appendPrefixed(r, fingersmc::validate(o.params), "params.");
  // Tolerances below 1e-15 ask for more than double precision holds.
  if (!std::isfinite(o.rtol) || !(o.rtol >= 1e-15) || !(o.rtol < 1.0))
    r.add("rtol", -1, "must be in [1e-15, 1)", o.rtol);
  if (!std::isfinite(o.atol) || !(o.atol > 0.0)) r.add("atol", -1, "must be positive and finite", o.atol);
  if (o.max_steps_per_sample < 1)
    r.add("max_steps_per_sample", -1, "must be at least 1", static_cast<double>(o.max_steps_per_sample));
  // The report keeps the message pointer: a literal, checked against the bound.
  static_assert(kMaxErkFixedStepsPerSample == 100000, "update the message below");
  if (o.erk_fixed_steps_per_sample < 0 || o.erk_fixed_steps_per_sample > kMaxErkFixedStepsPerSample)
    r.add("erk_fixed_steps_per_sample", -1, "must be between 0 (adaptive) and 100000",
          static_cast<double>(o.erk_fixed_steps_per_sample));
  if (o.erk_fixed_steps_per_sample > o.max_steps_per_sample)
    r.add("erk_fixed_steps_per_sample", -1, "must not exceed max_steps_per_sample",
          static_cast<double>(o.erk_fixed_steps_per_sample));
  if (o.erk_fixed_steps_per_sample > 0 && o.integrator != Integrator::erk)
    r.add("erk_fixed_steps_per_sample", -1, "applies to the erk integrator only",
          static_cast<double>(o.erk_fixed_steps_per_sample));
  if (!std::isfinite(o.fault.mu_Nm) || o.fault.mu_Nm < 0.0)
    r.add("fault.mu_Nm", -1, "must be finite and not negative", o.fault.mu_Nm);
  if (!std::isfinite(o.fault.time_s)) r.add("fault.time_s", -1, "must be finite", o.fault.time_s);
  if (!std::isfinite(o.fault.tanh_rate_scale_rad_s) || !(o.fault.tanh_rate_scale_rad_s > 0.0))
    r.add("fault.tanh_rate_scale_rad_s", -1, "must be positive and finite", o.fault.tanh_rate_scale_rad_s);
  return r;
}

namespace {

constexpr int kStates = 6;               // theta (3), omega (3)
constexpr int kEnergyStates = 3;         // input work, viscous loss, fault work
constexpr int kRoots = 2;                // see Plant::Impl::roots()
constexpr int kMaxEventsPerSample = 64;  // more is chattering: an error, not a result

std::string num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string stateText(const JointState<double>& x) {
  return "theta = [" + num(x.theta(0)) + ", " + num(x.theta(1)) + ", " + num(x.theta(2)) +
         "] rad, omega = [" + num(x.omega(0)) + ", " + num(x.omega(1)) + ", " + num(x.omega(2)) + "] rad/s";
}

// The flag name strings of SUNDIALS are malloc'ed by the Get*FlagName calls.
std::string takeName(char* name) {
  std::string s = name != nullptr ? name : "UNKNOWN";
  std::free(name);
  return s;
}

}  // namespace

struct Plant::Impl {
  PlantOptions opt;
  Model<double> model;
  int n = kStates;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* cvode = nullptr;
  void* erk = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  int roots_installed = 0;

  JointState<double> state{};
  double t = 0.0;
  JointVector<double> u = JointVector<double>::Zero();
  PipPhase phase = PipPhase::no_fault;
  double slide_sign = 1.0;  // sign of th2' while sliding (exact model)
  bool cold = true;         // no step-size hint yet
  double step_hint = 0.0;
  double dt_sample = 0.0;  // length of the current sample interval
  SolverStats stats{};
  std::string last_message;  // SUNDIALS' text of the last error
  std::string last_warning;  // and of the last warning

  explicit Impl(const PlantOptions& o) : opt(o), model(o.params) {
    n = kStates + (o.energy_accounting ? kEnergyStates : 0);
    if (SUNContext_Create(nullptr, &ctx) != 0)
      throw std::runtime_error("fingersmc::sim::Plant: SUNContext_Create failed");
    y = N_VNew_Serial(n, ctx);
    if (y == nullptr) fail("N_VNew_Serial", -1);
    // Fused vector operations: a Runge-Kutta stage combination becomes one
    // loop instead of a chain of N_VLinearSum calls. With six states the
    // per-call overhead of SUNDIALS' vector kernels, not the arithmetic, is
    // the plant's cost (docs/performance.md); the integrators' clones of y
    // inherit the setting.
    check(N_VEnableFusedOps_Serial(y, SUNTRUE), "N_VEnableFusedOps_Serial");
    N_VConst(0.0, y);
    int flag = 0;
    if (o.integrator == Integrator::cvode) {
      const bool bdf = o.cvode_method == CvodeMethod::bdf_newton;
      cvode = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, ctx);
      if (cvode == nullptr) fail("CVodeCreate", -1);
      flag = CVodeInit(cvode, &Impl::rhs, 0.0, y);
      check(flag, "CVodeInit");
      check(CVodeSetUserData(cvode, this), "CVodeSetUserData");
      check(CVodeSetErrHandlerFn(cvode, &Impl::errorHandler, this), "CVodeSetErrHandlerFn");
      check(CVodeSStolerances(cvode, o.rtol, o.atol), "CVodeSStolerances");
      check(CVodeSetMaxNumSteps(cvode, o.max_steps_per_sample), "CVodeSetMaxNumSteps");
      if (bdf) {
        // Dense direct solver with our own difference-quotient Jacobian
        // (CVODE's built-in one allocates an N_Vector per evaluation).
        A = SUNDenseMatrix(n, n, ctx);
        LS = SUNLinSol_Dense(y, A, ctx);
        if (A == nullptr || LS == nullptr) fail("SUNLinSol_Dense", -1);
        check(CVodeSetLinearSolver(cvode, LS, A), "CVodeSetLinearSolver");
        check(CVodeSetJacFn(cvode, &Impl::jacobian), "CVodeSetJacFn");
      } else {
        NLS = SUNNonlinSol_FixedPoint(y, 0, ctx);
        if (NLS == nullptr) fail("SUNNonlinSol_FixedPoint", -1);
        check(CVodeSetNonlinearSolver(cvode, NLS), "CVodeSetNonlinearSolver");
      }
    } else {
      erk = ERKStepCreate(&Impl::rhs, 0.0, y, ctx);
      if (erk == nullptr) fail("ERKStepCreate", -1);
      configureErk();
    }
  }

  ~Impl() {
    if (cvode != nullptr) CVodeFree(&cvode);
    if (erk != nullptr) ERKStepFree(&erk);
    if (NLS != nullptr) SUNNonlinSolFree(NLS);
    if (LS != nullptr) SUNLinSolFree(LS);
    if (A != nullptr) SUNMatDestroy(A);
    if (y != nullptr) N_VDestroy(y);
    if (ctx != nullptr) SUNContext_Free(&ctx);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void configureErk() {
    check(ERKStepSetUserData(erk, this), "ERKStepSetUserData");
    check(ERKStepSetErrHandlerFn(erk, &Impl::errorHandler, this), "ERKStepSetErrHandlerFn");
    // Dormand-Prince 5(4): in Debian's 6.4.1 the Verner and Fehlberg
    // tables of ERKStep were far less accurate than the same tables
    // stepped by hand (issue 4), Dormand-Prince is not affected.
    check(ERKStepSetTableNum(erk, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
    check(ERKStepSStolerances(erk, opt.rtol, opt.atol), "ERKStepSStolerances");
    check(ERKStepSetMaxNumSteps(erk, opt.max_steps_per_sample), "ERKStepSetMaxNumSteps");
  }

  // ---- physics ---------------------------------------------------------

  bool faultOnAt(double time) const noexcept {
    return opt.fault.enabled && opt.fault.mu_Nm > 0.0 && time >= opt.fault.time_s;
  }

  /// The friction torque f that keeps th2'' = 0 with th2' = 0 (spec 3):
  /// f = -(M^-1 h)_2 / (M^-1)_22, h = u - C - G.
  double holdingTorque(const JointVector<double>& theta, const JointVector<double>& omega,
                       const JointVector<double>& input) const noexcept {
    JointVector<double> w = omega;
    w(1) = 0.0;
    const Trig<double> tr(theta);
    const JointVector<double> h = input - coriolisVector(model, tr, w) - gravityVector(model, tr);
    const Ldlt3<double> L(massMatrix(model, tr));
    const JointVector<double> a = L.solve(h);
    const JointVector<double> minv_col = L.solve(JointVector<double>::Unit(1));
    return -a(1) / minv_col(1);
  }

  /// tau_d,2 in a given phase (spec 3, paper eq. (17)).
  double faultTorqueIn(PipPhase ph, double sign, const JointVector<double>& theta,
                       const JointVector<double>& omega, const JointVector<double>& input) const noexcept {
    switch (ph) {
      case PipPhase::no_fault:
        return 0.0;
      case PipPhase::stuck:
        return holdingTorque(theta, omega, input);
      case PipPhase::sliding:
        if (opt.fault.model == FrictionModel::tanh)
          return -opt.fault.mu_Nm * std::tanh(omega(1) / opt.fault.tanh_rate_scale_rad_s);
        return -opt.fault.mu_Nm * sign;
    }
    return 0.0;
  }

  /// The phase (and sliding sign) that holds right after `time` for the
  /// input `input`, given the phase before it (spec 3: stick when th2' is
  /// zero and |f| <= mu, slide towards sign(-f) otherwise).
  void classify(double time, const JointVector<double>& input, PipPhase& ph, double& sign) const noexcept {
    if (!faultOnAt(time)) {
      ph = PipPhase::no_fault;
      return;
    }
    if (opt.fault.model == FrictionModel::tanh) {
      ph = PipPhase::sliding;
      return;
    }
    const double mu = opt.fault.mu_Nm;
    if (ph != PipPhase::stuck && state.omega(1) != 0.0) {
      ph = PipPhase::sliding;
      sign = state.omega(1) > 0.0 ? 1.0 : -1.0;
      return;
    }
    const double f = holdingTorque(state.theta, state.omega, input);
    if (std::abs(f) <= mu) {
      ph = PipPhase::stuck;
    } else {
      ph = PipPhase::sliding;
      sign = f > 0.0 ? -1.0 : 1.0;  // the joint starts moving towards -f
    }
  }

  void enterPhaseAtBoundary() {
    const PipPhase before = phase;
    classify(t, u, phase, slide_sign);
    if (phase == PipPhase::stuck) state.omega(1) = 0.0;
    if (before != PipPhase::stuck && phase == PipPhase::stuck) ++stats.stick_events;
    if (before == PipPhase::stuck && phase == PipPhase::sliding) ++stats.slip_events;
  }

  // ---- SUNDIALS callbacks ----------------------------------------------

  static int rhs(sunrealtype /*t*/, N_Vector yv, N_Vector ydotv, void* user) {
    const Impl& self = *static_cast<const Impl*>(user);
    const double* yd = N_VGetArrayPointer(yv);
    double* dd = N_VGetArrayPointer(ydotv);
    const JointVector<double> theta(yd[0], yd[1], yd[2]);
    JointVector<double> omega(yd[3], yd[4], yd[5]);
    const bool stuck = self.phase == PipPhase::stuck;
    if (stuck) omega(1) = 0.0;
    const Trig<double> tr(theta);
    const JointVector<double> h =
        self.u - coriolisVector(self.model, tr, omega) - gravityVector(self.model, tr);  // paper eq. (1)
    const Ldlt3<double> L(massMatrix(self.model, tr));
    JointVector<double> acc;
    double tau2 = 0.0;
    if (stuck) {
      // Constrained: th2'' = 0 with the holding torque f (spec 3).
      const JointVector<double> a = L.solve(h);
      const JointVector<double> col = L.solve(JointVector<double>::Unit(1));
      tau2 = -a(1) / col(1);
      acc = a + tau2 * col;
      acc(1) = 0.0;
    } else {
      tau2 = self.faultTorqueIn(self.phase, self.slide_sign, theta, omega, self.u);
      JointVector<double> rhs_h = h;
      rhs_h(1) += tau2;
      acc = L.solve(rhs_h);
    }
    dd[0] = omega(0);
    dd[1] = omega(1);
    dd[2] = omega(2);
    dd[3] = acc(0);
    dd[4] = acc(1);
    dd[5] = acc(2);
    if (self.n > kStates) {
      dd[6] = self.u.dot(omega);                                               // input power
      dd[7] = omega.dot(self.model.params().viscous_Nms.cwiseProduct(omega));  // viscous loss
      dd[8] = tau2 * omega(1);                                                 // fault power
    }
    for (int i = 0; i < self.n; ++i) {
      if (!std::isfinite(dd[i])) return 1;  // recoverable: the integrator retries smaller
    }
    return 0;
  }

  /// Forward-difference Jacobian d(ydot)/dy into the dense matrix, using
  /// CVODE's work vectors: no allocation. Increment sqrt(eps) max(|y_j|, 1),
  /// CVODE's own choice up to the error weights.
  static int jacobian(sunrealtype t, N_Vector yv, N_Vector fy, SUNMatrix J, void* user, N_Vector tmp1,
                      N_Vector tmp2, N_Vector /*tmp3*/) {
    const Impl& self = *static_cast<const Impl*>(user);
    N_VScale(1.0, yv, tmp1);
    double* yp = N_VGetArrayPointer(tmp1);
    const double* f0 = N_VGetArrayPointer(fy);
    const double* f1 = N_VGetArrayPointer(tmp2);
    const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
    for (int j = 0; j < self.n; ++j) {
      const double saved = yp[j];
      const double inc = root_eps * std::max(std::abs(saved), 1.0);
      yp[j] = saved + inc;
      const int rf = rhs(t, tmp1, tmp2, user);
      yp[j] = saved;
      if (rf != 0) return rf;
      double* col = SUNDenseMatrix_Column(J, j);
      for (int i = 0; i < self.n; ++i) col[i] = (f1[i] - f0[i]) / inc;
    }
    return 0;
  }

  /// Root functions (spec 3): sliding: g0 = th2' (the stop), g1 = 1;
  /// stuck: g0 = mu - f, g1 = mu + f (breakaway at f = +mu or -mu).
  static int roots(sunrealtype /*t*/, N_Vector yv, sunrealtype* g, void* user) {
    const Impl& self = *static_cast<const Impl*>(user);
    const double* yd = N_VGetArrayPointer(yv);
    if (self.phase == PipPhase::stuck) {
      const JointVector<double> theta(yd[0], yd[1], yd[2]);
      const JointVector<double> omega(yd[3], 0.0, yd[5]);
      const double f = self.holdingTorque(theta, omega, self.u);
      g[0] = self.opt.fault.mu_Nm - f;
      g[1] = self.opt.fault.mu_Nm + f;
    } else {
      g[0] = yd[4];
      g[1] = 1.0;
    }
    return 0;
  }

  static void errorHandler(int error_code, const char* module, const char* function, char* msg, void* user) {
    Impl& self = *static_cast<Impl*>(user);
    if (error_code >= 0) {  // a warning: kept for the message of a later failure
      self.last_warning =
          std::string(function != nullptr ? function : "") + ": " + (msg != nullptr ? msg : "");
      return;
    }
    self.last_message = std::string(module != nullptr ? module : "") +
                        "::" + (function != nullptr ? function : "") + ": " + (msg != nullptr ? msg : "");
  }

  // ---- integration -------------------------------------------------------

  [[noreturn]] void fail(const char* what, int flag) const {
    throw SimulationError(
        std::string("fingersmc::sim::Plant: ") + what + " failed (flag " + std::to_string(flag) + ")", what,
        t, state);
  }
  void check(int flag, const char* what) const {
    if (flag < 0) fail(what, flag);
  }

  void loadY() noexcept {
    double* yd = N_VGetArrayPointer(y);
    for (int i = 0; i < kJoints; ++i) {
      yd[i] = state.theta(i);
      yd[kJoints + i] = state.omega(i);
    }
  }
  void storeY() noexcept {
    const double* yd = N_VGetArrayPointer(y);
    for (int i = 0; i < kJoints; ++i) {
      state.theta(i) = yd[i];
      state.omega(i) = yd[kJoints + i];
    }
    if (phase == PipPhase::stuck) state.omega(1) = 0.0;
  }

  bool needRoots() const noexcept {
    return phase != PipPhase::no_fault && opt.fault.model == FrictionModel::exact;
  }

  /// (Re)starts the integrator at (t, state) towards t_stop.
  void restart(double t_stop) {
    loadY();
    const int nroots = needRoots() ? kRoots : 0;
    int dir[kRoots] = {0, 0};
    if (phase == PipPhase::sliding) {
      dir[0] = slide_sign > 0.0 ? -1 : 1;  // th2' falling to 0 from its sign
    } else if (phase == PipPhase::stuck) {
      dir[0] = -1;  // mu - f falls through 0: f exceeds +mu
      dir[1] = -1;  // mu + f falls through 0: f falls below -mu
    }
    const bool use_hint = cvode != nullptr ? opt.cvode_step_hint : opt.erk_step_hint;
    const double hint = use_hint && !cold ? std::min(step_hint, t_stop - t) : 0.0;
    if (cvode != nullptr) {
      check(CVodeReInit(cvode, t, y), "CVodeReInit");
      if (nroots != roots_installed) {
        check(CVodeRootInit(cvode, nroots, nroots > 0 ? &Impl::roots : nullptr), "CVodeRootInit");
        // A root function that is zero at the restart (th2' = 0 after a
        // stop) is expected: no warning.
        if (nroots > 0) check(CVodeSetNoInactiveRootWarn(cvode), "CVodeSetNoInactiveRootWarn");
        roots_installed = nroots;
      }
      if (nroots > 0) check(CVodeSetRootDirection(cvode, dir), "CVodeSetRootDirection");
      check(CVodeSetInitStep(cvode, hint), "CVodeSetInitStep");
      check(CVodeSetStopTime(cvode, t_stop), "CVodeSetStopTime");  // again after every restart (6.4)
    } else {
      check(ERKStepReInit(erk, &Impl::rhs, t, y), "ERKStepReInit");
      if (nroots != roots_installed) {
        check(ERKStepRootInit(erk, nroots, nroots > 0 ? &Impl::roots : nullptr), "ERKStepRootInit");
        if (nroots > 0) check(ERKStepSetNoInactiveRootWarn(erk), "ERKStepSetNoInactiveRootWarn");
        roots_installed = nroots;
      }
      if (nroots > 0) check(ERKStepSetRootDirection(erk, dir), "ERKStepSetRootDirection");
      if (opt.erk_fixed_steps_per_sample > 0) {
        // Equal steps that end exactly at t_stop, none longer than dt / N
        // (the 1e-12 keeps a whole sample at N steps despite rounding).
        const double h_max = dt_sample / opt.erk_fixed_steps_per_sample;
        const double n_steps = std::max(1.0, std::ceil((t_stop - t) / h_max * (1.0 - 1e-12)));
        check(ERKStepSetFixedStep(erk, (t_stop - t) / n_steps), "ERKStepSetFixedStep");
      } else {
        check(ERKStepSetInitStep(erk, hint), "ERKStepSetInitStep");
      }
      check(ERKStepSetStopTime(erk, t_stop), "ERKStepSetStopTime");
    }
    ++stats.restarts;
  }

  /// Adds the counters of the run since the last restart.
  long collectStats() {
    long nst = 0, nfe = 0, netf = 0, nncf = 0, nje = 0;
    double hcur = 0.0;
    if (cvode != nullptr) {
      CVodeGetNumSteps(cvode, &nst);
      CVodeGetNumRhsEvals(cvode, &nfe);
      CVodeGetNumErrTestFails(cvode, &netf);
      CVodeGetNumNonlinSolvConvFails(cvode, &nncf);
      if (LS != nullptr) CVodeGetNumJacEvals(cvode, &nje);
      CVodeGetCurrentStep(cvode, &hcur);
    } else {
      ERKStepGetNumSteps(erk, &nst);
      ERKStepGetNumRhsEvals(erk, &nfe);
      ERKStepGetNumErrTestFails(erk, &netf);
      ERKStepGetCurrentStep(erk, &hcur);
    }
    stats.steps += nst;
    stats.rhs_evals += nfe;
    stats.error_test_failures += netf;
    stats.nonlinear_failures += nncf;
    stats.jacobian_evals += nje;
    if (nst > 0 && std::isfinite(hcur) && hcur > 0.0) {
      step_hint = hcur;
      cold = false;
    }
    return nst;
  }

  [[noreturn]] void integratorFailure(int flag, double t_reached) {
    const bool cv = cvode != nullptr;
    const std::string name = takeName(cv ? CVodeGetReturnFlagName(flag) : ERKStepGetReturnFlagName(flag));
    const double t_fail = std::isfinite(t_reached) ? t_reached : t;
    std::string msg =
        std::string(cv ? "CVODE" : "ARKODE ERKStep") + " failed at t = " + num(t_fail) + " s: " + name;
    if (!last_message.empty()) msg += " (" + last_message + ")";
    msg += "; state at t = " + num(t) + " s: " + stateText(state);
    throw SimulationError(msg, name, t_fail, state);
  }

  /// Integrates from t to t_stop with the phase fixed between events.
  long integrateSegment(double t_stop, long steps_so_far, int& events) {
    long steps = 0;
    while (t < t_stop) {
      // Too short for the integrator ("tout too close to t0"): the state
      // changes by O(eps): one explicit Euler step is exact enough.
      if (t_stop - t <= 1e3 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t))) {
        loadY();
        N_Vector ydot = N_VClone(y);  // rare: only after an event within ~1e-13 s of a sample
        const int rf = rhs(t, y, ydot, this);
        if (rf == 0) N_VLinearSum(1.0, y, t_stop - t, ydot, y);
        N_VDestroy(ydot);
        t = t_stop;
        storeY();
        break;
      }
      restart(t_stop);
      double tret = t;
      const int flag = cvode != nullptr ? CVode(cvode, t_stop, y, &tret, CV_NORMAL)
                                        : ERKStepEvolve(erk, t_stop, y, &tret, ARK_NORMAL);
      steps += collectStats();
      if (steps + steps_so_far > stats.max_steps_in_sample) stats.max_steps_in_sample = steps + steps_so_far;
      const bool root = cvode != nullptr ? flag == CV_ROOT_RETURN : flag == ARK_ROOT_RETURN;
      const bool reached = cvode != nullptr ? (flag == CV_SUCCESS || flag == CV_TSTOP_RETURN)
                                            : (flag == ARK_SUCCESS || flag == ARK_TSTOP_RETURN);
      if (!root && !reached) integratorFailure(flag, tret);
      const double* yd = N_VGetArrayPointer(y);
      for (int i = 0; i < n; ++i) {
        if (!std::isfinite(yd[i])) {
          throw SimulationError("fingersmc::sim::Plant: non-finite state at t = " + num(tret) +
                                    " s; last finite state at t = " + num(t) + " s: " + stateText(state),
                                "NON_FINITE_STATE", tret, state);
        }
      }
      if (reached) {
        // Guard against a silent failure of 6.4: with a step that underflows
        // (h = 0) CVode returns success at tout although its internal time
        // never moved (its interpolation failed inside). Trust only an
        // internal time that got to t_stop.
        double tcur = t;
        if (cvode != nullptr) {
          CVodeGetCurrentTime(cvode, &tcur);
        } else {
          ERKStepGetCurrentTime(erk, &tcur);
        }
        const double slack = 1e3 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t_stop));
        if (!(std::abs(tcur - t_stop) <= slack + 1e-9 * (t_stop - t))) {
          std::string msg = std::string(cvode != nullptr ? "CVODE" : "ARKODE ERKStep") +
                            " failed at t = " + num(tcur) +
                            " s: STOP_TIME_NOT_REACHED (it reported reaching t = " + num(t_stop) + " s";
          if (!last_warning.empty()) msg += "; " + last_warning;
          msg += "); state at t = " + num(t) + " s: " + stateText(state);
          throw SimulationError(msg, "STOP_TIME_NOT_REACHED", tcur, state);
        }
        t = t_stop;  // exactly: the integrator stops (or interpolates) at t_stop
        storeY();
        break;
      }
      t = tret;
      storeY();
      handleRoot();
      if (++events > kMaxEventsPerSample) {
        throw SimulationError("fingersmc::sim::Plant: more than " + std::to_string(kMaxEventsPerSample) +
                                  " stick/slip events in one sample at t = " + num(t) +
                                  " s (chattering); state: " + stateText(state),
                              "EVENT_LIMIT", t, state);
      }
    }
    return steps;
  }

  void handleRoot() {
    int found[kRoots] = {0, 0};
    if (cvode != nullptr) {
      check(CVodeGetRootInfo(cvode, found), "CVodeGetRootInfo");
    } else {
      check(ERKStepGetRootInfo(erk, found), "ERKStepGetRootInfo");
    }
    ++stats.root_events;
    if (phase == PipPhase::sliding) {
      if (found[0] == 0) return;
      // th2' reached zero (spec 3): stick if the holding torque is within mu.
      state.omega(1) = 0.0;
      const double f = holdingTorque(state.theta, state.omega, u);
      if (std::abs(f) <= opt.fault.mu_Nm) {
        phase = PipPhase::stuck;
        ++stats.stick_events;
      } else {
        slide_sign = f > 0.0 ? -1.0 : 1.0;  // reversal without sticking
      }
    } else if (phase == PipPhase::stuck) {
      // Breakaway: |f| reached mu; the joint slides towards the sign of -f.
      phase = PipPhase::sliding;
      slide_sign = found[0] != 0 ? -1.0 : 1.0;  // f = +mu: towards -; f = -mu: towards +
      state.omega(1) = 0.0;
      ++stats.slip_events;
    }
  }

  void advance(double t_next, const JointVector<double>& input) {
    if (!std::isfinite(t_next) || !(t_next > t)) {
      throw std::invalid_argument("fingersmc::sim::Plant::advance: t_next_s = " + num(t_next) +
                                  " must be finite and after time() = " + num(t));
    }
    if (!input.allFinite()) {
      throw std::invalid_argument("fingersmc::sim::Plant::advance: input torque u is not finite at t = " +
                                  num(t));
    }
    u = input;
    dt_sample = t_next - t;
    ++stats.samples;
    enterPhaseAtBoundary();  // spec 3: a new u may stick or free the PIP
    long steps = 0;
    int events = 0;
    while (t < t_next) {
      double t_stop = t_next;
      const bool fault_inside = opt.fault.enabled && t < opt.fault.time_s && opt.fault.time_s < t_next;
      if (fault_inside) t_stop = opt.fault.time_s;
      steps += integrateSegment(t_stop, steps, events);
      if (fault_inside) enterPhaseAtBoundary();  // the fault switches on at t_fault
    }
  }

  void reset(const JointState<double>& x0, double t0) {
    if (!x0.theta.allFinite() || !x0.omega.allFinite() || !std::isfinite(t0)) {
      throw std::invalid_argument("fingersmc::sim::Plant::reset: the initial state and time must be finite");
    }
    state = x0;
    t = t0;
    u.setZero();
    phase = PipPhase::no_fault;
    slide_sign = 1.0;
    cold = true;
    step_hint = 0.0;
    stats = SolverStats{};
    N_VConst(0.0, y);
    last_message.clear();
    last_warning.clear();
  }
};

Plant::Plant(const PlantOptions& options) {
  const ValidationReport r = PlantOptions::validate(options);
  if (!r.ok()) throw std::invalid_argument("invalid plant options: " + describe(r));
  impl_ = std::make_unique<Impl>(options);
}
Plant::~Plant() = default;
Plant::Plant(Plant&&) noexcept = default;
Plant& Plant::operator=(Plant&&) noexcept = default;

const PlantOptions& Plant::options() const noexcept { return impl_->opt; }
void Plant::reset(const JointState<double>& x0, double t0_s) { impl_->reset(x0, t0_s); }
void Plant::advance(double t_next_s, const JointVector<double>& u) { impl_->advance(t_next_s, u); }
const JointState<double>& Plant::state() const noexcept { return impl_->state; }
double Plant::time() const noexcept { return impl_->t; }
double Plant::faultTorque() const noexcept {
  const Impl& m = *impl_;
  return m.faultTorqueIn(m.phase, m.slide_sign, m.state.theta, m.state.omega, m.u);
}
double Plant::faultTorque(const JointVector<double>& u) const noexcept {
  const Impl& m = *impl_;
  PipPhase ph = m.phase;
  double sign = m.slide_sign;
  m.classify(m.t, u, ph, sign);
  return m.faultTorqueIn(ph, sign, m.state.theta, m.state.omega, u);
}
bool Plant::stuck() const noexcept { return impl_->phase == PipPhase::stuck; }
PipPhase Plant::phase() const noexcept { return impl_->phase; }
const SolverStats& Plant::stats() const noexcept { return impl_->stats; }
EnergyAccount Plant::energy() const noexcept {
  const Impl& m = *impl_;
  EnergyAccount e;
  if (m.n > kStates) {
    const double* yd = N_VGetArrayPointer(m.y);
    e.input_work_J = yd[6];
    e.viscous_loss_J = yd[7];
    e.fault_work_J = yd[8];
  }
  return e;
}

}  // namespace fingersmc::sim
