#include "simulation/state_jacobian.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hydroservo {

Eigen::MatrixXd StateJacobian(const Plant& plant, const CommandLaw& law, PlantMode mode, double t_s,
                              const StateVector& x, const StateVector& f0, std::size_t n,
                              const StateVector& atol, double rtol, const StateRhs& rhs) {
  const std::size_t plant_states = plant.states().size();
  const auto increment = [&](std::size_t j) {
    const double scale = std::max(std::abs(x[j]), atol[j] / rtol);
    return std::sqrt(std::numeric_limits<double>::epsilon()) * scale;
  };
  const double u = law.Command(t_s, x, mode);
  const auto rows = static_cast<Eigen::Index>(n);
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(rows, rows);
  const auto np = static_cast<Eigen::Index>(plant_states);
  if (mode == 0) {
    const PlantJacobian pj = plant.Linearize(t_s, x, u);
    a.topLeftCorner(np, np) = pj.a;
    if (law.varies()) {
      for (std::size_t j = 0; j < n; ++j) {
        StateVector q = x;
        const double h = increment(j);
        q[j] += h;
        const double du_dxj = (law.Command(t_s, q, mode) - u) / h;
        a.col(static_cast<Eigen::Index>(j)).head(np) += pj.b * du_dxj;
      }
    }
  }
  const bool plant_rows_by_difference = mode != 0;
  if (plant_rows_by_difference || n > plant_states) {
    StateVector f1;
    const std::size_t first = plant_rows_by_difference ? 0 : plant_states;
    for (std::size_t j = 0; j < n; ++j) {
      StateVector q = x;
      const double h = increment(j);
      q[j] += h;
      rhs(t_s, q, f1);
      for (std::size_t i = first; i < n; ++i)
        a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (f1[i] - f0[i]) / h;
    }
  }
  return a;
}

}  // namespace hydroservo
