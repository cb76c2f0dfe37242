// SPDX-License-Identifier: BSD-3-Clause
// The CVODE stepper: Adams-Moulton with fixed-point iteration, or BDF with
// Newton iteration on a dense direct solver (PlantOptions::cvode_method).
#include <cvode/cvode.h>
#include <cvode/cvode_ls.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sundials_stepper.hpp"

namespace fingersmc::sim::detail {
namespace {

class CvodeStepper final : public SundialsStepper {
 public:
  CvodeStepper(const PlantOptions& o, const PlantDynamics& dynamics)
      : SundialsStepper(dynamics), step_hint_(o.cvode_step_hint) {
    int lmm = CV_ADAMS;
    switch (o.cvode_method) {  // every method, no default (-Wswitch)
      case CvodeMethod::adams_functional:
        lmm = CV_ADAMS;
        break;
      case CvodeMethod::bdf_newton:
        lmm = CV_BDF;
        break;
    }
    mem_ = CVodeCreate(lmm, ctx_);
    if (mem_ == nullptr) throw StepperCallError{"CVodeCreate", -1};
    checkCall(CVodeInit(mem_, &SundialsStepper::rhs, 0.0, y_), "CVodeInit");
    checkCall(CVodeSetUserData(mem_, static_cast<SundialsStepper*>(this)), "CVodeSetUserData");
    checkCall(CVodeSetErrHandlerFn(mem_, &SundialsStepper::errorHandler, static_cast<SundialsStepper*>(this)),
              "CVodeSetErrHandlerFn");
    checkCall(CVodeSStolerances(mem_, o.rtol, o.atol), "CVodeSStolerances");
    checkCall(CVodeSetMaxNumSteps(mem_, o.max_steps_per_sample), "CVodeSetMaxNumSteps");
    switch (o.cvode_method) {
      case CvodeMethod::bdf_newton:
        // Dense direct solver with our own difference-quotient Jacobian
        // (CVODE's built-in one allocates an N_Vector per evaluation).
        A_ = SUNDenseMatrix(dynamics.n, dynamics.n, ctx_);
        LS_ = SUNLinSol_Dense(y_, A_, ctx_);
        if (A_ == nullptr || LS_ == nullptr) throw StepperCallError{"SUNLinSol_Dense", -1};
        checkCall(CVodeSetLinearSolver(mem_, LS_, A_), "CVodeSetLinearSolver");
        checkCall(CVodeSetJacFn(mem_, &CvodeStepper::jacobian), "CVodeSetJacFn");
        break;
      case CvodeMethod::adams_functional:
        NLS_ = SUNNonlinSol_FixedPoint(y_, 0, ctx_);
        if (NLS_ == nullptr) throw StepperCallError{"SUNNonlinSol_FixedPoint", -1};
        checkCall(CVodeSetNonlinearSolver(mem_, NLS_), "CVodeSetNonlinearSolver");
        break;
    }
  }

  ~CvodeStepper() override {
    if (mem_ != nullptr) CVodeFree(&mem_);
    if (NLS_ != nullptr) SUNNonlinSolFree(NLS_);
    if (LS_ != nullptr) SUNLinSolFree(LS_);
    if (A_ != nullptr) SUNMatDestroy(A_);
  }

  void restart(const SegmentRequest& r) override {
    checkCall(CVodeReInit(mem_, r.t0_s, y_), "CVodeReInit");
    const int nroots = r.roots.count;
    if (nroots != roots_installed_) {
      checkCall(CVodeRootInit(mem_, nroots, nroots > 0 ? &SundialsStepper::roots : nullptr), "CVodeRootInit");
      // A root function that is zero at the restart (th2' = 0 after a
      // stop) is expected: no warning.
      if (nroots > 0) checkCall(CVodeSetNoInactiveRootWarn(mem_), "CVodeSetNoInactiveRootWarn");
      roots_installed_ = nroots;
    }
    if (nroots > 0) {
      int dir[kRoots] = {r.roots.direction[0], r.roots.direction[1]};
      checkCall(CVodeSetRootDirection(mem_, dir), "CVodeSetRootDirection");
    }
    const bool warm = step_hint_ && r.previous_step_s > 0.0;
    checkCall(CVodeSetInitStep(mem_, warm ? std::min(r.previous_step_s, r.t_stop_s - r.t0_s) : 0.0),
              "CVodeSetInitStep");
    checkCall(CVodeSetStopTime(mem_, r.t_stop_s), "CVodeSetStopTime");  // again after every restart (6.4)
  }

  SegmentEnd advance(double t_stop_s, double& t_reached_s) override {
    last_flag_ = CVode(mem_, t_stop_s, y_, &t_reached_s, CV_NORMAL);
    if (last_flag_ == CV_ROOT_RETURN) return SegmentEnd::root;
    if (last_flag_ == CV_SUCCESS || last_flag_ == CV_TSTOP_RETURN) return SegmentEnd::reached;
    return SegmentEnd::failed;
  }

  double internalTime() override {
    double t = std::numeric_limits<double>::quiet_NaN();
    CVodeGetCurrentTime(mem_, &t);
    return t;
  }

  void rootsFound(int (&found)[kRoots]) override {
    checkCall(CVodeGetRootInfo(mem_, found), "CVodeGetRootInfo");
  }

  SegmentCounters counters() override {
    SegmentCounters c;
    CVodeGetNumSteps(mem_, &c.steps);
    CVodeGetNumRhsEvals(mem_, &c.rhs_evals);
    CVodeGetNumErrTestFails(mem_, &c.error_test_failures);
    CVodeGetNumNonlinSolvConvFails(mem_, &c.nonlinear_failures);
    if (LS_ != nullptr) CVodeGetNumJacEvals(mem_, &c.jacobian_evals);
    CVodeGetCurrentStep(mem_, &c.last_step_s);
    return c;
  }

  const char* name() const noexcept override { return "CVODE"; }

 private:
  char* returnFlagName(int flag) const override { return CVodeGetReturnFlagName(flag); }

  /// Forward-difference Jacobian d(ydot)/dy into the dense matrix, using
  /// CVODE's work vectors: no allocation. Increment sqrt(eps) max(|y_j|, 1),
  /// CVODE's own choice up to the error weights.
  static int jacobian(sunrealtype t, N_Vector yv, N_Vector fy, SUNMatrix J, void* user, N_Vector tmp1,
                      N_Vector tmp2, N_Vector /*tmp3*/) {
    const int n = static_cast<const CvodeStepper*>(static_cast<SundialsStepper*>(user))->dynamics_.n;
    N_VScale(1.0, yv, tmp1);
    double* yp = N_VGetArrayPointer(tmp1);
    const double* f0 = N_VGetArrayPointer(fy);
    const double* f1 = N_VGetArrayPointer(tmp2);
    const double root_eps = std::sqrt(std::numeric_limits<double>::epsilon());
    for (int j = 0; j < n; ++j) {
      const double saved = yp[j];
      const double inc = root_eps * std::max(std::abs(saved), 1.0);
      yp[j] = saved + inc;
      const int rf = SundialsStepper::rhs(t, tmp1, tmp2, user);
      yp[j] = saved;
      if (rf != 0) return rf;
      double* col = SUNDenseMatrix_Column(J, j);
      for (int i = 0; i < n; ++i) col[i] = (f1[i] - f0[i]) / inc;
    }
    return 0;
  }

  bool step_hint_;  // PlantOptions::cvode_step_hint
  void* mem_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver LS_ = nullptr;
  SUNNonlinearSolver NLS_ = nullptr;
};

}  // namespace

std::unique_ptr<Stepper> makeCvodeStepper(const PlantOptions& o, const PlantDynamics& dynamics) {
  return std::make_unique<CvodeStepper>(o, dynamics);
}

}  // namespace fingersmc::sim::detail
