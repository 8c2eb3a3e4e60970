// The dopri5 stepper runs on the integrated states alone: its steps, its error control and its
// dense output give the same bits as the method over every entry of the StateVector, and the
// entries past the integrated ones keep their values.

#include <array>
#include <memory>

#include <gtest/gtest.h>

#include "model/load_pressure_plant.h"
#include "model/parameters.h"
#include "simulation/command_law.h"
#include "simulation/dopri5_stepper.h"
#include "simulation/plant_system.h"
#include "simulation/solver_options.h"

namespace hydroservo {
namespace {

struct Track {
  std::array<double, 40> t_s{};
  std::array<StateVector, 40> x{}, x_mid{};
  long rejected = 0;
};

// 40 steps of the paper's plant under a full command from rest, through the spool's transient.
Track StepsOn(std::size_t state_count) {
  const LoadPressurePlant plant(ParameterSet("paper-5.2"));
  SolverOptions options;
  StateVector atol{};
  for (std::size_t i = 0; i < plant.states().size(); ++i)
    atol[i] = plant.states()[i].default_absolute_tolerance;
  const std::unique_ptr<Stepper> stepper = MakeDopri5Stepper(options, atol, state_count);
  SolverCounters counters;
  const CommandLaw law{plant.parameters().max_command_v, nullptr};
  PlantSystem f;
  f.plant = &plant;
  f.integrated_states = plant.states().size();
  f.law = &law;
  f.counters = &counters;
  StepWindow w;
  w.x0[7] = 0.25;  // not integrated: it must stay
  Track track;
  for (std::size_t k = 0; k < track.t_s.size(); ++k) {
    f(w.t0, w.x0, w.dxdt0);
    stepper->TryStep(f, w, 1.0, {k > 0, k == 0});
    track.t_s[k] = w.t1;
    track.x[k] = w.x1;
    track.x_mid[k] = stepper->StateAt(f, w, 0.5 * (w.t0 + w.t1));
    w.t0 = w.t1;
    w.x0 = w.x1;
  }
  track.rejected = counters.rejected_steps;
  return track;
}

TEST(Dopri5Stepper, OnTheIntegratedStatesAloneGivesTheBitsOfTheWholeStateVector) {
  const Track prefix = StepsOn(5), whole = StepsOn(kMaxStates);
  EXPECT_EQ(prefix.rejected, whole.rejected);
  EXPECT_GT(prefix.x.back()[kPosition], 0.0);  // the piston moved
  for (std::size_t k = 0; k < prefix.t_s.size(); ++k) {
    EXPECT_EQ(prefix.t_s[k], whole.t_s[k]) << "step " << k;
    EXPECT_EQ(prefix.x[k], whole.x[k]) << "step " << k;
    EXPECT_EQ(prefix.x_mid[k], whole.x_mid[k]) << "step " << k;
    EXPECT_EQ(prefix.x[k][7], 0.25);
    EXPECT_EQ(prefix.x_mid[k][7], 0.25);
  }
}

}  // namespace
}  // namespace hydroservo
