#pragma once
// Polynomials with real coefficients, written highest power first as MATLAB and python-control do.

#include <complex>
#include <vector>

namespace hydroservo {

using Complex = std::complex<double>;

class Polynomial {
 public:
  /// The zero polynomial.
  Polynomial() : c_{0.0} {}
  /// Coefficients highest power first, {1, 205.5, 10560, 0} = s^3 + 205.5 s^2 + 10560 s. Leading
  /// zeros are dropped.
  /// @throws std::invalid_argument for an empty list or a coefficient that is not finite.
  explicit Polynomial(std::vector<double> coefficients);
  /// leading * prod (s - r); complex roots must come in conjugate pairs.
  static Polynomial FromRoots(const std::vector<Complex>& roots, double leading = 1.0);

  const std::vector<double>& coefficients() const { return c_; }
  int degree() const { return static_cast<int>(c_.size()) - 1; }
  double leading() const { return c_.front(); }
  bool is_zero() const { return c_.size() == 1 && c_[0] == 0.0; }
  /// The coefficient of s^power (0 beyond the degree).
  double coefficient(int power) const;

  /// p(1) within rounding of its coefficients (1e-12 of the sum of their magnitudes): a root at 1,
  /// as an integrator's pole sampled (z = e^{0 T}) is, which expansion into coefficients leaves
  /// there only to rounding.
  bool VanishesAtOne() const;

  Complex operator()(Complex s) const;
  double operator()(double s) const;

  Polynomial operator+(const Polynomial& o) const;
  Polynomial operator-(const Polynomial& o) const;
  Polynomial operator*(const Polynomial& o) const;
  Polynomial operator*(double k) const;
  Polynomial Derivative() const;

  /// Roots as the eigenvalues of the balanced companion matrix (what MATLAB's roots does); roots
  /// at zero are split off exactly first.
  std::vector<Complex> Roots() const;

 private:
  std::vector<double> c_;
};

}  // namespace hydroservo
