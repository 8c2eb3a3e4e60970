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

}  // namespace hydroservo
