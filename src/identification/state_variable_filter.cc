#include "identification/state_variable_filter.h"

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

  const auto rows = static_cast<Eigen::Index>(x.size());
  Eigen::MatrixXd out(rows, n + 1);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
  for (Eigen::Index k = 0; k < rows; ++k) {
    const auto i = static_cast<std::size_t>(k);
    out.row(k).head(n) = z.transpose();
    out(k, n) = x[i] / lead + (a.row(n - 1) * z)(0);
    if (k + 1 < rows) {
      z = phi * z + gamma_sample * x[i];
      if (hold == Hold::kFirst) z += gamma_ramp * (x[i + 1] - x[i]);
    }
  }
  return out;
}

}  // namespace hydroservo
