// The supply unit's laws against DESIGN.md 2c's closed forms.

#include "model/supply_unit.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

constexpr SupplyPlantContext kPlant{10e6, 1.4e9, 0.0, 1e5};

SupplyUnit UnitOf(PumpSupplyParameters p) {
  Validate(p, kPlant);
  return SupplyUnit(Resolved(p, kPlant), kPlant);
}

TEST(SupplyUnit, DefaultsFollowThePlantAndTheOtherKeys) {
  const PumpSupplyParameters r = Resolved({}, kPlant);
  EXPECT_EQ(r.relief_cracking_pressure_pa, 10e6);
  EXPECT_DOUBLE_EQ(r.relief_override_pa, 1e6);
  EXPECT_NEAR(r.theoretical_flow_m3_s(), 18.0 / 60000.0, 1e-9);  // 18 L/min
  EXPECT_DOUBLE_EQ(r.relief_full_flow_m3_per_s, 2.0 * r.theoretical_flow_m3_s());
  EXPECT_EQ(r.supply_bulk_modulus_pa, 1.4e9);
}

TEST(SupplyUnit, ReliefIsShutBelowCrackingAndPassesItsFullFlowAtCrackingPlusOverride) {
  const SupplyUnit u = UnitOf({});
  const PumpSupplyParameters& p = u.parameters();
  EXPECT_EQ(u.ReliefFlow(9.8e6, 9.8e6), 0.0);  // below cracking by more than the blend
  // The clamp is exact from 1 + e on: fully open, K_rv sqrt(dp), K_rv = Q_full / sqrt(p_crack +
  // dp_ov); r(dp) = dp / (dp^2 + p_cr^2)^(1/4) is sqrt(dp) to (p_cr / dp)^2 / 4 = 2e-5.
  const double full_pa = p.relief_cracking_pressure_pa + p.relief_override_pa;
  const double open_pa = p.relief_cracking_pressure_pa + (1.0 + kClampBlend) * p.relief_override_pa;
  EXPECT_NEAR(
      u.ReliefFlow(open_pa, open_pa) / (p.relief_full_flow_m3_per_s * std::sqrt(open_pa / full_pa)),
      1.0, 3e-5);
  // Halfway through the override: half open.
  const double half_pa = p.relief_cracking_pressure_pa + 0.5 * p.relief_override_pa;
  EXPECT_NEAR(u.ReliefFlow(half_pa, half_pa),
              0.5 * p.relief_full_flow_m3_per_s * std::sqrt(half_pa / full_pa), 1e-4 * 6e-4);
}

TEST(SupplyUnit, PumpDeliversItsDisplacementLessLeakageAndNeverFlowsBack) {
  PumpSupplyParameters p;
  p.pump_leakage_m3_per_s_pa = 1e-11;
  const SupplyUnit u = UnitOf(p);
  const double q_th = p.theoretical_flow_m3_s();
  // The smooth max adds d^2 / (4 q) to q = Q_th - C_lp p, d = 1e-3 Q_th.
  const double q = q_th - 1e-4, d = 1e-3 * q_th;
  EXPECT_NEAR(u.PumpFlow(10e6), q + d * d / (4.0 * q), 1e-15);
  // Beyond the pressure where the leakage eats the whole displacement the check valve closes:
  // the smooth max tends to 0 from above.
  const double past_pa = 2.0 * q_th / 1e-11;
  EXPECT_GT(u.PumpFlow(past_pa), 0.0);
  EXPECT_LT(u.PumpFlow(past_pa), 1e-3 * q_th);
}

// dt/dp = -C(p) / Q: the time from p1 to p2 at a constant draw Q, by classical RK4 on p' = -Q /
// C(p) with a fine step, to be compared with 2c's closed form.
double DischargeTimeByIntegration(const SupplyUnit& u, double p1, double p2, double q) {
  const auto rate = [&](double p) { return -q / u.Capacitance(p); };
  double p = p1, t = 0.0;
  const double h = 1e-5;
  for (;;) {
    const double k1 = rate(p), k2 = rate(p + 0.5 * h * k1), k3 = rate(p + 0.5 * h * k2),
                 k4 = rate(p + h * k3);
    const double next = p + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    if (next <= p2) return t + h * (p - p2) / (p - next);  // linear within the last step
    p = next;
    t += h;
  }
}

class AccumulatorDischarge : public testing::TestWithParam<double> {};

TEST_P(AccumulatorDischarge, TakesTheClosedFormTimeAtAConstantDraw) {
  const double n = GetParam();
  PumpSupplyParameters p;
  p.accumulator_volume_m3 = 0.32e-3;
  p.accumulator_precharge_pa = 7e6;
  p.accumulator_polytropic_exponent = n;
  const SupplyUnit u = UnitOf(p);
  const double p1 = 10e6, p2 = 8e6, q = 2e-4;
  const double pa = SupplyUnit::kAtmosphericPa;
  const double p0a = 7e6 + pa, p1a = p1 + pa, p2a = p2 + pa;
  const double closed_s = (0.32e-3 * (std::pow(p0a / p2a, 1.0 / n) - std::pow(p0a / p1a, 1.0 / n)) +
                           (1e-4 / 1.4e9) * (p1 - p2)) /
                          q;
  EXPECT_NEAR(DischargeTimeByIntegration(u, p1, p2, q) / closed_s, 1.0, 1e-6);
  // The oil volume itself, the same law: V_L*(p1) - V_L*(p2).
  EXPECT_NEAR(u.AccumulatorOilVolume(p1) - u.AccumulatorOilVolume(p2),
              0.32e-3 * (std::pow(p0a / p2a, 1.0 / n) - std::pow(p0a / p1a, 1.0 / n)), 1e-15);
}

INSTANTIATE_TEST_SUITE_P(AdiabaticAndIsothermal, AccumulatorDischarge, testing::Values(1.4, 1.0));

TEST(SupplyUnit, AccumulatorOilVolumeIsBoundedWithoutAnEvent) {
  PumpSupplyParameters p;
  p.accumulator_volume_m3 = 1e-3;
  p.accumulator_precharge_pa = 5e6;
  p.accumulator_dead_volume_m3 = 1e-4;
  const SupplyUnit u = UnitOf(p);
  EXPECT_EQ(u.AccumulatorOilVolume(4e6), 0.0);  // below precharge: empty
  // Far above: the gas is at its dead volume, the oil at V_T - V_dead and no more.
  EXPECT_DOUBLE_EQ(u.AccumulatorOilVolume(1e12), 9e-4);
  EXPECT_DOUBLE_EQ(u.Capacitance(1e12), 1e-4 / 1.4e9);
}

TEST(SupplyUnit, StaticPressureIsTheRootOfTheNodesInflow) {
  const SupplyUnit u = UnitOf({});
  const double p = u.StaticPressure([](double) { return 0.0; });
  EXPECT_NEAR(u.NetInflow(p, p, 0.0), 0.0, 1e-12);
  // The default full flow is twice the pump's: the relief about half open.
  const PumpSupplyParameters& r = u.parameters();
  EXPECT_GT(p, r.relief_cracking_pressure_pa + 0.4 * r.relief_override_pa);
  EXPECT_LT(p, r.relief_cracking_pressure_pa + 0.6 * r.relief_override_pa);
}

TEST(SupplyUnit, StoredEnergyIsTheIntegralOfPressureTimesCapacitance) {
  const SupplyUnit u = UnitOf({});
  // No accumulator: V_s p^2 / (2 beta).
  EXPECT_NEAR(u.StoredEnergyChange(2e6, 9e6), 1e-4 * (81e12 - 4e12) / (2.0 * 1.4e9), 1e-9);
}

TEST(SupplyUnit, StoredEnergyWithAnAccumulatorIsTheGasWorkAndAStateFunction) {
  // p_0 = 7 MPa, V_T = 0.32 L, n = 1.4: on [8, 10] MPa the clamp is exact (V_L = V_L*), so the
  // gas takes int (p_a - p_atm) dV_L* = (V_T / n) p_0a^(1/n) [p_a^(1 - 1/n) / (1 - 1/n)
  // + n p_atm p_a^(-1/n)], beside the line's V_s (p_2^2 - p_1^2) / (2 beta).
  PumpSupplyParameters p;
  p.accumulator_volume_m3 = 0.32e-3;
  p.accumulator_precharge_pa = 7e6;
  p.accumulator_polytropic_exponent = 1.4;
  const SupplyUnit u = UnitOf(p);
  const double n = 1.4, atm = SupplyUnit::kAtmosphericPa, p0a = 7e6 + atm;
  const auto gas = [&](double pa) {
    return (0.32e-3 / n) * std::pow(p0a, 1.0 / n) *
           (std::pow(pa, 1.0 - 1.0 / n) / (1.0 - 1.0 / n) + n * atm * std::pow(pa, -1.0 / n));
  };
  const double closed_j =
      gas(10e6 + atm) - gas(8e6 + atm) + 1e-4 * (100e12 - 64e12) / (2.0 * 1.4e9);
  EXPECT_NEAR(u.StoredEnergyChange(8e6, 10e6), closed_j, 1e-12 * closed_j);
  // Across the precharge, where the clamp has its corners, the change is still a state
  // function's: the two legs add up to the whole.
  const double whole_j = u.StoredEnergyChange(0.0, 10e6);
  EXPECT_NEAR(u.StoredEnergyChange(0.0, 8e6) + u.StoredEnergyChange(8e6, 10e6), whole_j,
              1e-12 * whole_j);
  EXPECT_NEAR(u.StoredEnergyChange(5e6, 7.05e6) + u.StoredEnergyChange(7.05e6, 10e6),
              u.StoredEnergyChange(5e6, 10e6), 1e-12 * whole_j);
  EXPECT_DOUBLE_EQ(u.StoredEnergyChange(10e6, 0.0), -whole_j);
}

TEST(SupplyUnit, DescribesItsResolvedKeysAndWhereItStandsWithTheValveShut) {
  SupplyOptions o;
  o.kind = SupplyKind::kPump;
  o.pump.pump_speed_rad_s = 100.0;
  const DerivedSection s = DescribeSupply(o, kPlant);
  const auto row = [&](std::string_view key) {
    for (const DerivedRow& r : s.rows)
      if (r.key == key) return r;
    ADD_FAILURE() << key;
    return DerivedRow{};
  };
  EXPECT_EQ(row("pump_speed_rad_s").value, 100.0);
  EXPECT_EQ(row("pump_speed_rad_s").note.find("(default)"), std::string::npos);
  EXPECT_EQ(row("relief_cracking_pressure_pa").value, 10e6);  // the plant's P_s
  EXPECT_NE(row("relief_cracking_pressure_pa").note.find("(default)"), std::string::npos);
  const double p = row("supply_pressure_valve_shut_pa").value;
  const SupplyUnit u(Resolved(o.pump, kPlant), kPlant);
  EXPECT_NEAR(u.PumpFlow(p), u.ReliefFlow(p, p), 1e-15);
}

TEST(SupplyUnit, RefusesInconsistentKeysByName) {
  const auto message = [](PumpSupplyParameters p) {
    try {
      Validate(p, kPlant);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  PumpSupplyParameters below_tank;
  below_tank.relief_cracking_pressure_pa = -1e5;
  EXPECT_NE(message(below_tank)
                .find("relief_cracking_pressure_pa = -100000 must lie above the "
                      "tank pressure"),
            std::string::npos);
  PumpSupplyParameters precharge;
  precharge.accumulator_volume_m3 = 1e-3;
  precharge.accumulator_precharge_pa = 12e6;
  EXPECT_NE(message(precharge).find("accumulator_precharge_pa = 1.2e+07 must lie below the "
                                    "relief's cracking pressure"),
            std::string::npos);
  PumpSupplyParameters dead;
  dead.accumulator_volume_m3 = 1e-3;
  dead.accumulator_dead_volume_m3 = 2e-3;
  EXPECT_NE(message(dead).find("accumulator_dead_volume_m3 = 0.002 must lie below "
                               "accumulator_volume_m3"),
            std::string::npos);
  PumpSupplyParameters negative;
  negative.supply_volume_m3 = -1.0;
  EXPECT_NE(message(negative).find("supply_volume_m3"), std::string::npos);
}

}  // namespace
}  // namespace hydroservo
