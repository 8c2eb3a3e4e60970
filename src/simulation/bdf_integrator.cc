#include "simulation/bdf_integrator.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <cvode/cvode.h>
#include <fmt/format.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "simulation/locate_root.h"
#include "simulation/simulation_error.h"
#include "simulation/state_jacobian.h"

namespace hydroservo {
struct BdfIntegrator::Impl {
  Impl(const Plant& plant_in, const SolverOptions& options_in, const StateVector& atol_in,
       const StateVector& x0, std::size_t n_in, double output_step_in, OutputSink sink_in)
      : plant(plant_in),
        options(options_in),
        atol(atol_in),
        n(n_in),
        plant_states(plant_in.states().size()),
        x(x0),
        output_step_s(output_step_in),
        time_epsilon_s(1e-9 * output_step_in),
        sink(std::move(sink_in)) {
    counters.method = SolverMethod::kBdf;
    SUNContext_Create(nullptr, &context);
    y = N_VNew_Serial(static_cast<sunindextype>(n), context);
    abstol = N_VNew_Serial(static_cast<sunindextype>(n), context);
    for (std::size_t i = 0; i < n; ++i) NV_Ith_S(abstol, i) = atol[i];
    matrix = SUNDenseMatrix(static_cast<sunindextype>(n), static_cast<sunindextype>(n), context);
    linear_solver = SUNLinSol_Dense(y, matrix, context);
    cvode = CVodeCreate(CV_BDF, context);
  }
  ~Impl() {
    CVodeFree(&cvode);
    SUNLinSolFree(linear_solver);
    SUNMatDestroy(matrix);
    N_VDestroy(abstol);
    N_VDestroy(y);
    SUNContext_Free(&context);
  }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  const Plant& plant;
  const SolverOptions options;
  StateVector atol;
  std::size_t n;
  std::size_t plant_states;
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  N_Vector abstol = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  void* cvode = nullptr;
  bool initialised = false;
  std::string cvode_message;  // CVODE's last error text, for the SimulationError

  double t = 0.0;
  StateVector x;
  PlantMode mode = 0;
  const CommandLaw* law = nullptr;  // the law of the interval CVODE integrates
  double output_step_s;
  double time_epsilon_s;
  long next_output = 0;
  OutputSink sink;
  SolverCounters counters;
  SolverCounters before_restart;  // CVODE's counters of the runs before the last CVodeReInit
  // The root functions of the mode: the witnesses, then the rates of those with one.
  std::vector<int> rate_witness;
  std::vector<int> roots_found;
  std::optional<PlantMode> root_mode;  // the mode the root functions were set for
  double last_return_s = 0.0;

  double NextOutputTime() const { return static_cast<double>(next_output) * output_step_s; }

  StateVector FromVector(N_Vector v) const {
    StateVector s{};
    for (std::size_t i = 0; i < n; ++i) s[i] = NV_Ith_S(v, i);
    return s;
  }

  void Rhs(double time_s, const StateVector& s, StateVector& d) {
    ++counters.rhs_evaluations;
    d.fill(0.0);
    plant.Derivatives(time_s, s, law->Command(time_s, s, mode), mode, d);
    std::fill(d.begin() + static_cast<std::ptrdiff_t>(plant_states), d.end(), 0.0);
    law->ControllerDerivatives(time_s, s, mode, d);
  }

  static int RhsFn(sunrealtype t_s, N_Vector yv, N_Vector ydot, void* data) {
    Impl& s = *static_cast<Impl*>(data);
    StateVector d;
    s.Rhs(t_s, s.FromVector(yv), d);
    for (std::size_t i = 0; i < s.n; ++i) {
      if (!std::isfinite(d[i])) return 1;  // recoverable: CVODE retries with a shorter step
      NV_Ith_S(ydot, i) = d[i];
    }
    return 0;
  }

  void Jacobian(double t_s, const StateVector& s, const StateVector& f0, SUNMatrix jac) {
    const Eigen::MatrixXd a =
        StateJacobian(plant, *law, mode, t_s, s, f0, n, atol, options.relative_tolerance,
                      [this](double ts, const StateVector& q, StateVector& d) { Rhs(ts, q, d); });
    for (std::size_t j = 0; j < n; ++j) {
      sunrealtype* column = SUNDenseMatrix_Column(jac, static_cast<sunindextype>(j));
      for (std::size_t i = 0; i < n; ++i)
        column[i] = a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
    }
  }

  static int JacFn(sunrealtype t_s, N_Vector yv, N_Vector fy, SUNMatrix jac, void* data, N_Vector,
                   N_Vector, N_Vector) {
    Impl& s = *static_cast<Impl*>(data);
    ++s.counters.jacobian_evaluations;
    s.Jacobian(t_s, s.FromVector(yv), s.FromVector(fy), jac);
    return 0;
  }

  // A command-dependent witness (a held spool's release) under a held command is constant
  // between samples: checked at the sample, not watched by CVODE.
  bool Watched(const WitnessInfo& w) const { return !w.depends_on_command || law->varies(); }

  static int RootFn(sunrealtype t_s, N_Vector yv, sunrealtype* g, void* data) {
    Impl& s = *static_cast<Impl*>(data);
    const StateVector q = s.FromVector(yv);
    const auto ws = s.plant.witnesses(s.mode);
    for (std::size_t i = 0; i < ws.size(); ++i)
      g[i] = s.Watched(ws[i]) ? s.plant.WitnessValue(static_cast<int>(i), q,
                                                     s.law->Command(t_s, q, s.mode), s.mode)
                              : 1.0;
    for (std::size_t k = 0; k < s.rate_witness.size(); ++k)
      g[ws.size() + k] = s.plant.WitnessRate(s.rate_witness[k], q, s.mode);
    return 0;
  }

  static void ErrorHandler(int /*code*/, const char* module, const char* function, char* message,
                           void* data) {
    static_cast<Impl*>(data)->cvode_message = fmt::format("{} {}: {}", module, function, message);
  }

  void Check(int flag, const char* call) {
    if (flag >= 0) return;
    if (initialised) ReadCounters();  // the work up to the failure, for the error's report
    // SUNDIALS 6 returns the name in memory of its malloc, the caller's to free.
    const std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag),
                                                           &std::free);
    throw SimulationError(
        TerminationStatus::kSolverFailure,
        fmt::format("CVODE {} failed: {} ({})", call, name ? name.get() : "?", cvode_message), t,
        plant, x,
        "a right-hand side CVODE's Newton iteration cannot follow (a "
        "discontinuity the model does not smooth), tolerances tighter than "
        "double precision allows, or a stiff end-stop contact");
  }

  void ReadCounters() {
    long steps = 0, fails = 0, conv = 0;
    CVodeGetNumSteps(cvode, &steps);
    CVodeGetNumErrTestFails(cvode, &fails);
    CVodeGetNumNonlinSolvConvFails(cvode, &conv);
    counters.steps = before_restart.steps + steps;
    counters.rejected_steps = before_restart.rejected_steps + fails + conv;
  }

  void SyncCounters() {
    ReadCounters();
    if (counters.steps > options.max_steps)
      throw SimulationError(TerminationStatus::kTooMuchWork,
                            fmt::format("more than max_steps = {} steps", options.max_steps), t,
                            plant, x,
                            "too much work: a long run (raise [solver] max_steps), or an "
                            "end-stop contact that is too stiff");
  }

  // (Re)starts CVODE at (t, x) in the current mode under `law`: at the start, after a reset map
  // and where the command jumps.
  void Restart() {
    for (std::size_t i = 0; i < n; ++i) NV_Ith_S(y, i) = x[i];
    if (!initialised) {
      Check(CVodeInit(cvode, &Impl::RhsFn, t, y), "CVodeInit");
      Check(CVodeSetErrHandlerFn(cvode, &Impl::ErrorHandler, this), "CVodeSetErrHandlerFn");
      Check(CVodeSetUserData(cvode, this), "CVodeSetUserData");
      Check(CVodeSVtolerances(cvode, options.relative_tolerance, abstol), "CVodeSVtolerances");
      Check(CVodeSetLinearSolver(cvode, linear_solver, matrix), "CVodeSetLinearSolver");
      Check(CVodeSetJacFn(cvode, &Impl::JacFn), "CVodeSetJacFn");
      Check(CVodeSetMinStep(cvode, options.min_step_s), "CVodeSetMinStep");
      Check(CVodeSetMaxNumSteps(cvode, options.max_steps), "CVodeSetMaxNumSteps");
      Check(CVodeSetNoInactiveRootWarn(cvode), "CVodeSetNoInactiveRootWarn");
      initialised = true;
    } else {
      SyncCounters();
      before_restart = counters;
      ++counters.restarts;
      Check(CVodeReInit(cvode, t, y), "CVodeReInit");
    }
    // The root functions persist across CVodeReInit: set them again only for a new mode.
    if (root_mode == mode) {
      last_return_s = t;
      return;
    }
    root_mode = mode;
    rate_witness.clear();
    const auto ws = plant.witnesses(mode);
    for (std::size_t i = 0; i < ws.size(); ++i)
      if (ws[i].has_rate) rate_witness.push_back(static_cast<int>(i));
    const std::size_t roots = ws.size() + rate_witness.size();
    Check(CVodeRootInit(cvode, static_cast<int>(roots), roots ? &Impl::RootFn : nullptr),
          "CVodeRootInit");
    if (roots > 0) {
      // Witnesses: positive to non-positive only; rates: negative to positive (a turning point).
      std::vector<int> direction(ws.size(), -1);
      direction.resize(roots, 1);
      Check(CVodeSetRootDirection(cvode, direction.data()), "CVodeSetRootDirection");
    }
    roots_found.assign(roots, 0);
    last_return_s = t;
  }

  void CheckHealthy(const StateVector& s, double time_s) const {
    for (std::size_t i = 0; i < n; ++i)
      if (!std::isfinite(s[i]))
        throw SimulationError(TerminationStatus::kNonFiniteState, "the state is not finite", time_s,
                              plant, s, "a parameter or command that is NaN or infinite");
    if (const auto problem = plant.CheckState(s))
      throw SimulationError(TerminationStatus::kOutOfBounds, problem->what, time_s, plant, s,
                            problem->hint);
  }

  void EmitNow() {
    if (!sink) return;
    while (NextOutputTime() < t + time_epsilon_s) {
      sink(NextOutputTime(), x, mode, *law);
      ++next_output;
    }
  }

  // Applies at once the reset of a command-dependent witness the command has made negative.
  bool ResetIfCommanded() {
    const auto ws = plant.witnesses(mode);
    for (std::size_t i = 0; i < ws.size(); ++i) {
      if (!ws[i].depends_on_command) continue;
      const int w = static_cast<int>(i);
      if (plant.WitnessValue(w, x, law->Command(t, x, mode), mode) >= 0.0) continue;
      mode = plant.Reset(w, x, mode);
      ++counters.spool_stop_events;
      return true;
    }
    return false;
  }

  // The state on CVODE's interpolant at s (within its last step).
  StateVector Interpolate(double s) {
    N_Vector v = N_VClone(y);
    Check(CVodeGetDky(cvode, s, 0, v), "CVodeGetDky");
    const StateVector q = FromVector(v);
    N_VDestroy(v);
    return q;
  }

  // A witness triggered at (t, x): its reset map, then a release the command asks at once.
  void ApplyReset(int witness) {
    mode = plant.Reset(witness, x, mode);
    ++counters.spool_stop_events;
    ResetIfCommanded();
    CheckHealthy(x, t);
    Restart();
  }

  // A rate root: the witness turned back at t. When it went non-positive on the way (CVODE saw
  // it positive at both ends of the interval), the crossing is located on the interpolant.
  void HandleTurningPoint(int witness) {
    const double g_turn = plant.WitnessValue(witness, x, law->Command(t, x, mode), mode);
    if (g_turn > 0.0) return;
    // CVODE saw the witness positive at every step's end, so the crossing lies in its last step.
    sunrealtype t_current = t, last_step_s = 0.0;
    Check(CVodeGetCurrentTime(cvode, &t_current), "CVodeGetCurrentTime");
    Check(CVodeGetLastStep(cvode, &last_step_s), "CVodeGetLastStep");
    const double from = std::max(last_return_s, t_current - last_step_s);
    const StateVector x_from = Interpolate(from);
    const auto value = [&](double s) {
      const StateVector q = Interpolate(s);
      return plant.WitnessValue(witness, q, law->Command(s, q, mode), mode);
    };
    const double g_from = value(from);
    const double tol = std::max(1e-15, 1e-12 * t);
    if (g_from > 0.0) {
      t = LocateRoot(value, from, g_from, t, g_turn, tol);
      x = Interpolate(t);
    } else {
      t = from, x = x_from;
    }
    ApplyReset(witness);
  }

  // Integrates to `target` (> t), stopping at witness events on the way.
  void IntegrateTo(double target) {
    while (t < target - time_epsilon_s) {
      sunrealtype t_ret = t;
      const int flag = CVode(cvode, target, y, &t_ret, CV_NORMAL);
      Check(flag, "CVode");
      t = flag == CV_ROOT_RETURN ? t_ret : target;
      x = FromVector(y);
      SyncCounters();
      CheckHealthy(x, t);
      if (flag != CV_ROOT_RETURN) break;
      Check(CVodeGetRootInfo(cvode, roots_found.data()), "CVodeGetRootInfo");
      const std::size_t witnesses = plant.witnesses(mode).size();
      int event = -1, turning = -1;
      for (std::size_t i = 0; i < roots_found.size(); ++i) {
        if (roots_found[i] == 0) continue;
        if (i < witnesses && event < 0) event = static_cast<int>(i);
        if (i >= witnesses && turning < 0) turning = rate_witness[i - witnesses];
      }
      if (event >= 0) {
        ApplyReset(event);
      } else if (turning >= 0) {
        HandleTurningPoint(turning);
      }
      last_return_s = t;
    }
    t = std::max(t, target);
  }

  // Starts the integration, or restarts it when the law jumped at t.
  void Begin(const CommandLaw& new_law, bool jumped) {
    law = &new_law;
    const bool released = ResetIfCommanded();
    if (!initialised || jumped || released) Restart();
  }
};

BdfIntegrator::BdfIntegrator(const Plant& plant, const SolverOptions& options,
                             const StateVector& absolute_tolerance, const StateVector& x0,
                             std::size_t state_count, double output_step_s, OutputSink sink)
    : impl_(std::make_unique<Impl>(plant, options, absolute_tolerance, x0, state_count,
                                   output_step_s, std::move(sink))) {
  impl_->CheckHealthy(x0, 0.0);
  impl_->mode = plant.InitialMode(impl_->x);
}

BdfIntegrator::~BdfIntegrator() = default;

void BdfIntegrator::AdvanceTo(double t_end, const CommandLaw& law, bool law_jumped) {
  Impl& s = *impl_;
  s.Begin(law, law_jumped);
  while (s.t < t_end - s.time_epsilon_s) {
    s.EmitNow();
    s.IntegrateTo(std::min(t_end, s.sink ? s.NextOutputTime() : t_end));
  }
  s.t = std::max(s.t, t_end);
}

void BdfIntegrator::RunSampled(double t_end, SampledInput& input) {
  Impl& s = *impl_;
  CommandLaw law;
  long k = 0;
  const auto sample_time = [&](long i) { return static_cast<double>(i) * input.period_s; };
  while (s.t < t_end - s.time_epsilon_s) {
    if (sample_time(k) <= s.t + s.time_epsilon_s) {
      const double u = input.sample(k, s.x);
      ++s.counters.controller_samples;
      const bool changed = k == 0 || u != law.held_v;
      ++k;
      law.held_v = u;
      s.Begin(law, changed);
    }
    s.EmitNow();
    double target = std::min(t_end, sample_time(k));
    if (s.sink) target = std::min(target, s.NextOutputTime());
    s.IntegrateTo(target);
  }
  s.t = std::max(s.t, t_end);
  s.EmitNow();
}

void BdfIntegrator::EmitPending(const CommandLaw& law) {
  impl_->law = &law;
  impl_->EmitNow();
}

double BdfIntegrator::time_s() const { return impl_->t; }
const StateVector& BdfIntegrator::state() const { return impl_->x; }
PlantMode BdfIntegrator::mode() const { return impl_->mode; }
const SolverCounters& BdfIntegrator::counters() const { return impl_->counters; }

}  // namespace hydroservo
