#include "simulation/components.h"

#include "control/continuous_law_controller.h"
#include "control/firmware_controller.h"
#include "control/open_loop_controller.h"
#include "control/sampled_law_controller.h"
#include "model/load_pressure_plant.h"

namespace hydroservo {
namespace {

struct Maker {
  const Scenario& s;
  const Plant& plant;
  const PlantParameters* paper = &s.plant;

  ControllerSetup Sampled(const MicrocontrollerLawOptions& o) const {
    if (o.firmware)
      return {std::make_unique<FirmwareController>(o, s.sensor, s.plant.half_stroke_m, plant),
              &s.reference};
    return {std::make_unique<SampledLawController>(o, s.sensor, s.plant.half_stroke_m,
                                                   s.plant.supply_pressure_pa, plant, paper),
            &s.reference};
  }
  ControllerSetup operator()(const MicrocontrollerPdOptions& o) const { return Sampled(AsLaw(o)); }
  ControllerSetup operator()(const MicrocontrollerLawOptions& o) const { return Sampled(o); }
  ControllerSetup operator()(const ContinuousPdOptions& o) const {
    LawOptions pid;  // the PD is the PID with Ki = 0
    pid.kp_v_per_m = o.kp_v_per_m;
    pid.ki_v_per_m_s = 0.0;
    pid.kd_v_s_per_m = o.kd_v_s_per_m;
    pid.output_limit_v = o.output_limit_v;
    return {std::make_unique<ContinuousLawController>(pid, plant, paper), &s.reference};
  }
  ControllerSetup operator()(const ContinuousLawOptions& o) const {
    return {std::make_unique<ContinuousLawController>(o.law, plant, paper), &s.reference};
  }
  ControllerSetup operator()(const OpenLoopOptions& o) const {
    return {std::make_unique<OpenLoopController>(), &o.command_v};
  }
};

}  // namespace

std::unique_ptr<Plant> MakePlant(const Scenario& s) {
  return std::make_unique<LoadPressurePlant>(s.plant);
}

ControllerSetup MakeController(const Scenario& s, const Plant& plant) {
  return std::visit(Maker{s, plant}, s.controller);
}

std::vector<StateInfo> IntegratedStates(const Plant& plant, const Controller& controller) {
  std::vector<StateInfo> states(plant.states().begin(), plant.states().end());
  for (const StateInfo& c : controller.continuous_states()) states.push_back(c);
  return states;
}

}  // namespace hydroservo
