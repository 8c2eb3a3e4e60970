#include "identification/state_variable_filter.h"

#include <vector>

#include <unsupported/Eigen/MatrixFunctions>

namespace hydroservo {

FilterRecursion::FilterRecursion(double dt, const Polynomial& filter, Hold hold)
    : lead_(filter.leading()), hold_(hold) {
  const int n = filter.degree();
  // Controllable canonical form of 1 / F: the states are the filtered signal's derivatives
  // 0..n-1, and the n-th is x - sum f_k z_k.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) a(i, i + 1) = 1.0;
  for (int k = 0; k < n; ++k) a(n - 1, k) = -filter.coefficient(k) / lead_;
  // Held and linear parts: exp of [[A dt, B dt, 0], [0, 0, 1], [0, 0, 0]] gives Phi, the response
  // to the sample and to the ramp to the next one.
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 2, n + 2);
  m.topLeftCorner(n, n) = a * dt;
  m(n - 1, n) = dt / lead_;
  m(n, n + 1) = 1.0;
  const Eigen::MatrixXd e = m.exp();
  const auto states = static_cast<std::size_t>(n);
  phi_.resize(states * states);
  gamma_sample_.resize(states);
  gamma_ramp_.resize(states);
  last_row_.resize(states);
  z_.assign(states, 0.0);
  next_.resize(states);
  for (std::size_t r = 0; r < states; ++r) {
    const auto ri = static_cast<Eigen::Index>(r);
    last_row_[r] = a(n - 1, ri);
    gamma_sample_[r] = e(ri, n);
    gamma_ramp_[r] = e(ri, n + 1);
    for (std::size_t c = 0; c < states; ++c)
      phi_[r * states + c] = e(ri, static_cast<Eigen::Index>(c));
  }
}

void FilterRecursion::Row(double x, double* out) const {
  double highest = x / lead_;
  for (std::size_t r = 0; r < z_.size(); ++r) {
    out[r] = z_[r];
    highest += last_row_[r] * z_[r];
  }
  out[z_.size()] = highest;
}

void FilterRecursion::Advance(double x, double x_next) {
  const std::size_t states = z_.size();
  const double ramp = hold_ == Hold::kFirst ? x_next - x : 0.0;
  for (std::size_t r = 0; r < states; ++r) {
    double v = gamma_sample_[r] * x + gamma_ramp_[r] * ramp;
    for (std::size_t c = 0; c < states; ++c) v += phi_[r * states + c] * z_[c];
    next_[r] = v;
  }
  z_.swap(next_);
}

}  // namespace hydroservo
