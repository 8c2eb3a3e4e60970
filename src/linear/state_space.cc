#include "linear/state_space.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include "linear/balance.h"

namespace hydroservo {

void StateSpace::Validate() const {
  const auto n = a.rows();
  if (a.cols() != n || b.rows() != n || b.cols() != 1 || c.rows() != 1 || c.cols() != n ||
      d.rows() != 1 || d.cols() != 1)
    throw std::invalid_argument(fmt::format(
        "state space shapes must be A {0}x{0}, B {0}x1, C 1x{0}, D 1x1; got A {1}x{2}, B {3}x{4}, "
        "C {5}x{6}, D {7}x{8}",
        n, a.rows(), a.cols(), b.rows(), b.cols(), c.rows(), c.cols(), d.rows(), d.cols()));
}

StateSpace ToStateSpace(const TransferFunction& g) {
  const TransferFunction m = g.Normalized();
  const int n = m.den().degree();
  StateSpace s;
  s.sample_time_s = g.sample_time_s();
  s.a = Eigen::MatrixXd::Zero(n, n);
  s.b = Eigen::MatrixXd::Zero(n, 1);
  s.c = Eigen::MatrixXd::Zero(1, n);
  s.d = Eigen::MatrixXd::Constant(1, 1, m.num().coefficient(n));
  // x1' = x2, ..., xn' = -a0 x1 - ... - a_{n-1} xn + u; y = sum (b_i - b_n a_i) x_{i+1} + b_n u.
  for (int i = 0; i + 1 < n; ++i) s.a(i, i + 1) = 1.0;
  for (int i = 0; i < n; ++i) {
    s.a(n - 1, i) = -m.den().coefficient(i);
    s.c(0, i) = m.num().coefficient(i) - s.d(0, 0) * m.den().coefficient(i);
  }
  if (n > 0) s.b(n - 1, 0) = 1.0;
  return s;
}

Polynomial CharacteristicPolynomial(const Eigen::MatrixXd& m) {
  if (m.rows() == 0) return Polynomial({1.0});
  Eigen::MatrixXd balanced = m;
  Balance(balanced);
  Eigen::EigenSolver<Eigen::MatrixXd> solver(balanced, false);
  std::vector<Complex> roots;
  for (Eigen::Index i = 0; i < m.rows(); ++i) roots.push_back(solver.eigenvalues()(i));
  return Polynomial::FromRoots(roots);
}

TransferFunction ToTransferFunction(const StateSpace& s) {
  s.Validate();
  const Polynomial open = CharacteristicPolynomial(s.a);
  const Polynomial closed = CharacteristicPolynomial(s.a - s.b * s.c);
  // The difference cancels in its leading terms; what is left of a coefficient at rounding level
  // of the two it came from is a zero, not a tiny coefficient with a root near infinity.
  const int n = open.degree();
  std::vector<double> num(static_cast<std::size_t>(n) + 1);
  for (int p = 0; p <= n; ++p) {
    const double o = open.coefficient(p), c = closed.coefficient(p);
    const double diff = c - o;
    num[static_cast<std::size_t>(n - p)] =
        std::abs(diff) <= 1e-10 * std::max(std::abs(o), std::abs(c)) ? 0.0 : diff;
  }
  return TransferFunction(Polynomial(num) + open * s.d(0, 0), open, s.sample_time_s);
}

}  // namespace hydroservo
