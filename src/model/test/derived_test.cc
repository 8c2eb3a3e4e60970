// The blocked-piston pressure: the valve fully open, the piston held, leakage balancing the
// orifice flow. Checked against the unregularized orifice's closed form and a simulation.

#include <cmath>

#include <gtest/gtest.h>

#include "model/derived.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

// C_tm P = C_0 x_v sqrt(P_s - P) squared is C_tm^2 P^2 + K P - K P_s = 0 with K = (C_0 x_v)^2;
// its positive root, written without the cancellation of -K + sqrt(...).
double UnregularizedBlockedPressure(const PlantParameters& p) {
  const double k = std::pow(Derive(p).c0 * p.max_spool_position_m, 2);
  const double c2 = p.leakage_m3_per_s_pa * p.leakage_m3_per_s_pa;
  const double ps = p.supply_pressure_pa;
  return 2.0 * k * ps / (k + std::sqrt(k * k + 4.0 * c2 * k * ps));
}

// The regularized root dp / (dp^2 + p_cr^2)^(1/4) is sqrt(dp) (1 + p_cr^2 / dp^2)^(-1/4): the flow
// is low by at most p_cr^2 / (4 dp^2). A flow error e shifts the balance C_tm P = Q by at most
// e Q / C_tm = e P, since Q falls with P.
double RegularizationBound(const PlantParameters& p, double pressure_pa) {
  const double drop_pa = p.supply_pressure_pa - pressure_pa;
  return pressure_pa * std::pow(p.transition_pressure_pa / drop_pa, 2) / 4.0;
}

TEST(BlockedPiston, AgreesWithTheUnregularizedClosedFormWithinTheRegularizationError) {
  // (paper-table1's small leakage leaves a drop below p_cr, where the bound says little.)
  const PlantParameters p = ParameterSet("paper-5.2");
  const double exact_pa = UnregularizedBlockedPressure(p);
  const BlockedPiston b = SolveBlockedPiston(p);
  EXPECT_LT(b.load_pressure_pa, exact_pa);  // the regularized flow is the smaller
  EXPECT_LE(exact_pa - b.load_pressure_pa, RegularizationBound(p, exact_pa));
  EXPECT_DOUBLE_EQ(b.force_n, p.piston_area_m2 * b.load_pressure_pa);
  // Issue 10: paper-5.2 holds about 2.48 MPa, about 596 N, not P_s A = 1200 N.
  EXPECT_NEAR(b.load_pressure_pa, 2.48e6, 0.01e6);
  EXPECT_NEAR(b.force_n, 596.0, 2.0);
}

TEST(BlockedPiston, ConvergesToTheClosedFormAsTheTransitionPressureVanishes) {
  PlantParameters p = ParameterSet("paper-5.2");
  p.transition_pressure_pa = 1.0;
  const double exact_pa = UnregularizedBlockedPressure(p);
  EXPECT_NEAR(SolveBlockedPiston(p).load_pressure_pa, exact_pa, 1e-9 * exact_pa);
}

TEST(BlockedPiston, ReachesTheSupplyPressureWithoutLeakage) {
  PlantParameters p = ParameterSet("paper-5.2");
  p.leakage_m3_per_s_pa = 0.0;
  EXPECT_EQ(SolveBlockedPiston(p).load_pressure_pa, p.supply_pressure_pa);
  EXPECT_EQ(SolveBlockedPiston(p).force_n, Derive(p).stall_force_n);
}

TEST(BlockedPiston, IsWhereTheSimulatedHeldPistonsPressureSettles) {
  // The piston held by a mass so large it cannot move, the valve commanded fully open: the
  // pressure settles with a time constant of about 1.5 ms (4 beta_e / V_t times C_tm + K_c).
  Scenario s;
  s.controller = OpenLoopOptions{Reference::Step({10.0, 10.0, 0.0})};
  std::get<PlantParameters>(s.plant).mass_kg = 1e12;
  s.duration_s = 0.1;
  // Tolerances 1e4 times tighter than the default's (5 Pa, 1e-6) so that the comparison is of
  // the steady state, not of the integrator's error.
  s.solver.relative_tolerance = 1e-10;
  s.solver.absolute_tolerance_scale = 1e-4;
  const SimulationResult r = Simulate(s);
  const BlockedPiston b = SolveBlockedPiston(std::get<PlantParameters>(s.plant));
  const double spool_m = r.signals.Column("spool_position_m").back();
  const double velocity_m_s = r.signals.Column("velocity_m_s").back();
  const double pressure_pa = r.signals.Column("load_pressure_pa").back();
  EXPECT_EQ(spool_m, std::get<PlantParameters>(s.plant).max_spool_position_m);
  EXPECT_LT(std::abs(velocity_m_s), 1e-9);
  EXPECT_NEAR(pressure_pa, b.load_pressure_pa, 1e-9 * b.load_pressure_pa)
      << "difference " << pressure_pa - b.load_pressure_pa << " Pa";
}

}  // namespace
}  // namespace hydroservo
