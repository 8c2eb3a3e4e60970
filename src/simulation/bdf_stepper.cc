#include "simulation/bdf_stepper.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "simulation/simulation_error.h"
#include "simulation/state_jacobian.h"

namespace hydroservo {
namespace {

class BdfStepper final : public Stepper {
 public:
  BdfStepper(const SolverOptions& options, const StateVector& atol, std::size_t n)
      : atol_(atol),
        relative_tolerance_(options.relative_tolerance),
        min_step_s_(options.min_step_s),
        n_(n) {
    SUNContext_Create(nullptr, &context_);
    y_ = N_VNew_Serial(static_cast<sunindextype>(n), context_);
    dky_ = N_VNew_Serial(static_cast<sunindextype>(n), context_);
    abstol_ = N_VNew_Serial(static_cast<sunindextype>(n), context_);
    for (std::size_t i = 0; i < n; ++i) NV_Ith_S(abstol_, i) = atol[i];
    matrix_ = SUNDenseMatrix(static_cast<sunindextype>(n), static_cast<sunindextype>(n), context_);
    linear_solver_ = SUNLinSol_Dense(y_, matrix_, context_);
    cvode_ = CVodeCreate(CV_BDF, context_);
  }
  ~BdfStepper() override {
    CVodeFree(&cvode_);
    SUNLinSolFree(linear_solver_);
    SUNMatDestroy(matrix_);
    N_VDestroy(abstol_);
    N_VDestroy(dky_);
    N_VDestroy(y_);
    SUNContext_Free(&context_);
  }
  BdfStepper(const BdfStepper&) = delete;
  BdfStepper& operator=(const BdfStepper&) = delete;

  // CVODE's own steps run across samples, which read its interpolant; the driver's windows end
  // at each sample, so that a restart there sizes CVODE's first step to the next one.
  // CVODE sizes its first step after a restart from the distance to t_limit: to the next output,
  // as its normal mode had it (sized to the run's end, a force table's run and a continuous PD on
  // a light mass ended 4e-6 m and 5e-4 m off dopri5).
  bool lands_on_outputs() const override { return true; }
  bool has_end_derivatives() const override { return false; }

  // The rest of CVODE's current step when it reaches past w.t0, else CVODE's next step; clipped
  // to t_limit.
  void TryStep(const PlantSystem& f, StepWindow& w, double t_limit, StepStart start) override {
    f_ = &f;
    window_ = &w;
    if (!initialised_ || !start.continues || start.command_jumped) Restart(f, w);
    if (cvode_t_s_ <= w.t0) {
      sunrealtype t_ret = w.t0;
      Check(CVode(cvode_, t_limit, y_, &t_ret, CV_ONE_STEP), "CVode");
      cvode_t_s_ = t_ret;
      ReadCounters(*f.counters);
    }
    w.t1 = std::min(cvode_t_s_, t_limit);
    w.x1 = w.t1 == cvode_t_s_ ? FromVector(y_, w.x0) : StateAt(f, w, w.t1);
  }

  StateVector StateAt(const PlantSystem&, const StepWindow& w, double s) override {
    Check(CVodeGetDky(cvode_, s, 0, dky_), "CVodeGetDky");
    return FromVector(dky_, w.x0);
  }

  FailureHints hints() const override {
    return {"a parameter or command that is NaN or infinite", "",
            "too much work: a long run (raise [solver] max_steps), or an end-stop contact that is "
            "too stiff"};
  }

 private:
  // CVODE's n entries over `rest`'s: the entries past n are the step start's, CVODE has none.
  StateVector FromVector(N_Vector v, const StateVector& rest) const {
    StateVector s = rest;
    for (std::size_t i = 0; i < n_; ++i) s[i] = NV_Ith_S(v, i);
    return s;
  }

  static int RhsFn(sunrealtype t_s, N_Vector yv, N_Vector ydot, void* data) {
    BdfStepper& s = *static_cast<BdfStepper*>(data);
    StateVector d{};
    (*s.f_)(t_s, s.FromVector(yv, s.window_->x0), d);
    for (std::size_t i = 0; i < s.n_; ++i) {
      if (!std::isfinite(d[i])) return 1;  // recoverable: CVODE retries with a shorter step
      NV_Ith_S(ydot, i) = d[i];
    }
    return 0;
  }

  static int JacFn(sunrealtype t_s, N_Vector yv, N_Vector fy, SUNMatrix jac, void* data, N_Vector,
                   N_Vector, N_Vector) {
    BdfStepper& s = *static_cast<BdfStepper*>(data);
    const PlantSystem& f = *s.f_;
    ++f.counters->jacobian_evaluations;
    SmallMatrix& a = s.jacobian_;
    StateJacobian(f, t_s, s.FromVector(yv, s.window_->x0), s.FromVector(fy, s.window_->dxdt0),
                  s.atol_, s.relative_tolerance_, a);
    for (std::size_t j = 0; j < s.n_; ++j) {
      sunrealtype* column = SUNDenseMatrix_Column(jac, static_cast<sunindextype>(j));
      for (std::size_t i = 0; i < s.n_; ++i)
        column[i] = a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    }
    return 0;
  }

  static void ErrorHandler(int /*code*/, const char* module, const char* function, char* message,
                           void* data) {
    static_cast<BdfStepper*>(data)->cvode_message_ =
        fmt::format("{} {}: {}", module, function, message);
  }

  void Check(int flag, const char* call) {
    if (flag >= 0) return;
    if (initialised_) ReadCounters(*f_->counters);  // the work up to the failure, for the report
    // SUNDIALS 6 returns the name in memory of its malloc, the caller's to free.
    const std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag),
                                                           &std::free);
    throw SimulationError(
        StatusOf(flag),
        fmt::format("CVODE {} failed: {} ({})", call, name ? name.get() : "?", cvode_message_),
        window_->t0, *f_->plant, window_->x0,
        "a right-hand side CVODE's Newton iteration cannot follow (a discontinuity the model does "
        "not smooth), tolerances tighter than double precision allows, or a stiff end-stop "
        "contact");
  }

  // CV_ERR_FAILURE and CV_CONV_FAILURE: the error test or the Newton iteration failed
  // repeatedly or with |h| = hmin, the step collapsing as the other steppers' does;
  // CV_TOO_MUCH_WORK: mxstep steps short of the output time. The rest fail the solver itself.
  static TerminationStatus StatusOf(int flag) {
    switch (flag) {
      case CV_TOO_MUCH_WORK:
        return TerminationStatus::kTooMuchWork;
      case CV_ERR_FAILURE:
      case CV_CONV_FAILURE:
        return TerminationStatus::kStepCollapse;
      default:
        return TerminationStatus::kSolverFailure;
    }
  }

  void ReadCounters(SolverCounters& c) {
    long steps = 0, fails = 0, conv = 0;
    CVodeGetNumSteps(cvode_, &steps);
    CVodeGetNumErrTestFails(cvode_, &fails);
    CVodeGetNumNonlinSolvConvFails(cvode_, &conv);
    c.steps = before_restart_.steps + steps;
    c.rejected_steps = before_restart_.rejected_steps + fails + conv;
  }

  // (Re)starts CVODE at (w.t0, w.x0): at the start, after a reset map, a cut and where the
  // command jumps.
  void Restart(const PlantSystem& f, const StepWindow& w) {
    for (std::size_t i = 0; i < n_; ++i) NV_Ith_S(y_, i) = w.x0[i];
    if (!initialised_) {
      Check(CVodeInit(cvode_, &BdfStepper::RhsFn, w.t0, y_), "CVodeInit");
      Check(CVodeSetErrHandlerFn(cvode_, &BdfStepper::ErrorHandler, this), "CVodeSetErrHandlerFn");
      Check(CVodeSetUserData(cvode_, this), "CVodeSetUserData");
      Check(CVodeSVtolerances(cvode_, relative_tolerance_, abstol_), "CVodeSVtolerances");
      Check(CVodeSetLinearSolver(cvode_, linear_solver_, matrix_), "CVodeSetLinearSolver");
      Check(CVodeSetJacFn(cvode_, &BdfStepper::JacFn), "CVodeSetJacFn");
      Check(CVodeSetMinStep(cvode_, min_step_s_), "CVodeSetMinStep");
      initialised_ = true;
    } else {
      ReadCounters(*f.counters);
      before_restart_ = *f.counters;
      ++f.counters->restarts;
      Check(CVodeReInit(cvode_, w.t0, y_), "CVodeReInit");
    }
    cvode_t_s_ = w.t0;
  }

  StateVector atol_;
  double relative_tolerance_;
  double min_step_s_;
  std::size_t n_;
  SUNContext context_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector dky_ = nullptr;  // CVodeGetDky's output, allocated once
  N_Vector abstol_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  void* cvode_ = nullptr;
  bool initialised_ = false;
  double cvode_t_s_ = 0.0;     // where CVODE's last step ended: its interpolant reaches there
  std::string cvode_message_;  // CVODE's last error text, for the SimulationError
  // The system and window of the step being tried, for CVODE's callbacks and error reports.
  const PlantSystem* f_ = nullptr;
  const StepWindow* window_ = nullptr;
  SolverCounters before_restart_;  // CVODE's counters of the runs before the last CVodeReInit
  SmallMatrix jacobian_;           // JacFn's, before it is copied into CVODE's matrix
};

}  // namespace

std::unique_ptr<Stepper> MakeBdfStepper(const SolverOptions& options, const StateVector& atol,
                                        std::size_t state_count) {
  return std::make_unique<BdfStepper>(options, atol, state_count);
}

}  // namespace hydroservo
