// The supplied plant: its linearization through p_s against finite differences of its own
// right-hand side, and the supply edge's flow on the paper's load-pressure plant.

#include "model/supplied_plant.h"

#include <cmath>

#include <gtest/gtest.h>

#include "model/load_pressure_plant.h"
#include "model/plant_jacobian.h"
#include "model/signal_names.h"

namespace hydroservo {
namespace {

// Central differences of Derivatives, each state stepped by 1e-6 of its scale.
PlantJacobian ByDifferences(const Plant& plant, const StateVector& x, double u) {
  const auto n = static_cast<Eigen::Index>(plant.states().size());
  PlantJacobian j{Eigen::MatrixXd::Zero(n, n), Eigen::VectorXd::Zero(n)};
  StateVector up, down;
  for (Eigen::Index c = 0; c <= n; ++c) {
    StateVector xp = x, xm = x;
    double up_u = u, down_u = u;
    double h;
    if (c < n) {
      const auto i = static_cast<std::size_t>(c);
      h = 1e-6 * std::max(std::abs(x[i]), 1e3 * plant.states()[i].default_absolute_tolerance);
      xp[i] += h;
      xm[i] -= h;
    } else {
      h = 1e-6;
      up_u += h;
      down_u -= h;
    }
    plant.Derivatives(0.0, xp, up_u, 0, up);
    plant.Derivatives(0.0, xm, down_u, 0, down);
    for (Eigen::Index r = 0; r < n; ++r) {
      const double d =
          (up[static_cast<std::size_t>(r)] - down[static_cast<std::size_t>(r)]) / (2.0 * h);
      (c < n ? j.a(r, c) : j.b(r)) = d;
    }
  }
  return j;
}

void ExpectJacobiansAgree(const Plant& plant, const StateVector& x, double u) {
  const PlantJacobian ad = plant.Linearize(0.0, x, u);
  const PlantJacobian fd = ByDifferences(plant, x, u);
  ASSERT_EQ(ad.a.rows(), static_cast<Eigen::Index>(plant.states().size()));
  for (Eigen::Index r = 0; r < ad.a.rows(); ++r) {
    const double scale = std::max(ad.a.row(r).cwiseAbs().maxCoeff(), std::abs(ad.b(r)));
    for (Eigen::Index c = 0; c < ad.a.cols(); ++c)
      EXPECT_NEAR(ad.a(r, c), fd.a(r, c), 1e-6 * scale)
          << plant.states()[r].name << " by " << plant.states()[c].name;
    EXPECT_NEAR(ad.b(r), fd.b(r), 1e-6 * scale) << plant.states()[r].name << " by the command";
  }
}

SupplyOptions PumpWithAccumulatorAndLag() {
  SupplyOptions s;
  s.kind = SupplyKind::kPump;
  s.pump.accumulator_volume_m3 = 0.32e-3;
  s.pump.accumulator_precharge_pa = 7e6;
  s.pump.relief_time_constant_s = 5e-3;
  return s;
}

TEST(SuppliedPlant, TwoChamberLinearizationThroughTheSupplyMatchesFiniteDifferences) {
  const std::unique_ptr<Plant> plant =
      MakeSuppliedPlant(TwoChamberOptions{}, PumpWithAccumulatorAndLag());
  ASSERT_EQ(plant->states().size(), 8u);
  StateVector x{};
  x[0] = 0.01, x[1] = 0.05, x[2] = 4e6, x[3] = 3e6, x[4] = 3e-5;
  x[6] = 10.3e6;  // p_s: the relief in its override band, the accumulator charged
  x[7] = 10.2e6;  // p_c
  ExpectJacobiansAgree(*plant, x, 2.0);
  // p_s couples both ways: a higher p_s fills the cap chamber faster through P-A, a higher cap
  // pressure draws less from the node.
  const PlantJacobian j = plant->Linearize(0.0, x, 2.0);
  EXPECT_GT(j.a(2, 6), 0.0);
  EXPECT_GT(j.a(6, 2), 0.0);
}

TEST(SuppliedPlant, LoadPressureLinearizationThroughTheSupplyMatchesFiniteDifferences) {
  SupplyOptions s;
  s.kind = SupplyKind::kPump;
  const std::unique_ptr<Plant> plant = MakeSuppliedPlant(PlantParameters{}, s);
  StateVector x{};
  x[1] = 0.02, x[2] = 1e6, x[3] = -5e-5;
  x[5] = 5.2e6;
  ExpectJacobiansAgree(*plant, x, -1.0);
}

TEST(SuppliedPlant, LoadPressurePlantDrawsItsSupplyEdgesFlow) {
  SupplyOptions s;
  s.kind = SupplyKind::kPump;
  const PlantParameters p;
  const std::unique_ptr<Plant> plant = MakeSuppliedPlant(p, s);
  const int draw = plant->SignalIndex(signal_name::kValveSupplyFlowM3S);
  const double c0 = p.discharge_coefficient * p.area_gradient_m / std::sqrt(p.density_kg_m3);
  const double p_cr2 = p.transition_pressure_pa * p.transition_pressure_pa;
  for (double spool_m : {1e-4, -1e-4}) {
    StateVector x{};
    x[2] = 1e6;  // P_L
    x[3] = spool_m;
    x[5] = 4e6;  // p_s
    // C_0 |x_v| r(p_s - sgn(x_v) P_L)
    const double drop = 4e6 - (spool_m > 0 ? 1e6 : -1e6);
    const double expected = c0 * std::abs(spool_m) * drop / std::pow(drop * drop + p_cr2, 0.25);
    EXPECT_NEAR(plant->Signal(draw, 0.0, x, 0), expected, 1e-12 * expected);
  }
}

}  // namespace
}  // namespace hydroservo
