#pragma once
// The energy balance's terms at one instant (DESIGN.md section 2c, "the energy balance over a
// run"). A plant gives them from the same flows and forces its right-hand side uses, so that at
// every state they sum to the rate of the energies it stores, exactly:
//
//   supply = relief + throttling + leakage + compression + d(hydraulic)/dt
//            + friction + external + end_stop + d(kinetic + spring)/dt
//   piston = friction + external + end_stop + d(kinetic + spring)/dt
//
// The run integrates the powers over every accepted step (simulation/energy_balance.h) and
// evaluates the stored energies, state functions, at its two ends.

#include <array>

namespace hydroservo {

/// The power terms (W), by slot. Pressures are taken above the tank pressure P_t.
enum PowerTerm {
  kSupplyPower = 0,  ///< the pump's (p_s - P_t) Q_pump; a constant supply's (P_s - P_t) Q_P
  kReliefPower,      ///< (p_s - P_t) Q_rv: the relief valve's loss
  kThrottlingPower,  ///< every metering edge's flow times its pressure drop
  /// Every leakage flow times its pressure above tank: the cylinder's internal and external
  /// leakage and the supply's. The pump's own leakage is not a term: its work is on the flow it
  /// delivers, Q_pump, which is net of that leakage.
  kLeakagePower,
  /// The chambers' oil compression, sum (P_i - P_t) q_i with q_i a chamber's net inflow: where the
  /// chamber's volume moves, the stored energy of beta's linear law, int V P / beta dP, depends on
  /// the path, so it is integrated (it includes the oil a cavitating chamber turns to vapour).
  kCompressionPower,
  kPistonPower,    ///< piston force times velocity: the work on the load
  kFrictionPower,  ///< F_f v
  kExternalPower,  ///< F_ext v: the work on the external forces (a workpiece, a weight)
  kEndStopPower,   ///< -F_stop v: the work on the piston's end stops
  kPowerTermCount,
};
using PowerTerms = std::array<double, kPowerTermCount>;

/// The energies a plant holds at a state (J), state functions of it.
struct StoredEnergies {
  double kinetic_j = 0.0;  ///< m v^2 / 2
  double spring_j = 0.0;   ///< k x^2 / 2, the load's spring
  /// Where a state function: the load-pressure plant's oil compression V_t P_L^2 / (8 beta_e); a
  /// supply unit's oil and gas, int from P_t to p_s of (p - P_t) C(p) dp; and the tank pressure's
  /// share of the two-chamber piston's work, -P_t (A1 - A2) x.
  double hydraulic_j = 0.0;
};

}  // namespace hydroservo
