#pragma once
// A run's energy balance (DESIGN.md section 2c): the work integrals the integrator accumulated
// (simulation/plant_integrator.h) and the stored energies' change between the run's two ends.

#include <optional>

#include "model/power_terms.h"

namespace hydroservo {

/// Joules over the run. The balance, its terms each >= 0 but the changes and the end stops':
///
///   pump_work = relief_loss + valve_throttling_loss + leakage_loss + stored_energy_change
///               + friction_loss + external_work + end_stop_work + kinetic_energy_change
///               + spring_energy_change + balance_residual
///
/// and the work on the load, load_work, is the sum of the last five terms. The residual is what
/// the integration leaves: the power terms sum to the stored energies' rate exactly at every
/// state, and their integrals meet the stored energies, evaluated at the ends, to the solver's
/// and the quadrature's error.
struct EnergyBalance {
  /// The pump's hydraulic work int (p_s - P_t) Q_pump dt; with `[supply] kind = "constant"` the
  /// ideal supply's, int (P_s - P_t) Q_P dt.
  double pump_work_j = 0.0;
  double relief_loss_j = 0.0;            ///< int (p_s - P_t) Q_rv dt
  double valve_throttling_loss_j = 0.0;  ///< every metering edge's flow times its drop
  double leakage_loss_j = 0.0;  ///< cylinder internal and external, supply (PowerTerm's note)
  /// The oil's compression in the chambers (integrated where the volume moves) and the supply
  /// volume, the accumulator's gas, and the tank pressure's share (StoredEnergies::hydraulic_j).
  double stored_energy_change_j = 0.0;
  double load_work_j = 0.0;  ///< int piston force x velocity dt
  double friction_loss_j = 0.0;
  double external_work_j = 0.0;  ///< on the external forces: the workpiece, a weight lifted
  double end_stop_work_j = 0.0;  ///< on the end stops (the elastic part comes back)
  double kinetic_energy_change_j = 0.0;
  double spring_energy_change_j = 0.0;
  double balance_residual_j = 0.0;
  /// load_work / (pump_work + stored energy released): the share of the energy put in that the
  /// piston delivered as mechanical work, at most 1 (the pump's work alone would be exceeded by a
  /// discharging accumulator's); none when nothing was put in. Over a press cycle that ends where
  /// it began the kinetic and spring terms cancel and the piston's work is what the workpiece, the
  /// external forces, friction and the end stops took.
  std::optional<double> efficiency;
};

/// The balance from the integrated power terms and the stored energies at the run's two ends.
EnergyBalance MakeEnergyBalance(const PowerTerms& work_j, const StoredEnergies& start,
                                const StoredEnergies& end);

}  // namespace hydroservo
