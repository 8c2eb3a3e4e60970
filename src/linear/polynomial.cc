#include "linear/polynomial.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "linear/balance.h"

namespace hydroservo {
Polynomial::Polynomial(std::vector<double> coefficients) : c_(std::move(coefficients)) {
  if (c_.empty()) throw std::invalid_argument("a polynomial needs at least one coefficient");
  for (double v : c_)
    if (!std::isfinite(v)) throw std::invalid_argument("polynomial coefficients must be finite");
  const auto first = std::find_if(c_.begin(), c_.end(), [](double v) { return v != 0.0; });
  if (first == c_.end()) {
    c_ = {0.0};
  } else {
    c_.erase(c_.begin(), first);
  }
}

Polynomial Polynomial::FromRoots(const std::vector<Complex>& roots, double leading) {
  std::vector<Complex> c{leading};
  for (const Complex& r : roots) {
    c.push_back(0.0);
    for (std::size_t i = c.size() - 1; i > 0; --i) c[i] -= r * c[i - 1];
  }
  std::vector<double> real(c.size());
  std::transform(c.begin(), c.end(), real.begin(), [](Complex v) { return v.real(); });
  return Polynomial(real);
}

bool Polynomial::VanishesAtOne() const {
  double value = 0.0, size = 0.0;
  for (double c : c_) value += c, size += std::abs(c);
  return std::abs(value) <= 1e-12 * size;
}

double Polynomial::coefficient(int power) const {
  if (power < 0 || power > degree()) return 0.0;
  return c_[static_cast<std::size_t>(degree() - power)];
}

Complex Polynomial::operator()(Complex s) const {
  Complex v = 0.0;
  for (double c : c_) v = v * s + c;
  return v;
}

double Polynomial::operator()(double s) const {
  double v = 0.0;
  for (double c : c_) v = v * s + c;
  return v;
}

Polynomial Polynomial::operator+(const Polynomial& o) const {
  const int n = std::max(degree(), o.degree());
  std::vector<double> r(static_cast<std::size_t>(n) + 1);
  for (int p = 0; p <= n; ++p)
    r[static_cast<std::size_t>(n - p)] = coefficient(p) + o.coefficient(p);
  return Polynomial(r);
}

Polynomial Polynomial::operator-(const Polynomial& o) const { return *this + o * -1.0; }

Polynomial Polynomial::operator*(const Polynomial& o) const {
  std::vector<double> r(c_.size() + o.c_.size() - 1, 0.0);
  for (std::size_t i = 0; i < c_.size(); ++i)
    for (std::size_t j = 0; j < o.c_.size(); ++j) r[i + j] += c_[i] * o.c_[j];
  return Polynomial(r);
}

Polynomial Polynomial::operator*(double k) const {
  std::vector<double> r = c_;
  for (double& v : r) v *= k;
  return Polynomial(r);
}

Polynomial Polynomial::Derivative() const {
  if (degree() == 0) return Polynomial();
  std::vector<double> r;
  for (int p = degree(); p >= 1; --p) r.push_back(p * coefficient(p));
  return Polynomial(r);
}

std::vector<Complex> Polynomial::Roots() const {
  std::vector<Complex> roots;
  std::vector<double> c = c_;
  while (c.size() > 1 && c.back() == 0.0) {  // exact roots at zero
    c.pop_back();
    roots.emplace_back(0.0, 0.0);
  }
  const Eigen::Index n = static_cast<Eigen::Index>(c.size()) - 1;
  if (n <= 0) return roots;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j) companion(0, j) = -c[static_cast<std::size_t>(j + 1)] / c[0];
  for (Eigen::Index i = 1; i < n; ++i) companion(i, i - 1) = 1.0;
  Balance(companion);
  Eigen::EigenSolver<Eigen::MatrixXd> solver(companion, false);
  for (Eigen::Index i = 0; i < n; ++i) roots.push_back(solver.eigenvalues()(i));
  // A fixed order (descending real part, then imaginary) keeps outputs deterministic and readable.
  std::sort(roots.begin(), roots.end(), [](Complex a, Complex b) {
    return a.real() != b.real() ? a.real() > b.real() : a.imag() > b.imag();
  });
  return roots;
}

}  // namespace hydroservo
