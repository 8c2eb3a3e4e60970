#include "simulation/energy_balance.h"

#include <algorithm>

namespace hydroservo {

EnergyBalance MakeEnergyBalance(const PowerTerms& work_j, const StoredEnergies& start,
                                const StoredEnergies& end) {
  EnergyBalance b;
  b.pump_work_j = work_j[kSupplyPower];
  b.relief_loss_j = work_j[kReliefPower];
  b.valve_throttling_loss_j = work_j[kThrottlingPower];
  b.leakage_loss_j = work_j[kLeakagePower];
  b.stored_energy_change_j = work_j[kCompressionPower] + (end.hydraulic_j - start.hydraulic_j);
  b.load_work_j = work_j[kPistonPower];
  b.friction_loss_j = work_j[kFrictionPower];
  b.external_work_j = work_j[kExternalPower];
  b.end_stop_work_j = work_j[kEndStopPower];
  b.kinetic_energy_change_j = end.kinetic_j - start.kinetic_j;
  b.spring_energy_change_j = end.spring_j - start.spring_j;
  b.balance_residual_j =
      b.pump_work_j - (b.relief_loss_j + b.valve_throttling_loss_j + b.leakage_loss_j +
                       b.stored_energy_change_j + b.friction_loss_j + b.external_work_j +
                       b.end_stop_work_j + b.kinetic_energy_change_j + b.spring_energy_change_j);
  // The energy the run put in: the pump's work, and stored energy it released (an accumulator
  // discharged, chambers pressurized at the start); so the share stays within [0, 1].
  const double delivered_j = b.pump_work_j + std::max(0.0, -b.stored_energy_change_j);
  if (delivered_j > 0.0) b.efficiency = b.load_work_j / delivered_j;
  return b;
}

}  // namespace hydroservo
