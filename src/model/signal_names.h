#pragma once
// The signals' names as signals.csv's columns, the [initial] keys and Python spell them, in one
// place: code that reads a signal by name cannot misspell it. The tests keep the literals, as an
// independent check of the spelling users see.

namespace hydroservo::signal_name {

inline constexpr char kTimeS[] = "t_s";
inline constexpr char kReferenceM[] = "reference_m";
inline constexpr char kCommandV[] = "command_v";

// The plants' states.
inline constexpr char kPositionM[] = "position_m";
inline constexpr char kVelocityMS[] = "velocity_m_s";
inline constexpr char kLoadPressurePa[] = "load_pressure_pa";
inline constexpr char kCapPressurePa[] = "cap_pressure_pa";
inline constexpr char kRodPressurePa[] = "rod_pressure_pa";
inline constexpr char kSpoolPositionM[] = "spool_position_m";
inline constexpr char kSpoolVelocityMS[] = "spool_velocity_m_s";
inline constexpr char kSupplyPressurePa[] = "supply_pressure_pa";
inline constexpr char kReliefControlPressurePa[] = "relief_control_pressure_pa";
inline constexpr char kPumpDisplacementFraction[] = "pump_displacement_fraction";

// The plants' outputs.
inline constexpr char kLoadFlowM3S[] = "load_flow_m3_s";
inline constexpr char kPistonForceN[] = "piston_force_n";
inline constexpr char kExternalForceN[] = "external_force_n";
inline constexpr char kFrictionForceN[] = "friction_force_n";
inline constexpr char kEndStopForceN[] = "end_stop_force_n";
inline constexpr char kPumpFlowM3S[] = "pump_flow_m3_s";
inline constexpr char kReliefFlowM3S[] = "relief_flow_m3_s";
inline constexpr char kValveSupplyFlowM3S[] = "valve_supply_flow_m3_s";
inline constexpr char kAccumulatorOilVolumeM3[] = "accumulator_oil_volume_m3";

}  // namespace hydroservo::signal_name
