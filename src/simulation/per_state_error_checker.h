#pragma once
// An error checker for Boost.Odeint's controlled steppers with one absolute tolerance per state.

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "model/plant.h"

namespace hydroservo {

/// The error norm max_i |err_i| / (atol_i + rtol |x_i|); a step is accepted when it is <= 1.
/// Odeint's own checker has one scalar atol, which cannot serve metres and pascals at once.
class PerStateErrorChecker {
 public:
  PerStateErrorChecker(const StateVector& atol, double rtol) : atol_(atol), rtol_(rtol) {}

  double Norm(const StateVector& x_old, const StateVector& x_err) const {
    return NormOver<kMaxStates>(x_old, x_err);
  }
  /// The norm over the first Count entries alone (the integrated states).
  template <std::size_t Count>
  double NormOver(const StateVector& x_old, const StateVector& x_err) const {
    double worst = 0.0;
    for (std::size_t i = 0; i < Count; ++i)
      worst = std::max(worst, std::abs(x_err[i]) / (atol_[i] + rtol_ * std::abs(x_old[i])));
    return worst;
  }

  /// The interface odeint::controlled_runge_kutta calls.
  template <class Algebra>
  double error(Algebra&, const StateVector& x_old, const StateVector& /*dxdt_old*/,
               StateVector& x_err, double /*dt*/) const {
    return Norm(x_old, x_err);
  }

 private:
  StateVector atol_;
  double rtol_;
};

}  // namespace hydroservo
