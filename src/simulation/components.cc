#include "simulation/components.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "control/continuous_law_controller.h"
#include "control/firmware_controller.h"
#include "control/open_loop_controller.h"
#include "control/press_cycle_controller.h"
#include "control/sampled_law_controller.h"
#include "model/supplied_plant.h"

namespace hydroservo {
namespace {

struct Maker {
  const Scenario& s;
  const Plant& plant;
  AvrTargets* targets;
  const PlantParameters* paper = s.paper_plant();
  PlantRanges ranges = plant.ranges();

  ControllerSetup Sampled(const MicrocontrollerLawOptions& o) const {
    if (o.firmware && o.firmware_target == FirmwareTarget::kAtmega328p && targets == nullptr) {
      CheckAvrFirmware(o.firmware_elf.empty() ? DefaultAvrFirmwarePath() : o.firmware_elf,
                       o.sample_period_s);
      MicrocontrollerLawOptions host = o;
      host.firmware_target = FirmwareTarget::kHost;
      return Sampled(host);
    }
    if (o.firmware)
      return {.sampled = std::make_unique<FirmwareController>(o, s.sensor, ranges.half_stroke_m,
                                                              plant, targets),
              .setpoint = &s.reference};
    return {.sampled = std::make_unique<SampledLawController>(
                o, s.sensor, ranges.half_stroke_m, ranges.supply_pressure_pa, plant, paper),
            .setpoint = &s.reference};
  }
  ControllerSetup operator()(const MicrocontrollerPdOptions& o) const { return Sampled(AsLaw(o)); }
  ControllerSetup operator()(const MicrocontrollerLawOptions& o) const { return Sampled(o); }
  ControllerSetup operator()(const ContinuousPdOptions& o) const {
    LawOptions pid;  // the PD is the PID with Ki = 0
    pid.kp_v_per_m = o.kp_v_per_m;
    pid.ki_v_per_m_s = 0.0;
    pid.kd_v_s_per_m = o.kd_v_s_per_m;
    pid.output_limit_v = o.output_limit_v;
    return {.continuous = std::make_unique<ContinuousLawController>(pid, plant, paper),
            .setpoint = &s.reference};
  }
  ControllerSetup operator()(const ContinuousLawOptions& o) const {
    return {.continuous = std::make_unique<ContinuousLawController>(o.law, plant, paper),
            .setpoint = &s.reference};
  }
  ControllerSetup operator()(const PressCycleOptions& o) const {
    const auto [cap_m2, rod_side_m2] = VisitPlantKind(
        s.plant, [](auto kind, const auto& p) { return decltype(kind)::PistonAreasM2(p); });
    const PistonAreas areas{cap_m2, rod_side_m2};
    return {.sampled = std::make_unique<PressCycleController>(o, s.sensor, s.pressure_sensors,
                                                              ranges, areas, plant),
            .setpoint = &s.reference};
  }
  ControllerSetup operator()(const OpenLoopOptions& o) const {
    return {.continuous = std::make_unique<OpenLoopController>(), .setpoint = &o.command_v};
  }
};

// Resolves a value per integrated state by name; a name no state has is refused.
StateVector ByName(const NamedValues& values, const std::vector<StateInfo>& states,
                   const char* what, double (*fallback)(const StateInfo&)) {
  StateVector v;
  v.fill(0.0);
  for (std::size_t i = 0; i < states.size(); ++i)
    v[i] = values.Find(states[i].name).value_or(fallback(states[i]));
  for (const auto& [name, value] : values.entries) {
    bool known = false;
    for (const StateInfo& s : states) known = known || s.name == name;
    if (!known) {
      std::vector<std::string_view> names;
      for (const StateInfo& s : states) names.push_back(s.name);
      throw std::invalid_argument(fmt::format("{} {}: the run has no such state; its states: {}",
                                              what, name, fmt::join(names, ", ")));
    }
  }
  return v;
}

}  // namespace

StateVector InitialState(const Scenario& s, const std::vector<StateInfo>& states) {
  StateVector x = ByName(s.initial_state, states, "initial", [](const StateInfo&) { return 0.0; });
  for (std::size_t i = 0; i < states.size(); ++i)
    if (!std::isfinite(x[i]))
      throw std::invalid_argument(
          fmt::format("initial {} = {} must be a finite number", states[i].name, x[i]));
  return x;
}

StateVector AbsoluteTolerances(const Scenario& s, const std::vector<StateInfo>& states) {
  // Unused entries stay 0 with zero error: any positive tolerance leaves them out of the norm.
  StateVector atol = ByName(s.solver.absolute_tolerance, states, "solver atol_",
                            [](const StateInfo& i) { return i.default_absolute_tolerance; });
  for (std::size_t i = 0; i < states.size(); ++i) {
    atol[i] *= s.solver.absolute_tolerance_scale;
    CheckAbsoluteTolerance(states[i].name, states[i].unit, atol[i],
                           states[i].default_absolute_tolerance);
  }
  for (std::size_t i = states.size(); i < atol.size(); ++i) atol[i] = 1.0;
  return atol;
}

StateVector InitialState(const Scenario& s, const Plant& plant,
                         const std::vector<StateInfo>& states) {
  StateVector x = InitialState(s, states);
  std::array<bool, kMaxStates> named{};
  for (std::size_t i = 0; i < states.size(); ++i)
    named[i] = s.initial_state.Find(states[i].name).has_value();
  plant.SettleUnnamedStates(x, named);
  return x;
}

RunStart CheckRunStart(const Scenario& s, const Plant& plant,
                       const std::vector<StateInfo>& states) {
  RunStart start{InitialState(s, plant, states), {}};
  plant.ValidateInitialState(start.initial_state);
  start.absolute_tolerance = AbsoluteTolerances(s, states);
  return start;
}

std::unique_ptr<Plant> MakePlant(const Scenario& s) { return MakeSuppliedPlant(s.plant, s.supply); }

Components MakeComponents(const Scenario& s, AvrTargets* targets) {
  Components c;
  c.plant = MakePlant(s);  // validates the parameters
  s.ValidateOptions(*c.plant);
  // A controller that reads a signal the plant lacks, a state name the run does not have, an
  // initial state outside the plant's bounds.
  c.control = MakeController(s, *c.plant, targets);
  c.states = IntegratedStates(*c.plant, c.control);
  c.start = CheckRunStart(s, *c.plant, c.states);
  return c;
}

ControllerSetup MakeController(const Scenario& s, const Plant& plant, AvrTargets* targets) {
  return std::visit(Maker{s, plant, targets}, s.controller);
}

std::vector<StateInfo> IntegratedStates(const Plant& plant, const ControllerSetup& controller) {
  std::vector<StateInfo> states(plant.states().begin(), plant.states().end());
  const std::span<const StateInfo> own = controller.continuous
                                             ? controller.continuous->continuous_states()
                                             : std::span<const StateInfo>{};
  states.insert(states.end(), own.begin(), own.end());
  if (states.size() > kMaxStates)
    throw std::invalid_argument(fmt::format(
        "the {} plant's {} states and the controller's {} exceed the integrator's {} (kMaxStates)",
        plant.kind(), plant.states().size(), own.size(), kMaxStates));
  return states;
}

}  // namespace hydroservo
