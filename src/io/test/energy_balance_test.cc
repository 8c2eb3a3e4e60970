// The run's energy balance (simulation/energy_balance.h) against the closed forms and the
// recorded signals: it closes to 1e-6 of the pump's work on both plants, with and without a
// pump, and each term that has an independent reference meets it.

#include <algorithm>
#include <cmath>
#include <span>
#include <string>

#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "io/test/shut_valve_scenario.h"
#include "model/supplied_plant.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

Scenario Example(const std::string& name) {
  return LoadScenario(std::string(HYDROSERVO_EXAMPLES_DIR) + "/" + name);
}

// |residual| <= 1e-6 of the pump's work, and the work on the load meets its parts as closely.
void ExpectBalanceCloses(const EnergyBalance& e) {
  ASSERT_GT(e.pump_work_j, 0.0);
  EXPECT_LE(std::abs(e.balance_residual_j), 1e-6 * e.pump_work_j) << e.balance_residual_j;
  const double parts_j = e.friction_loss_j + e.external_work_j + e.end_stop_work_j +
                         e.kinetic_energy_change_j + e.spring_energy_change_j;
  EXPECT_LE(std::abs(e.load_work_j - parts_j), 1e-6 * e.pump_work_j);
  EXPECT_GE(e.valve_throttling_loss_j, 0.0);
  EXPECT_GE(e.leakage_loss_j, 0.0);
  EXPECT_GE(e.friction_loss_j, 0.0);
  ASSERT_TRUE(e.efficiency);
  EXPECT_DOUBLE_EQ(*e.efficiency,
                   e.load_work_j / (e.pump_work_j + std::max(0.0, -e.stored_energy_change_j)));
  EXPECT_LE(*e.efficiency, 1.0);
}

// The trapezoid rule over the recorded grid.
double Trapezoid(std::span<const double> t, std::span<const double> f) {
  double sum = 0.0;
  for (std::size_t i = 1; i < t.size(); ++i) sum += 0.5 * (t[i] - t[i - 1]) * (f[i] + f[i - 1]);
  return sum;
}

TEST(EnergyBalance, ClosesOnThePumpExample) {
  const SimulationResult r = Simulate(Example("press_with_pump.toml"));
  const EnergyBalance& e = r.energy;
  ExpectBalanceCloses(e);
  // The dwell spills the pump's flow over the relief: 45 % of its work is heat there.
  EXPECT_GT(e.relief_loss_j, 0.4 * e.pump_work_j);
  // The pump's work from the recorded p_s and Q_pump, on the 1 ms grid: within the trapezoid's
  // error there (the relief's opening is a kink of p_s).
  std::vector<double> power;
  const auto p = r.signals.Column("supply_pressure_pa"), q = r.signals.Column("pump_flow_m3_s");
  for (std::size_t i = 0; i < p.size(); ++i) power.push_back(p[i] * q[i]);
  EXPECT_NEAR(Trapezoid(r.signals.Column("t_s"), power), e.pump_work_j, 1e-3 * e.pump_work_j);
}

TEST(EnergyBalance, ClosesOnTheConstantSupplyPressAndMeetsItsSignals) {
  Scenario s = Example("press_single_rod.toml");
  s.output_step_s = 1e-5;  // the trapezoid's reference on a grid fine enough to meet 1e-5
  const SimulationResult r = Simulate(s);
  const EnergyBalance& e = r.energy;
  ExpectBalanceCloses(e);
  EXPECT_EQ(e.relief_loss_j, 0.0);
  const double supply_pa = std::get<TwoChamberOptions>(s.plant).parameters.supply_pressure_pa;
  const auto t = r.signals.Column("t_s");
  const auto qpa = r.signals.Column("q_pa_m3_s"), qpb = r.signals.Column("q_pb_m3_s");
  std::vector<double> supply_w, external_w;
  const auto v = r.signals.Column("velocity_m_s"), f = r.signals.Column("external_force_n");
  for (std::size_t i = 0; i < t.size(); ++i) {
    supply_w.push_back(supply_pa * (qpa[i] + qpb[i]));
    external_w.push_back(f[i] * v[i]);
  }
  EXPECT_NEAR(Trapezoid(t, supply_w), e.pump_work_j, 1e-5 * e.pump_work_j);
  EXPECT_NEAR(Trapezoid(t, external_w), e.external_work_j, 1e-5 * e.pump_work_j);
}

TEST(EnergyBalance, ClosesOnThePapersPlantWithEitherSupply) {
  Scenario s = DefaultScenario();
  s.output_step_s = 1e-5;
  const SimulationResult r = Simulate(s);
  ExpectBalanceCloses(r.energy);
  // The supply edge's flow, sgn(x_v) Q_L, at P_s: the ideal supply's work.
  const double supply_pa = s.paper_plant()->supply_pressure_pa;
  const auto x_v = r.signals.Column("spool_position_m"), q_l = r.signals.Column("load_flow_m3_s");
  std::vector<double> supply_w;
  for (std::size_t i = 0; i < x_v.size(); ++i)
    supply_w.push_back(supply_pa * (x_v[i] >= 0.0 ? q_l[i] : -q_l[i]));
  EXPECT_NEAR(Trapezoid(r.signals.Column("t_s"), supply_w), r.energy.pump_work_j,
              1e-5 * r.energy.pump_work_j);

  s.supply.kind = SupplyKind::kPump;
  ExpectBalanceCloses(Simulate(s, {.record_signals = false}).energy);
}

TEST(EnergyBalance, DeadHeadingSpillsThePumpsWorkOverTheRelief) {
  // The valve shut (critical centre, spool centred, no leakage) and p_s at its static balance
  // from the start: the pump's work and the relief's loss are (p* - P_t) Q_pump(p*) T, nothing
  // is stored, throttled or delivered. bdf holds the stiff node (8.6e3 1/s) at its balance.
  Scenario s = ParseScenario(ShutValveScenario("", "", "pump", "0.05"), "test.toml");
  s.solver.method = SolverMethod::kBdf;
  const SimulationResult r = Simulate(s);
  const EnergyBalance& e = r.energy;
  const double p_star = r.signals.Column("supply_pressure_pa").front();
  EXPECT_NEAR(r.signals.Column("supply_pressure_pa").back(), p_star, 1e-12 * p_star);
  const std::unique_ptr<Plant> plant = MakeSuppliedPlant(s.plant, s.supply);
  const double expected_j = p_star * plant->supply()->PumpFlow(p_star) * s.duration_s;
  EXPECT_NEAR(e.pump_work_j, expected_j, 1e-12 * expected_j);
  EXPECT_NEAR(e.relief_loss_j, expected_j, 1e-9 * expected_j);
  EXPECT_EQ(e.valve_throttling_loss_j, 0.0);
  EXPECT_EQ(e.load_work_j, 0.0);
  EXPECT_NEAR(e.stored_energy_change_j, 0.0, 1e-12 * expected_j);
  ExpectBalanceCloses(e);

  // auto's dopri5 runs at its stability limit there (h lambda near 3.3): its steps chatter about
  // p*, and the node's rate along the interpolant, (p - P_t) C p_s', no longer integrates to the
  // stored energy's change. The bound measured: 1.8e-6 of the pump's work, at atol 10 Pa as at
  // 0.01 Pa (the chatter is the method's stability, not its tolerance).
  s.solver.method = SolverMethod::kDopri5;
  const EnergyBalance chattering = Simulate(s, {.record_signals = false}).energy;
  EXPECT_LT(std::abs(chattering.balance_residual_j), 2e-6 * chattering.pump_work_j);
}

}  // namespace
}  // namespace hydroservo
