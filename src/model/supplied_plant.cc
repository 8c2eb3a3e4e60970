#include "model/supplied_plant.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "model/autodiff_jacobian.h"
#include "model/load_pressure_plant.h"
#include "model/overloaded.h"
#include "model/plant_jacobian.h"
#include "model/signal_names.h"
#include "model/two_chamber_plant.h"

namespace hydroservo {
namespace {

// The relative noise level of the supply states' default absolute tolerances, as the plants'.
constexpr double kToleranceShare = 1e-6;

/// Inner: a concrete plant with kStateCount, RhsAtSupply and OutputAtSupply.
template <class Inner>
class SuppliedPlant final : public Plant {
 public:
  static constexpr int kN = Inner::kStateCount;

  SuppliedPlant(Inner inner, const SupplyUnit& supply) : inner_(std::move(inner)), supply_(supply) {
    states_.assign(inner_.states().begin(), inner_.states().end());
    const double scale_pa = supply_.parameters().relief_cracking_pressure_pa;
    states_.push_back({signal_name::kSupplyPressurePa, "Pa", kToleranceShare * scale_pa});
    if (supply_.parameters().has_relief_lag())
      states_.push_back({signal_name::kReliefControlPressurePa, "Pa", kToleranceShare * scale_pa});
    if (supply_.displacement_state() >= 0)
      states_.push_back({signal_name::kPumpDisplacementFraction, "1", kToleranceShare});
    outputs_.assign(inner_.outputs().begin(), inner_.outputs().end());
    outputs_.push_back({signal_name::kPumpFlowM3S, "m^3/s"});
    outputs_.push_back({signal_name::kReliefFlowM3S, "m^3/s"});
    outputs_.push_back({signal_name::kValveSupplyFlowM3S, "m^3/s"});
    if (supply_.parameters().has_accumulator())
      outputs_.push_back({signal_name::kAccumulatorOilVolumeM3, "m^3"});
  }

  std::string_view kind() const override { return inner_.kind(); }
  std::span<const StateInfo> states() const override { return states_; }
  std::span<const OutputInfo> outputs() const override { return outputs_; }
  PlantRanges ranges() const override { return inner_.ranges(); }

  void Derivatives(double t_s, const StateVector& x, double command_v, PlantMode mode,
                   StateVector& dxdt) const override {
    const double draw_m3_s = inner_.RhsAtSupply(t_s, x.data(), command_v, mode, x[kN], dxdt.data());
    supply_.Derivatives(x.data() + kN, draw_m3_s, dxdt.data() + kN);
  }

  double Output(int output, double t_s, const StateVector& x, PlantMode mode) const override {
    const int own = static_cast<int>(inner_.outputs().size());
    if (output < own) return inner_.OutputAtSupply(output, t_s, x, mode, x[kN]);
    const double supply_pa = x[kN];
    switch (output - own) {
      case kPumpFlowOutput:
        return supply_.PumpFlowOfStates(x.data() + kN);
      case kReliefFlowOutput:
        return supply_.ReliefFlowOfStates(x.data() + kN);
      case kValveSupplyFlowOutput:
        return Draw(t_s, x, mode);
      default:
        return supply_.AccumulatorOilVolume(supply_pa);
    }
  }

  // The inner plant's terms at p_s, its draw's power replaced by the pump's: the supply node's
  // balance (p_s - P_t) (Q_pump - Q_rv - Q_P - C_es (p_s - P_t)) = (p_s - P_t) C(p_s) p_s'.
  PowerTerms Powers(double t_s, const StateVector& x, PlantMode mode) const override {
    const double supply_pa = x[kN];
    const double above_tank_pa = supply_pa - supply_.tank_pressure_pa();
    PowerTerms w = inner_.PowersAtSupply(t_s, x, mode, supply_pa);
    // The pump's net flow, a compensated pump's displacement state included (which stores no
    // energy: it is a swash plate's angle, not oil).
    w[kSupplyPower] = above_tank_pa * supply_.PumpFlowOfStates(x.data() + kN);
    w[kReliefPower] = above_tank_pa * supply_.ReliefFlowOfStates(x.data() + kN);
    w[kLeakagePower] += above_tank_pa * supply_.LeakageFlow(supply_pa);
    return w;
  }
  StoredEnergies Stored(const StateVector& x) const override {
    StoredEnergies e = inner_.Stored(x);
    e.hydraulic_j += supply_.StoredEnergyChange(supply_.tank_pressure_pa(), x[kN]);
    return e;
  }

  void ShiftDerivativeForCommand(StateVector& dxdt, double old_v, double new_v,
                                 PlantMode mode) const override {
    inner_.ShiftDerivativeForCommand(dxdt, old_v, new_v, mode);
  }
  std::span<const WitnessInfo> witnesses(PlantMode mode) const override {
    return inner_.witnesses(mode);
  }
  double WitnessValue(int witness, const StateVector& x, double command_v,
                      PlantMode mode) const override {
    return inner_.WitnessValue(witness, x, command_v, mode);
  }
  double WitnessRate(int witness, const StateVector& x, PlantMode mode) const override {
    return inner_.WitnessRate(witness, x, mode);
  }
  PlantMode Reset(int witness, StateVector& x, PlantMode mode) const override {
    return inner_.Reset(witness, x, mode);
  }
  PlantMode InitialMode(StateVector& x) const override { return inner_.InitialMode(x); }
  const SpoolValve* spool() const override { return inner_.spool(); }
  const SupplyUnit* supply() const override { return &supply_; }
  int kink_count() const override { return inner_.kink_count(); }
  double KinkValue(int kink, const StateVector& x) const override {
    return inner_.KinkValue(kink, x);
  }
  bool time_varying() const override { return inner_.time_varying(); }

  PlantJacobian Linearize(double t_s, const StateVector& x, double command_v) const override {
    switch (supply_.state_count()) {
      case 1:
        return LinearizeWith<1>(t_s, x, command_v);
      case 2:
        return LinearizeWith<2>(t_s, x, command_v);
      default:
        return LinearizeWith<3>(t_s, x, command_v);
    }
  }
  void RemoveFrictionSmoothing(PlantJacobian& j, const StateVector& x) const override {
    inner_.RemoveFrictionSmoothing(j, x);  // its rows and columns come first
  }

  void ValidateInitialState(const StateVector& x) const override {
    inner_.ValidateInitialState(x);
    const double low_pa = supply_.tank_pressure_pa();
    const double high_pa = HighPressure();
    if (!(x[kN] >= low_pa && x[kN] <= high_pa))
      throw std::invalid_argument(fmt::format(
          "initial supply_pressure_pa = {:g} lies outside [tank, 2 (relief_cracking_pressure_pa "
          "+ relief_override_pa)] = [{:g}, {:g}] Pa",
          x[kN], low_pa, high_pa));
    if (const int i = supply_.displacement_state(); i >= 0) {
      const double fraction = x[static_cast<std::size_t>(kN + i)];
      if (!(fraction >= 0.0 && fraction <= 1.0))
        throw std::invalid_argument(fmt::format(
            "initial {} = {:g} lies outside [0, 1] (a fraction of pump_displacement_m3_per_rev)",
            signal_name::kPumpDisplacementFraction, fraction));
    }
  }
  std::optional<StateProblem> CheckState(const StateVector& x) const override {
    if (auto problem = inner_.CheckState(x)) return problem;
    const double supply_pa = x[kN];
    const double crack_pa = supply_.parameters().relief_cracking_pressure_pa;
    const double tank_pa = supply_.tank_pressure_pa();
    if (supply_pa < tank_pa - 0.05 * (crack_pa - tank_pa))
      return StateProblem{
          fmt::format("supply_pressure_pa = {:g} Pa is below the tank pressure {:g} Pa by more "
                      "than 5 % of the cracking pressure",
                      supply_pa, tank_pa),
          "the pump's check valve holds it at tank in the model, so the solver overshot: tighten "
          "atol_supply_pressure_pa or give a larger supply_volume_m3"};
    if (supply_pa > 2.0 * HighPressure())
      return StateProblem{
          fmt::format("supply_pressure_pa = {:g} Pa exceeds 4 times relief_cracking_pressure_pa "
                      "+ relief_override_pa",
                      supply_pa),
          "the relief valve cannot pass the pump's flow: raise relief_full_flow_m3_per_s"};
    return std::nullopt;
  }

  void SettleUnnamedStates(StateVector& x, std::span<const bool> named) const override {
    inner_.SettleUnnamedStates(x, named);
    if (!named[kN]) {
      const auto draw_at = [&](double supply_pa) {
        StateVector y = x;
        y[kN] = supply_pa;
        return Draw(0.0, y, kSpoolFree);
      };
      x[kN] = supply_.StaticPressure(draw_at);
    }
    if (supply_.parameters().has_relief_lag() && !named[kN + 1]) x[kN + 1] = x[kN];
    if (const int i = supply_.displacement_state(); i >= 0 && !named[kN + i])
      x[static_cast<std::size_t>(kN + i)] = supply_.SteadyDisplacementFraction(x[kN]);
  }

 private:
  // The flow the valve draws from P at x.
  double Draw(double t_s, const StateVector& x, PlantMode mode) const {
    StateVector dxdt{};
    return inner_.RhsAtSupply(t_s, x.data(), 0.0, mode, x[kN], dxdt.data());
  }
  double HighPressure() const {
    const PumpSupplyParameters& p = supply_.parameters();
    return 2.0 * (p.relief_cracking_pressure_pa + p.relief_override_pa);
  }
  template <int S>
  PlantJacobian LinearizeWith(double t_s, const StateVector& x, double command_v) const {
    using Scalar = AutoDiff<kN + S>;
    return JacobianByAutoDiff<kN + S>(
        x, command_v, [&](const Scalar* xa, const Scalar& u, Scalar* dxdt) {
          const Scalar draw = inner_.RhsAtSupply(t_s, xa, u, kSpoolFree, xa[kN], dxdt);
          supply_.Derivatives<S>(xa + kN, draw, dxdt + kN);
        });
  }

  Inner inner_;
  SupplyUnit supply_;
  std::vector<StateInfo> states_;
  std::vector<OutputInfo> outputs_;
};

SupplyPlantContext ContextOf(const PlantParameters& p) {
  return {p.supply_pressure_pa, p.bulk_modulus_pa, 0.0, p.transition_pressure_pa};
}
SupplyPlantContext ContextOf(const TwoChamberOptions& o) {
  const TwoChamberParameters& p = o.parameters;
  return {p.supply_pressure_pa, p.bulk_modulus_pa, p.tank_pressure_pa, p.transition_pressure_pa};
}

std::unique_ptr<Plant> Supplied(const PlantParameters& p, const SupplyUnit& unit) {
  return std::make_unique<SuppliedPlant<LoadPressurePlant>>(LoadPressurePlant(p), unit);
}
std::unique_ptr<Plant> Supplied(const TwoChamberOptions& o, const SupplyUnit& unit) {
  return std::make_unique<SuppliedPlant<TwoChamberPlant>>(
      TwoChamberPlant(o.parameters, o.external_force), unit);
}

}  // namespace

SupplyPlantContext SupplyContextOf(const PlantOptions& plant) {
  return std::visit([](const auto& o) { return ContextOf(o); }, plant);
}

std::unique_ptr<Plant> MakeSuppliedPlant(const PlantOptions& plant, const SupplyOptions& supply) {
  if (supply.kind == SupplyKind::kConstant) return MakePlant(plant);
  const SupplyPlantContext context = SupplyContextOf(plant);
  Validate(supply.pump, context);
  const SupplyUnit unit(Resolved(supply.pump, context), context);
  return std::visit([&](const auto& o) { return Supplied(o, unit); }, plant);
}

}  // namespace hydroservo
