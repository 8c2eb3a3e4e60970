#include "identification/state_variable_filter.h"

#include <vector>

#include <unsupported/Eigen/MatrixFunctions>

namespace hydroservo {

Eigen::MatrixXd FilteredDerivatives(const std::vector<double>& x, double dt,
                                    const Polynomial& filter, Hold hold) {
  const int n = filter.degree();
  const double lead = filter.leading();
  // Controllable canonical form of 1 / F: the states are the filtered signal's derivatives
  // 0..n-1, and the n-th is x - sum f_k z_k.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i + 1 < n; ++i) a(i, i + 1) = 1.0;
  for (int k = 0; k < n; ++k) a(n - 1, k) = -filter.coefficient(k) / lead;
  // Held and linear parts: exp of [[A dt, B dt, 0], [0, 0, 1], [0, 0, 0]] gives Phi, the response
  // to the sample and to the ramp to the next one.
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n + 2, n + 2);
  m.topLeftCorner(n, n) = a * dt;
  m(n - 1, n) = dt / lead;
  m(n, n + 1) = 1.0;
  const Eigen::MatrixXd e = m.exp();
  const Eigen::MatrixXd phi = e.topLeftCorner(n, n);
  const Eigen::VectorXd gamma_sample = e.block(0, n, n, 1), gamma_ramp = e.block(0, n + 1, n, 1);

  // The per-sample recursion in plain loops: at a few states Eigen's dynamic-size products cost
  // more in dispatch than in arithmetic, and a record has 1e5 samples.
  const auto rows = static_cast<Eigen::Index>(x.size());
  const auto states = static_cast<std::size_t>(n);
  std::vector<double> phi_rows(states * states), last_row(states), z(states, 0.0), next(states);
  for (std::size_t r = 0; r < states; ++r) {
    last_row[r] = a(n - 1, static_cast<Eigen::Index>(r));
    for (std::size_t c = 0; c < states; ++c)
      phi_rows[r * states + c] = phi(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
  }
  Eigen::MatrixXd out(rows, n + 1);
  for (Eigen::Index k = 0; k < rows; ++k) {
    const auto i = static_cast<std::size_t>(k);
    double highest = x[i] / lead;
    for (std::size_t r = 0; r < states; ++r) {
      out(k, static_cast<Eigen::Index>(r)) = z[r];
      highest += last_row[r] * z[r];
    }
    out(k, n) = highest;
    if (k + 1 == rows) break;
    const double ramp = hold == Hold::kFirst ? x[i + 1] - x[i] : 0.0;
    for (std::size_t r = 0; r < states; ++r) {
      double v = gamma_sample(static_cast<Eigen::Index>(r)) * x[i] +
                 gamma_ramp(static_cast<Eigen::Index>(r)) * ramp;
      for (std::size_t c = 0; c < states; ++c) v += phi_rows[r * states + c] * z[c];
      next[r] = v;
    }
    z.swap(next);
  }
  return out;
}

}  // namespace hydroservo
