#include "simulation/state_jacobian.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "model/plant_jacobian.h"

namespace hydroservo {

void StateJacobian(const PlantSystem& f, double t_s, const StateVector& x, const StateVector& f0,
                   const StateVector& atol, double rtol, SmallMatrix& a) {
  const Plant& plant = *f.plant;
  const CommandLaw& law = *f.law;
  const PlantMode mode = f.mode;
  const std::size_t n = f.integrated_states;
  const std::size_t plant_states = plant.states().size();
  const auto increment = [&](std::size_t j) {
    const double scale = std::max(std::abs(x[j]), atol[j] / rtol);
    return std::sqrt(std::numeric_limits<double>::epsilon()) * scale;
  };
  const double u = law.Command(t_s, x, mode);
  const auto rows = static_cast<Eigen::Index>(n);
  a.setZero(rows, rows);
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
      f(t_s, q, f1);
      for (std::size_t i = first; i < n; ++i)
        a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = (f1[i] - f0[i]) / h;
    }
  }
}

}  // namespace hydroservo
