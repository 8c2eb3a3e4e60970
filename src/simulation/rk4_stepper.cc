#include "simulation/rk4_stepper.h"

#include <algorithm>
#include <cmath>

#include <boost/numeric/odeint/stepper/runge_kutta4.hpp>

#include "simulation/prefix_algebra.h"
#include "simulation/state_count_dispatch.h"

namespace hydroservo {
namespace {

// The system as odeint calls it, sys(x, dxdt, t).
struct OdeintSystem {
  const PlantSystem& f;
  void operator()(const StateVector& s, StateVector& d, double t_s) const { f(t_s, s, d); }
};

// rk4 on the first N entries (the integrated states); the entries past them keep their
// step-start values.
template <std::size_t N>
class Rk4Stepper final : public Stepper {
 public:
  explicit Rk4Stepper(double fixed_step_s) : fixed_step_s_(fixed_step_s) {}

  // rk4 has no interpolant of its own: it lands on outputs too.
  bool lands_on_outputs() const override { return true; }
  bool has_end_derivatives() const override { return false; }

  // The span to t_limit in equal steps no longer than fixed_step_s; this is the first of them.
  void TryStep(const PlantSystem& f, StepWindow& w, double t_limit, StepStart) override {
    const double span_s = t_limit - w.t0;
    const double n = std::max(1.0, std::ceil(span_s / fixed_step_s_ - 1e-9));
    w.t1 = n == 1.0 ? t_limit : w.t0 + span_s / n;
    std::copy(w.x0.begin() + N, w.x0.end(), w.x1.begin() + N);
    rk4_.do_step(OdeintSystem{f}, w.x0, w.t0, w.x1, w.t1 - w.t0);
    ++f.counters->steps;
  }

  // An rk4 step of its own from the step's start.
  StateVector StateAt(const PlantSystem& f, const StepWindow& w, double s) override {
    StateVector xs = w.x0;
    rk4_.do_step(OdeintSystem{f}, w.x0, w.t0, xs, s - w.t0);
    return xs;
  }

  FailureHints hints() const override {
    return {
        "a parameter or command that is NaN or infinite, or a fixed step too long for the "
        "dynamics (shorten [solver] fixed_step_s, or use method = \"auto\")",
        "; or rk4's fixed_step_s too long for the dynamics (shorten it, or use method = "
        "\"auto\")",
        "too much work: a long run (raise [solver] max_steps), a fixed_step_s far below what "
        "the dynamics need, or an end-stop contact that is too stiff"};
  }

 private:
  boost::numeric::odeint::runge_kutta4<ZeroedStageState, double, ZeroedStageState, double,
                                       PrefixAlgebra<N>>
      rk4_;
  double fixed_step_s_;
};

}  // namespace

std::unique_ptr<Stepper> MakeRk4Stepper(double fixed_step_s, std::size_t state_count) {
  return MakeForStateCount<Rk4Stepper>(state_count, fixed_step_s);
}

}  // namespace hydroservo
