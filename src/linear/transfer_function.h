#pragma once
// SISO transfer functions, continuous (s) or discrete (z, with a sample time). A value, as in
// python-control and Drake: convert to state space to simulate.

#include <string>
#include <vector>

#include "linear/polynomial.h"

namespace hydroservo {

class TransferFunction {
 public:
  /// num(s) / den(s); sample_time_s > 0 makes it a discrete num(z) / den(z).
  /// @throws std::invalid_argument for a zero denominator, a numerator of higher degree
  ///         (improper) or a negative or non-finite sample time.
  TransferFunction(Polynomial num, Polynomial den, double sample_time_s = 0.0);

  const Polynomial& num() const { return num_; }
  const Polynomial& den() const { return den_; }
  double sample_time_s() const { return ts_; }
  bool is_discrete() const { return ts_ > 0.0; }

  std::vector<Complex> Poles() const { return den_.Roots(); }
  std::vector<Complex> Zeros() const { return num_.Roots(); }
  /// All poles in the open left half-plane (inside the unit circle when discrete), by a margin of
  /// 1e-9 of their size: a pair on the imaginary axis that rounding moved left does not count,
  /// nor a discrete pole at z = 1 (den VanishesAtOne and a pole within 1e-5 of 1: a sampled
  /// integrator).
  bool IsStable() const;
  /// G(0) (continuous) or G(1) (discrete); infinity with the numerator's sign for a pole there
  /// (discrete: den VanishesAtOne in a system not stable).
  double DcGain() const;

  Complex Evaluate(Complex s) const { return num_(s) / den_(s); }
  /// G(j w) (continuous) or G(e^{j w T}) (discrete).
  Complex FrequencyResponse(double w_rad_s) const;

  /// The same system with a monic denominator.
  TransferFunction Normalized() const;
  /// "9272 / (s^3 + 205.5 s^2 + 10560 s)".
  std::string ToString() const;

 private:
  Polynomial num_, den_;
  double ts_;
};

/// g2 after g1.  @throws std::invalid_argument when the sample times differ.
TransferFunction Series(const TransferFunction& g1, const TransferFunction& g2);
TransferFunction Parallel(const TransferFunction& g1, const TransferFunction& g2);
/// g / (1 - sign g h): sign = -1 is negative feedback, as MATLAB's and python-control's feedback.
TransferFunction Feedback(const TransferFunction& g, const TransferFunction& h, int sign = -1);
/// Unity negative feedback g / (1 + g).
TransferFunction Feedback(const TransferFunction& g);
/// Cancels pole-zero pairs closer than tolerance (relative to the pair's size), as minreal.
TransferFunction MinimalRealization(const TransferFunction& g, double tolerance = 1e-8);

/// Formats a polynomial in s (or z) with %g-style coefficients.
std::string PolynomialToString(const Polynomial& p, char variable);

}  // namespace hydroservo
