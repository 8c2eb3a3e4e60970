#pragma once
// An error checker for Boost.Odeint's controlled steppers with one absolute tolerance per state.

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "model/plant.h"

namespace hydroservo {

/// The error norm max_i |err_i| / (atol_i + rtol |x_i|) over the integrated states i < count; a
/// step is accepted when it is <= 1. Odeint's own checker has one scalar atol, which cannot serve
/// metres and pascals at once.
class PerStateErrorChecker {
 public:
  /// @pre count <= kMaxStates; atol_i > 0 for i < count.
  PerStateErrorChecker(const StateVector& atol, double rtol, std::size_t count)
      : atol_(atol), rtol_(rtol), count_(count) {}

  double Norm(const StateVector& x_old, const StateVector& x_err) const {
    double worst = 0.0;
    for (std::size_t i = 0; i < count_; ++i) worst = std::max(worst, Ratio(i, x_old, x_err));
    return worst;
  }
  /// Norm with the count known at compile time (a stepper sized to the run).
  /// @pre Count == the constructor's count.
  template <std::size_t Count>
  double NormOver(const StateVector& x_old, const StateVector& x_err) const {
    double worst = 0.0;
    for (std::size_t i = 0; i < Count; ++i) worst = std::max(worst, Ratio(i, x_old, x_err));
    return worst;
  }

  /// The interface odeint::controlled_runge_kutta calls.
  template <class Algebra>
  double error(Algebra&, const StateVector& x_old, const StateVector& /*dxdt_old*/,
               StateVector& x_err, double /*dt*/) const {
    return Norm(x_old, x_err);
  }

 private:
  double Ratio(std::size_t i, const StateVector& x_old, const StateVector& x_err) const {
    return std::abs(x_err[i]) / (atol_[i] + rtol_ * std::abs(x_old[i]));
  }

  StateVector atol_;
  double rtol_;
  std::size_t count_;
};

}  // namespace hydroservo
