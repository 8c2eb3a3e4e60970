#pragma once
// The scenario's `[supply]` (DESIGN.md section 2c): an ideal constant pressure (the default, the
// plant's supply_pressure_pa) or a pump (fixed-displacement or pressure-compensated) with a relief
// valve, a supply volume and an optional gas-charged accumulator, whose pressure at the valve's P
// port is then a state.

#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "model/parameters.h"

namespace hydroservo {

enum class SupplyKind {
  kConstant,  ///< p_s = the plant's supply_pressure_pa, no state
  kPump,      ///< fixed-displacement pump, relief valve, supply volume, optional accumulator
  /// the same with the displacement cut by a pressure compensator (Simscape Fluids'
  /// Pressure-Compensated Pump): "compensated" alone would leave load sensing open
  kPressureCompensated,
};

/// "constant" | "pump" | "pressure_compensated".
std::string_view ToString(SupplyKind kind);
/// The kinds allowed, each with what it models.
std::string SupplyKindList();

/// A key left unset: its default follows from the plant or from another key (see each).
inline constexpr double kFromPlant = std::numeric_limits<double>::quiet_NaN();

/// The pressure compensator of kind = "pressure_compensated", SI: the displacement fraction
/// eps*(p_s) = 1 - K((p_s - p_set) / dp_c), full at p_set, zero at p_set + dp_c, followed with a
/// first-order lag tau_c (0: at once). NaN (kFromPlant) as below.
struct CompensatorParameters {
  double compensator_pressure_pa = kFromPlant;  ///< p_set (gauge): the plant's P_s
  double compensator_range_pa = kFromPlant;     ///< dp_c: 5 % of p_set - P_t
  double compensator_time_constant_s = 0.0;     ///< tau_c, 0: the displacement follows p_s at once

  bool has_lag() const { return compensator_time_constant_s > 0.0; }
};

using CompensatorParameterInfo = BasicParameterInfo<CompensatorParameters>;

/// The `[supply]` keys of kind = "pressure_compensated" beyond the pump's, in the writer's order.
std::span<const CompensatorParameterInfo> CompensatorParameterTable();

/// The pump kinds' parameters, SI. NaN (kFromPlant) marks a default that depends on the plant or
/// on another key, resolved by Resolved(); the writer writes only what is set.
struct PumpSupplyParameters {
  double pump_displacement_m3_per_rev = 1.2e-5;     ///< D
  double pump_speed_rad_s = 157.08;                 ///< n, 1500 rpm: 18 L/min with D
  double pump_leakage_m3_per_s_pa = 1e-12;          ///< C_lp
  double relief_cracking_pressure_pa = kFromPlant;  ///< p_crack (gauge): the plant's P_s
  double relief_override_pa = kFromPlant;           ///< dp_ov: 10 % of p_crack
  double relief_full_flow_m3_per_s = kFromPlant;    ///< Q_rv,full: twice D n / (2 pi)
  double relief_time_constant_s = 0.0;              ///< tau_rv, 0: no lag
  double supply_volume_m3 = 1e-4;                   ///< V_s: pump outlet, hose and block
  double supply_bulk_modulus_pa = kFromPlant;       ///< beta_s: the plant's bulk modulus
  double supply_leakage_m3_per_s_pa = 0.0;          ///< C_es, to tank
  double accumulator_volume_m3 = 0.0;               ///< V_T, 0: no accumulator
  double accumulator_precharge_pa = kFromPlant;     ///< p_0 (gauge): 70 % of p_crack
  double accumulator_dead_volume_m3 = kFromPlant;   ///< V_dead: 0.5 % of V_T
  double accumulator_polytropic_exponent = 1.4;     ///< n: 1.4 adiabatic, 1.0 isothermal
  /// Set for kind = "pressure_compensated" only; D is then the full displacement.
  std::optional<CompensatorParameters> compensator;

  /// Theoretical pump flow D n / (2 pi), m^3/s.
  double theoretical_flow_m3_s() const {
    return pump_displacement_m3_per_rev * pump_speed_rad_s / (2.0 * M_PI);
  }
  bool has_accumulator() const { return accumulator_volume_m3 > 0.0; }
  bool has_relief_lag() const { return relief_time_constant_s > 0.0; }
  bool has_compensator_lag() const { return compensator && compensator->has_lag(); }
};

using SupplyParameterInfo = BasicParameterInfo<PumpSupplyParameters>;

/// Every `[supply]` key the pump kinds share, but `kind`, in the order the writer writes them.
std::span<const SupplyParameterInfo> SupplyParameterTable();

struct SupplyOptions {
  SupplyKind kind = SupplyKind::kConstant;
  PumpSupplyParameters pump;  ///< read and used by the pump kinds only, its compensator set
                              ///< exactly for kind = "pressure_compensated"
};

/// What the supply's defaults and laws take from the plant.
struct SupplyPlantContext {
  double supply_pressure_pa;      ///< the plant's P_s: the relief's or compensator's default
  double bulk_modulus_pa;         ///< the default supply_bulk_modulus_pa
  double tank_pressure_pa;        ///< P_t
  double transition_pressure_pa;  ///< p_cr of the relief's regularized root
};

/// p with every kFromPlant default filled in from the plant and the other keys.
PumpSupplyParameters Resolved(const PumpSupplyParameters& p, const SupplyPlantContext& plant);

/// A rule between `[supply]` keys broken: keys() the key the message is about first, then the keys
/// its value follows from, so that a reader points at the first of them the file has.
class SupplyKeyError : public std::invalid_argument {
 public:
  SupplyKeyError(std::vector<std::string_view> keys, const std::string& message)
      : std::invalid_argument(message), keys_(std::move(keys)) {}
  std::span<const std::string_view> keys() const { return keys_; }

 private:
  std::vector<std::string_view> keys_;
};

/// Checks each set key's rule, then, on the resolved values, the rules between keys: a cracking
/// pressure above tank, a precharge below the cracking pressure, a dead volume below the
/// accumulator's volume, a full flow at least the pump's displacement flow; with a compensator, a
/// set pressure above tank whose range ends at or below the relief's cracking pressure (beyond it
/// the relief would spill what the compensator should cut, and be no safety).
/// @throws std::invalid_argument naming the key, its value and the rule (a SupplyKeyError for a
///         rule between keys).
void Validate(const PumpSupplyParameters& p, const SupplyPlantContext& plant);

/// A warning when the pump's leakage where it starts to regulate (the relief's cracking pressure,
/// or the compensator's set pressure) takes its whole displacement flow:
/// the supply then stands at its leakage balance, below the relief (a small pump beside the
/// default leakage), which a run should say. nullopt otherwise.
std::optional<std::string> LeakageLimitsSupply(const PumpSupplyParameters& p,
                                               const SupplyPlantContext& plant);

}  // namespace hydroservo
