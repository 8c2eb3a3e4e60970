#include "model/two_chamber_plant.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "model/autodiff_jacobian.h"
#include "model/plant_jacobian.h"
#include "model/plausible_values.h"
#include "model/signal_names.h"

namespace hydroservo {
namespace {

constexpr std::array<OutputInfo, 9> kOutputs{{
    {signal_name::kPistonForceN, "N"},
    {signal_name::kExternalForceN, "N"},
    {signal_name::kLoadPressurePa, "Pa"},
    {"q_pa_m3_s", "m^3/s"},
    {"q_at_m3_s", "m^3/s"},
    {"q_pb_m3_s", "m^3/s"},
    {"q_bt_m3_s", "m^3/s"},
    {signal_name::kFrictionForceN, "N"},
    {signal_name::kEndStopForceN, "N"},
}};

// The relative noise level of each state's default absolute tolerance (CVODE's advice, as
// solver_options.h chose the paper plant's).
constexpr double kToleranceShare = 1e-6;

SpoolDynamics SpoolOf(const TwoChamberParameters& p) {
  return {p.max_spool_position_m, p.valve_natural_frequency_rad_s, p.valve_damping_ratio,
          p.max_command_v};
}

const TwoChamberParameters& Validated(const TwoChamberParameters& p, const ExternalForces& f) {
  Validate(p);
  Validate(f, p.half_stroke_m);
  return p;
}

}  // namespace

TwoChamberPlant::TwoChamberPlant(const TwoChamberParameters& parameters,
                                 ExternalForces external_force)
    : p_(Validated(parameters, external_force)),
      force_(std::move(external_force)),
      spool_(SpoolOf(p_), kSpoolPosition),
      friction_{p_.coulomb_friction_n, p_.viscous_friction_n_s_per_m, p_.stribeck_excess_friction_n,
                p_.stribeck_velocity_m_s, p_.friction_velocity_scale_m_s},
      seal_direction_{1.0, 0.0, 0.0, 1.0, p_.friction_velocity_scale_m_s},
      end_stop_{p_.half_stroke_m, p_.end_stop_stiffness_n_per_m, p_.end_stop_damping_n_s_per_m2},
      orifice_gain_(p_.discharge_coefficient * p_.area_gradient_m *
                    std::sqrt(2.0 / p_.density_kg_m3)),
      p_cr2_(p_.transition_pressure_pa * p_.transition_pressure_pa),
      inv_mass_(1.0 / p_.mass_kg),
      cap_volume_mid_m3_(p_.cap_dead_volume_m3 + p_.cap_area_m2 * p_.half_stroke_m),
      rod_volume_mid_m3_(p_.rod_dead_volume_m3 + p_.rod_side_area_m2 * p_.half_stroke_m),
      fade_top_pa_(p_.cavitation_pressure_pa + kCavitationBandPa) {
  // Scales: half stroke; the speed the fully open edge P-A gives the cap side, Q_max / A1 (the
  // paper plant's no-load speed); P_s; x_v,max; w_e x_v,max.
  const double speed_m_s =
      orifice_gain_ * p_.max_spool_position_m * std::sqrt(p_.supply_pressure_pa) / p_.cap_area_m2;
  states_ = {{
      {signal_name::kPositionM, "m", kToleranceShare * p_.half_stroke_m},
      {signal_name::kVelocityMS, "m/s", kToleranceShare * speed_m_s},
      {signal_name::kCapPressurePa, "Pa", kToleranceShare * p_.supply_pressure_pa},
      {signal_name::kRodPressurePa, "Pa", kToleranceShare * p_.supply_pressure_pa},
      {signal_name::kSpoolPositionM, "m", kToleranceShare * p_.max_spool_position_m},
      {signal_name::kSpoolVelocityMS, "m/s",
       kToleranceShare * p_.valve_natural_frequency_rad_s * p_.max_spool_position_m},
  }};
}

std::span<const OutputInfo> TwoChamberPlant::outputs() const { return kOutputs; }

template <class T>
T TwoChamberPlant::Friction(const T& velocity_m_s, const T& cap_pa, const T& rod_pa) const {
  T friction_n = FrictionForce(friction_, velocity_m_s);
  if (p_.seal_friction_n_per_pa > 0.0) {
    T loaded_pa = T(0.0);
    if (cap_pa > 0.0) loaded_pa += cap_pa;
    if (rod_pa > 0.0) loaded_pa += rod_pa;
    friction_n +=
        p_.seal_friction_n_per_pa * loaded_pa * FrictionForce(seal_direction_, velocity_m_s);
  }
  return friction_n;
}

template <class T>
T TwoChamberPlant::RhsAtSupply(double t_s, const T* x, const T& command_v, PlantMode mode,
                               const T& supply_pa, T* dxdt) const {
  const T& position_m = x[kPosition];
  const T& velocity_m_s = x[kVelocity];
  const T& cap_pa = x[kCapPressure];
  const T& rod_pa = x[kRodPressure];

  const EdgeFlows<T> q = Flows(spool_.Opening(x[kSpoolPosition], mode), cap_pa, rod_pa, supply_pa);
  const T internal_m3_s = p_.internal_leakage_m3_per_s_pa * (cap_pa - rod_pa);
  const T cap_in_m3_s = q.pa - q.at - p_.cap_area_m2 * velocity_m_s - internal_m3_s -
                        p_.external_leakage_m3_per_s_pa * cap_pa;
  const T rod_in_m3_s = q.pb - q.bt + p_.rod_side_area_m2 * velocity_m_s + internal_m3_s -
                        p_.external_leakage_m3_per_s_pa * rod_pa;
  const T cap_volume_m3 = cap_volume_mid_m3_ + p_.cap_area_m2 * position_m;
  const T rod_volume_m3 = rod_volume_mid_m3_ - p_.rod_side_area_m2 * position_m;

  const T force_n = p_.cap_area_m2 * cap_pa - p_.rod_side_area_m2 * rod_pa -
                    Friction(velocity_m_s, cap_pa, rod_pa) -
                    p_.spring_stiffness_n_per_m * position_m -
                    force_.Force(t_s, position_m, velocity_m_s) +
                    EndStopForce(end_stop_, position_m, velocity_m_s);

  dxdt[kPosition] = velocity_m_s;
  dxdt[kVelocity] = force_n * inv_mass_;
  // beta_e / V1 = beta_e V2 / (V1 V2): one division for both chambers.
  const T stiffness_pa_per_m6 = p_.bulk_modulus_pa / (cap_volume_m3 * rod_volume_m3);
  dxdt[kCapPressure] = stiffness_pa_per_m6 * rod_volume_m3 * cap_in_m3_s;
  FadeForCavitation(cap_pa, cap_in_m3_s, dxdt[kCapPressure]);
  dxdt[kRodPressure] = stiffness_pa_per_m6 * cap_volume_m3 * rod_in_m3_s;
  FadeForCavitation(rod_pa, rod_in_m3_s, dxdt[kRodPressure]);
  spool_.Derivatives(x, command_v, mode, dxdt);
  return q.pa + q.pb;
}

template double TwoChamberPlant::RhsAtSupply<double>(double, const double*, const double&,
                                                     PlantMode, const double&, double*) const;
template AutoDiff<TwoChamberPlant::kStateCount + 1> TwoChamberPlant::RhsAtSupply(
    double, const AutoDiff<kStateCount + 1>*, const AutoDiff<kStateCount + 1>&, PlantMode,
    const AutoDiff<kStateCount + 1>&, AutoDiff<kStateCount + 1>*) const;
template AutoDiff<TwoChamberPlant::kStateCount + 2> TwoChamberPlant::RhsAtSupply(
    double, const AutoDiff<kStateCount + 2>*, const AutoDiff<kStateCount + 2>&, PlantMode,
    const AutoDiff<kStateCount + 2>&, AutoDiff<kStateCount + 2>*) const;
template AutoDiff<TwoChamberPlant::kStateCount + 3> TwoChamberPlant::RhsAtSupply(
    double, const AutoDiff<kStateCount + 3>*, const AutoDiff<kStateCount + 3>&, PlantMode,
    const AutoDiff<kStateCount + 3>&, AutoDiff<kStateCount + 3>*) const;

void TwoChamberPlant::Derivatives(double t_s, const StateVector& x, double command_v,
                                  PlantMode mode, StateVector& dxdt) const {
  RhsAtSupply<double>(t_s, x.data(), command_v, mode, p_.supply_pressure_pa, dxdt.data());
}

double TwoChamberPlant::Output(int output, double t_s, const StateVector& x, PlantMode mode) const {
  return OutputAtSupply(output, t_s, x, mode, p_.supply_pressure_pa);
}

double TwoChamberPlant::OutputAtSupply(int output, double t_s, const StateVector& x, PlantMode mode,
                                       double supply_pa) const {
  const double cap_pa = x[kCapPressure];
  const double rod_pa = x[kRodPressure];
  switch (output) {
    case kPistonForce:
      return p_.cap_area_m2 * cap_pa - p_.rod_side_area_m2 * rod_pa;
    case kExternalForceOutput:
      return force_.Force(t_s, x[kPosition], x[kVelocity]);
    case kLoadPressure:
      return cap_pa - rod_pa;
    case kFrictionForce:
      return Friction(x[kVelocity], cap_pa, rod_pa);
    case kEndStopForce:
      return EndStopForce(end_stop_, x[kPosition], x[kVelocity]);
    default:
      break;
  }
  const EdgeFlows<double> q =
      Flows(spool_.Opening(x[kSpoolPosition], mode), cap_pa, rod_pa, supply_pa);
  const double flows[] = {q.pa, q.at, q.pb, q.bt};
  return flows[output - kFlowPA];
}

PowerTerms TwoChamberPlant::PowersAtSupply(double t_s, const StateVector& x, PlantMode mode,
                                           double supply_pa) const {
  const double position_m = x[kPosition], velocity_m_s = x[kVelocity];
  const double cap_pa = x[kCapPressure], rod_pa = x[kRodPressure], tank_pa = p_.tank_pressure_pa;
  const EdgeFlows<double> q =
      Flows(spool_.Opening(x[kSpoolPosition], mode), cap_pa, rod_pa, supply_pa);
  // The chambers' balances of RhsAtSupply, term by term.
  const double internal_m3_s = p_.internal_leakage_m3_per_s_pa * (cap_pa - rod_pa);
  const double ce = p_.external_leakage_m3_per_s_pa;
  const double cap_in_m3_s =
      q.pa - q.at - p_.cap_area_m2 * velocity_m_s - internal_m3_s - ce * cap_pa;
  const double rod_in_m3_s =
      q.pb - q.bt + p_.rod_side_area_m2 * velocity_m_s + internal_m3_s - ce * rod_pa;
  PowerTerms w{};
  w[kSupplyPower] = (supply_pa - tank_pa) * (q.pa + q.pb);
  w[kThrottlingPower] = q.pa * (supply_pa - cap_pa) + q.at * (cap_pa - tank_pa) +
                        q.pb * (supply_pa - rod_pa) + q.bt * (rod_pa - tank_pa);
  w[kLeakagePower] = internal_m3_s * (cap_pa - rod_pa) +
                     ce * (cap_pa * (cap_pa - tank_pa) + rod_pa * (rod_pa - tank_pa));
  w[kCompressionPower] = (cap_pa - tank_pa) * cap_in_m3_s + (rod_pa - tank_pa) * rod_in_m3_s;
  w[kPistonPower] = (p_.cap_area_m2 * cap_pa - p_.rod_side_area_m2 * rod_pa) * velocity_m_s;
  w[kFrictionPower] = Friction(velocity_m_s, cap_pa, rod_pa) * velocity_m_s;
  w[kExternalPower] = force_.Force(t_s, position_m, velocity_m_s) * velocity_m_s;
  w[kEndStopPower] = -EndStopForce(end_stop_, position_m, velocity_m_s) * velocity_m_s;
  return w;
}

StoredEnergies TwoChamberPlant::Stored(const StateVector& x) const {
  const double v = x[kVelocity], position_m = x[kPosition];
  // Taken above tank, the chambers' pressures push the piston with (A1 - A2) P_t less than the
  // piston force: that share's work is this state function's change.
  return {0.5 * p_.mass_kg * v * v, 0.5 * p_.spring_stiffness_n_per_m * position_m * position_m,
          -p_.tank_pressure_pa * (p_.cap_area_m2 - p_.rod_side_area_m2) * position_m};
}

void TwoChamberPlant::ValidateInitialState(const StateVector& x) const {
  if (std::abs(x[kPosition]) > p_.half_stroke_m)
    throw std::invalid_argument(
        fmt::format("initial position_m = {0:g} lies outside the stroke [-{1:g}, {1:g}] m",
                    x[kPosition], p_.half_stroke_m));
  if (std::abs(x[kSpoolPosition]) > p_.max_spool_position_m)
    throw std::invalid_argument(fmt::format(
        "initial spool_position_m = {0:g} lies outside the spool's stops [-{1:g}, {1:g}] "
        "m (plant max_spool_position_m)",
        x[kSpoolPosition], p_.max_spool_position_m));
  const std::pair<int, const char*> chambers[] = {{kCapPressure, signal_name::kCapPressurePa},
                                                  {kRodPressure, signal_name::kRodPressurePa}};
  // A supply typed in bar makes every sound initial pressure look out of range: say which.
  const std::optional<std::string> slip =
      ImplausibleValue("supply_pressure_pa", p_.supply_pressure_pa, "Pa");
  for (const auto& [slot, name] : chambers)
    if (!(x[slot] >= p_.cavitation_pressure_pa && x[slot] <= p_.supply_pressure_pa))
      throw std::invalid_argument(fmt::format(
          "initial {} = {:g} lies outside [cavitation_pressure_pa, supply_pressure_pa] = "
          "[{:g}, {:g}] Pa{}",
          name, x[slot], p_.cavitation_pressure_pa, p_.supply_pressure_pa,
          slip ? "; and " + *slip : std::string()));
}

void TwoChamberPlant::ShiftDerivativeForCommand(StateVector& dxdt, double old_v, double new_v,
                                                PlantMode mode) const {
  // The command enters the spool's acceleration alone, affinely.
  spool_.ShiftDerivativeForCommand(dxdt, old_v, new_v, mode);
}

std::span<const WitnessInfo> TwoChamberPlant::witnesses(PlantMode mode) const {
  return spool_.witnesses(mode);
}

double TwoChamberPlant::WitnessValue(int, const StateVector& x, double command_v,
                                     PlantMode mode) const {
  return spool_.WitnessValue(x, command_v, mode);
}

double TwoChamberPlant::WitnessRate(int, const StateVector& x, PlantMode mode) const {
  return spool_.WitnessRate(x, mode);
}

PlantMode TwoChamberPlant::Reset(int, StateVector& x, PlantMode mode) const {
  return spool_.Reset(x, mode);
}

PlantMode TwoChamberPlant::InitialMode(StateVector& x) const { return spool_.InitialMode(x); }

void TwoChamberPlant::RemoveFrictionSmoothing(PlantJacobian& j, const StateVector& x) const {
  // The seals' pressure-loaded Coulomb level is smoothed by the same tanh.
  const double loaded_pa = std::max(x[kCapPressure], 0.0) + std::max(x[kRodPressure], 0.0);
  const double slope =
      SmoothingSlope(friction_, x[kVelocity]) +
      p_.seal_friction_n_per_pa * loaded_pa * SmoothingSlope(seal_direction_, x[kVelocity]);
  j.a(kVelocity, kVelocity) += slope * inv_mass_;
}

PlantJacobian TwoChamberPlant::Linearize(double t_s, const StateVector& x, double command_v) const {
  using Scalar = AutoDiff<kStateCount>;
  return JacobianByAutoDiff<kStateCount>(
      x, command_v, [&](const Scalar* xa, const Scalar& u, Scalar* dxdt) {
        RhsAtSupply<Scalar>(t_s, xa, u, kSpoolFree, Scalar(p_.supply_pressure_pa), dxdt);
      });
}

std::optional<StateProblem> TwoChamberPlant::CheckState(const StateVector& x) const {
  const double low_pa = p_.cavitation_pressure_pa - 0.05 * p_.supply_pressure_pa;
  const double high_pa = 2.0 * p_.supply_pressure_pa;
  const std::array<std::pair<int, std::string_view>, 2> chambers{
      {{kCapPressure, signal_name::kCapPressurePa}, {kRodPressure, signal_name::kRodPressurePa}}};
  for (const auto& [slot, name] : chambers) {
    const double pa = x[slot];
    if (pa < low_pa) {
      return StateProblem{
          fmt::format("{} = {:g} Pa is below the cavitation floor {:g} Pa by more than 5 % of P_s",
                      name, pa, p_.cavitation_pressure_pa),
          "the floor holds in the model, so the solver overshot it: tighten the pressure "
          "tolerance, or check a dead volume that is tiny for the piston's speed"};
    }
    if (pa > high_pa) {
      return StateProblem{
          fmt::format("{} = {:g} Pa exceeds twice the supply pressure {:g} Pa", name, pa,
                      p_.supply_pressure_pa),
          "the piston is driven into a closed chamber: an external force or workpiece beyond "
          "the stall force, a dead volume too small, or a load moving too fast for the valve"};
    }
  }
  const double cap_m3 = cap_volume_mid_m3_ + p_.cap_area_m2 * x[kPosition];
  const double rod_m3 = rod_volume_mid_m3_ - p_.rod_side_area_m2 * x[kPosition];
  if (cap_m3 < 0.5 * p_.cap_dead_volume_m3 || rod_m3 < 0.5 * p_.rod_dead_volume_m3) {
    return StateProblem{
        fmt::format("position_m = {:g} m leaves a chamber below half its dead volume (stroke "
                    "+-{:g} m)",
                    x[kPosition], p_.half_stroke_m),
        "the piston went far through its end stop: raise end_stop_stiffness_n_per_m or lower "
        "the force that drives it there"};
  }
  return std::nullopt;
}

}  // namespace hydroservo
