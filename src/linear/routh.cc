#include "linear/routh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace hydroservo {

RouthTable Routh(const Polynomial& p) {
  const int n = p.degree();
  if (n < 1) throw std::invalid_argument("the Routh table needs a polynomial of degree >= 1");
  RouthTable t;
  const std::size_t width = static_cast<std::size_t>(n / 2 + 1);
  std::vector<double> first(width, 0.0), second(width, 0.0);
  for (int power = n, i = 0; power >= 0; power -= 2, ++i)
    first[static_cast<std::size_t>(i)] = p.coefficient(power);
  for (int power = n - 1, i = 0; power >= 0; power -= 2, ++i)
    second[static_cast<std::size_t>(i)] = p.coefficient(power);
  t.rows = {first, second};
  double scale = 0.0;
  for (double c : p.coefficients()) scale = std::max(scale, std::abs(c));
  const double epsilon = 1e-9 * scale;
  for (int r = 2; r <= n; ++r) {
    std::vector<double>& above = t.rows[static_cast<std::size_t>(r - 1)];
    const std::vector<double>& two_above = t.rows[static_cast<std::size_t>(r - 2)];
    const bool zero_row = std::all_of(above.begin(), above.end(),
                                      [&](double v) { return std::abs(v) <= 1e-12 * scale; });
    if (zero_row) {
      // Replace by the derivative of the auxiliary polynomial of the row above it.
      const int power = n - (r - 2);
      for (std::size_t i = 0; i < above.size(); ++i)
        above[i] = two_above[i] * static_cast<double>(power - 2 * static_cast<int>(i));
      t.special_case = "auxiliary";
    } else if (std::abs(above[0]) <= 1e-12 * scale) {
      above[0] = epsilon;
      if (t.special_case.empty()) t.special_case = "epsilon";
    }
    std::vector<double> row(width, 0.0);
    for (std::size_t i = 0; i + 1 < width; ++i)
      row[i] = (above[0] * two_above[i + 1] - two_above[0] * above[i + 1]) / above[0];
    t.rows.push_back(row);
  }
  if (std::abs(t.rows.back()[0]) <= 1e-12 * scale && t.special_case.empty()) {
    t.rows.back()[0] = epsilon;
    t.special_case = "epsilon";
  }
  for (std::size_t r = 1; r < t.rows.size(); ++r)
    if ((t.rows[r][0] > 0) != (t.rows[r - 1][0] > 0)) ++t.rhp_roots;
  t.stable = t.rhp_roots == 0 && t.special_case.empty() &&
             std::all_of(t.rows.begin(), t.rows.end(),
                         [](const std::vector<double>& row) { return row[0] > 0 || row[0] < 0; });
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
