#include "linear/routh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hydroservo {
namespace {

// A difference of two products is zero when it is within a few roundings of the products
// themselves: the only scale that tells rounding from a real entry when the coefficients span
// 12 decades and more, as SI units give.
constexpr double kCancellation = 64.0 * std::numeric_limits<double>::epsilon();

// The exponent e of s -> 2^e s that brings the outer coefficients c_n and c_0 to one magnitude
// (2^e n ~ |c_0 / c_n|): a power of two, so that the scaling and its undoing are exact.
int BalancingExponent(const Polynomial& p) {
  const int n = p.degree();
  const double lead = std::abs(p.coefficient(n)), last = std::abs(p.coefficient(0));
  if (lead == 0.0 || last == 0.0) return 0;
  return static_cast<int>(std::lround(std::log2(last / lead) / n));
}

// The small positive number a zero leading entry stands for, small enough that the rows after
// it take the signs of the limit epsilon -> 0+: an entry (eps a - b c) / eps must read as
// -b c / eps, so eps |a| must be far below the smallest |b c|: 1e-10 of the smallest nonzero
// entry squared over the largest.
double Epsilon(const std::vector<std::vector<double>>& rows) {
  double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  for (const std::vector<double>& row : rows)
    for (double v : row)
      if (v != 0.0)
        smallest = std::min(smallest, std::abs(v)), largest = std::max(largest, std::abs(v));
  return largest > 0.0 ? 1e-10 * smallest * (smallest / largest) : 1e-10;
}

}  // namespace

RouthTable Routh(const Polynomial& p) {
  const int n = p.degree();
  if (n < 1) throw std::invalid_argument("the Routh table needs a polynomial of degree >= 1");
  // The table of q(z) = p(2^e z), whose roots are p's over 2^e: the same half planes.
  const int e = BalancingExponent(p);
  const auto scaled = [&](int power) { return std::ldexp(p.coefficient(power), e * power); };
  RouthTable t;
  const std::size_t width = static_cast<std::size_t>(n / 2 + 1);
  std::vector<double> first(width, 0.0), second(width, 0.0);
  for (int power = n, i = 0; power >= 0; power -= 2, ++i)
    first[static_cast<std::size_t>(i)] = scaled(power);
  for (int power = n - 1, i = 0; power >= 0; power -= 2, ++i)
    second[static_cast<std::size_t>(i)] = scaled(power);
  t.rows = {first, second};
  for (int r = 2; r <= n; ++r) {
    std::vector<double>& above = t.rows[static_cast<std::size_t>(r - 1)];
    const std::vector<double>& two_above = t.rows[static_cast<std::size_t>(r - 2)];
    if (std::all_of(above.begin(), above.end(), [](double v) { return v == 0.0; })) {
      // Replace by the derivative of the auxiliary polynomial of the row above it. d/dz of
      // A(2^e z) is 2^e A'(2^e z): the 2^-e makes the row p's own once the scaling is undone.
      const int power = n - (r - 2);
      for (std::size_t i = 0; i < above.size(); ++i)
        above[i] =
            std::ldexp(two_above[i] * static_cast<double>(power - 2 * static_cast<int>(i)), -e);
      t.special_case = "auxiliary";
    } else if (above[0] == 0.0) {
      above[0] = Epsilon(t.rows);
      if (t.special_case.empty()) t.special_case = "epsilon";
    }
    std::vector<double> row(width, 0.0);
    for (std::size_t i = 0; i + 1 < width; ++i) {
      const double left = above[0] * two_above[i + 1], right = two_above[0] * above[i + 1];
      const bool cancels =
          std::abs(left - right) <= kCancellation * (std::abs(left) + std::abs(right));
      row[i] = cancels ? 0.0 : (left - right) / above[0];
    }
    t.rows.push_back(row);
  }
  if (t.rows.back()[0] == 0.0 && t.special_case.empty()) {
    t.rows.back()[0] = Epsilon(t.rows);
    t.special_case = "epsilon";
  }
  for (std::size_t r = 1; r < t.rows.size(); ++r)
    if ((t.rows[r][0] > 0) != (t.rows[r - 1][0] > 0)) ++t.rhp_roots;
  t.stable = t.rhp_roots == 0 && t.special_case.empty() &&
             std::all_of(t.rows.begin(), t.rows.end(),
                         [](const std::vector<double>& row) { return row[0] > 0 || row[0] < 0; });
  // Back to p's table: the entry of row s^m in column j goes with z^(m - 2j), scaled by 2^(e (m -
  // 2j)).
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const int m = n - static_cast<int>(r);
    for (std::size_t j = 0; j < width; ++j)
      t.rows[r][j] = std::ldexp(t.rows[r][j], -e * (m - 2 * static_cast<int>(j)));
  }
  return t;
}

std::optional<GainRange> PdStableKpRange(const TransferFunction& plant, double kd) {
  const TransferFunction g = plant.Normalized();
  if (g.is_discrete() || g.den().degree() != 3 || g.num().degree() != 0)
    throw std::invalid_argument(
        "the PD gain range needs a continuous plant b0 / (s^3 + a2 s^2 + a1 s + a0)");
  const double b0 = g.num().coefficient(0);
  const double a2 = g.den().coefficient(2), a1 = g.den().coefficient(1),
               a0 = g.den().coefficient(0);
  const double c1 = a1 + b0 * kd;
  if (!(a2 > 0.0) || !(c1 > 0.0) || b0 == 0.0) return std::nullopt;
  // c0 = a0 + b0 Kp must lie in (0, a2 c1).
  double lo = -a0 / b0 + 0.0, hi = (a2 * c1 - a0) / b0;  // + 0.0: no -0 for a0 = 0
  if (lo > hi) std::swap(lo, hi);
  return GainRange{lo, hi};
}

}  // namespace hydroservo
