#include "model/load_pressure_plant.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "model/autodiff_jacobian.h"
#include "model/plant_jacobian.h"
#include "model/signal_names.h"

namespace hydroservo {
namespace {

// Tolerances are 1e-6 of the paper plant's scales: half stroke, no-load speed, P_s, x_v,max and
// w_e x_v,max.
constexpr StateInfo kStates[] = {
    {signal_name::kPositionM, "m", 1e-7},           {signal_name::kVelocityMS, "m/s", 1e-7},
    {signal_name::kLoadPressurePa, "Pa", 5.0},      {signal_name::kSpoolPositionM, "m", 2.4e-10},
    {signal_name::kSpoolVelocityMS, "m/s", 2.4e-8},
};
constexpr OutputInfo kOutputs[] = {{signal_name::kLoadFlowM3S, "m^3/s"}};

SpoolDynamics Spool(const PlantParameters& p) {
  return {p.max_spool_position_m, p.valve_natural_frequency_rad_s, p.valve_damping_ratio,
          p.max_command_v};
}

}  // namespace

LoadPressurePlant::LoadPressurePlant(const PlantParameters& parameters)
    : p_((Validate(parameters), parameters)),
      spool_(Spool(p_), kSpool),
      friction_{p_.coulomb_friction_n, p_.viscous_friction_n_s_per_m, p_.stribeck_excess_friction_n,
                p_.stribeck_velocity_m_s, p_.friction_velocity_scale_m_s},
      stops_{p_.half_stroke_m, p_.end_stop_stiffness_n_per_m, p_.end_stop_damping_n_s_per_m2},
      c0_(p_.discharge_coefficient * p_.area_gradient_m / std::sqrt(p_.density_kg_m3)),
      pressure_gain_(4.0 * p_.bulk_modulus_pa / p_.total_volume_m3),
      inv_mass_(1.0 / p_.mass_kg),
      p_cr2_(p_.transition_pressure_pa * p_.transition_pressure_pa) {}

std::span<const StateInfo> LoadPressurePlant::states() const { return kStates; }
std::span<const OutputInfo> LoadPressurePlant::outputs() const { return kOutputs; }

void LoadPressurePlant::Derivatives(double /*t_s*/, const StateVector& x, double command_v,
                                    PlantMode mode, StateVector& dxdt) const {
  Rhs(x.data(), command_v, mode, dxdt.data());
}

double LoadPressurePlant::Output(int output, double t_s, const StateVector& x,
                                 PlantMode mode) const {
  return OutputAtSupply(output, t_s, x, mode, p_.supply_pressure_pa);
}

double LoadPressurePlant::OutputAtSupply(int /*output*/, double /*t_s*/, const StateVector& x,
                                         PlantMode mode, double supply_pa) const {
  return LoadFlow(spool_.Opening(x[kSpool], mode), x[kLoadPressure], supply_pa);
}

PowerTerms LoadPressurePlant::PowersAtSupply(double /*t_s*/, const StateVector& x, PlantMode mode,
                                             double supply_pa) const {
  const double spool_m = spool_.Opening(x[kSpool], mode);
  const double load_pa = x[kLoadPressure], velocity_m_s = x[kVelocity];
  const double load_flow_m3_s = LoadFlow(spool_m, load_pa, supply_pa);
  const double drawn_m3_s = spool_m >= 0.0 ? load_flow_m3_s : -load_flow_m3_s;  // RhsAtSupply's
  PowerTerms w{};
  w[kSupplyPower] = supply_pa * drawn_m3_s;
  w[kThrottlingPower] = supply_pa * drawn_m3_s - load_pa * load_flow_m3_s;
  w[kLeakagePower] = p_.leakage_m3_per_s_pa * load_pa * load_pa;
  w[kPistonPower] = p_.piston_area_m2 * load_pa * velocity_m_s;
  w[kFrictionPower] = FrictionForce(velocity_m_s) * velocity_m_s;
  w[kEndStopPower] = -EndStopForce(x[kPosition], velocity_m_s) * velocity_m_s;
  return w;
}

StoredEnergies LoadPressurePlant::Stored(const StateVector& x) const {
  const double v = x[kVelocity], position_m = x[kPosition], load_pa = x[kLoadPressure];
  return {0.5 * p_.mass_kg * v * v, 0.5 * p_.spring_stiffness_n_per_m * position_m * position_m,
          0.5 * load_pa * load_pa / pressure_gain_};
}

void LoadPressurePlant::ShiftDerivativeForCommand(StateVector& dxdt, double old_v, double new_v,
                                                  PlantMode mode) const {
  spool_.ShiftDerivativeForCommand(dxdt, old_v, new_v, mode);
}

std::span<const WitnessInfo> LoadPressurePlant::witnesses(PlantMode mode) const {
  return spool_.witnesses(mode);
}
double LoadPressurePlant::WitnessValue(int /*witness*/, const StateVector& x, double command_v,
                                       PlantMode mode) const {
  return spool_.WitnessValue(x, command_v, mode);
}
double LoadPressurePlant::WitnessRate(int /*witness*/, const StateVector& x, PlantMode mode) const {
  return spool_.WitnessRate(x, mode);
}
PlantMode LoadPressurePlant::Reset(int /*witness*/, StateVector& x, PlantMode mode) const {
  return spool_.Reset(x, mode);
}
PlantMode LoadPressurePlant::InitialMode(StateVector& x) const { return spool_.InitialMode(x); }

void LoadPressurePlant::RemoveFrictionSmoothing(PlantJacobian& j, const StateVector& x) const {
  j.a(kVelocity, kVelocity) += SmoothingSlope(friction_, x[kVelocity]) * inv_mass_;
}

PlantJacobian LoadPressurePlant::Linearize(double /*t_s*/, const StateVector& x,
                                           double command_v) const {
  using Scalar = AutoDiff<5>;
  return JacobianByAutoDiff<5>(x, command_v, [&](const Scalar* xa, const Scalar& u, Scalar* dx) {
    Rhs(xa, u, kSpoolFree, dx);
  });
}

void LoadPressurePlant::ValidateInitialState(const StateVector& x) const {
  if (std::abs(x[kPosition]) > p_.half_stroke_m)
    throw std::invalid_argument(
        fmt::format("initial position_m = {0:g} lies outside the stroke [-{1:g}, {1:g}] m",
                    x[kPosition], p_.half_stroke_m));
  if (std::abs(x[kSpool]) > p_.max_spool_position_m)
    throw std::invalid_argument(fmt::format(
        "initial spool_position_m = {0:g} lies outside the spool's stops [-{1:g}, {1:g}] "
        "m (plant max_spool_position_m)",
        x[kSpool], p_.max_spool_position_m));
  if (std::abs(x[kLoadPressure]) > p_.supply_pressure_pa)
    throw std::invalid_argument(fmt::format(
        "initial load_pressure_pa = {0:g} lies outside [-P_s, P_s] = [-{1:g}, {1:g}] Pa",
        x[kLoadPressure], p_.supply_pressure_pa));
}

std::optional<StateProblem> LoadPressurePlant::CheckState(const StateVector& x) const {
  const double bound_pa = 2.0 * p_.supply_pressure_pa;
  if (std::abs(x[kLoadPressure]) <= bound_pa) return std::nullopt;
  return StateProblem{
      fmt::format("the load pressure left [-2 P_s, 2 P_s] = [-{0:g}, {0:g}] Pa", bound_pa),
      "the integration diverged against the hydraulic stiffness 4 beta_e / V_t"};
}

}  // namespace hydroservo
