#include "linear/balance.h"

#include <cmath>

namespace hydroservo {

void Balance(Eigen::MatrixXd& a) {
  const Eigen::Index n = a.rows();
  constexpr double kRadix = 2.0;
  bool converged = false;
  while (!converged) {
    converged = true;
    for (Eigen::Index i = 0; i < n; ++i) {
      double column = 0.0, row = 0.0;
      for (Eigen::Index j = 0; j < n; ++j) {
        if (j == i) continue;
        column += std::abs(a(j, i));
        row += std::abs(a(i, j));
      }
      if (column == 0.0 || row == 0.0) continue;
      double g = row / kRadix, f = 1.0;
      const double s = column + row;
      while (column < g) {
        f *= kRadix;
        column *= kRadix * kRadix;
      }
      g = row * kRadix;
      while (column > g) {
        f /= kRadix;
        column /= kRadix * kRadix;
      }
      if ((column + row) / f < 0.95 * s) {
        converged = false;
        a.row(i) /= f;
        a.col(i) *= f;
      }
    }
  }
}

StateSpace Balanced(StateSpace s) {
  const Eigen::Index n = s.a.rows();
  if (!s.a.allFinite()) return s;
  bool changed = true;
  for (int sweep = 0; sweep < 100 && changed; ++sweep) {
    changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      const double row = s.a.row(i).cwiseAbs().sum() - std::abs(s.a(i, i));
      double col = s.a.col(i).cwiseAbs().sum() - std::abs(s.a(i, i));
      if (!(row > 0.0) || !(col > 0.0) || !std::isfinite(row + col)) continue;
      const double sum = row + col;
      double f = 1.0;
      while (col < row / 2) f *= 2, col *= 4;
      while (col > row * 2) f /= 2, col /= 4;
      if ((col + row) / f >= 0.95 * sum) continue;
      changed = true;
      s.a.row(i) /= f;
      s.a.col(i) *= f;
      s.b.row(i) /= f;
      s.c.col(i) *= f;
    }
  }
  return s;
}

}  // namespace hydroservo
