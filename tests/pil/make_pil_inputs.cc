// Writes the processor-in-the-loop inputs (pil_inputs.h: gains and a recorded sequence of ADC
// readings and references) and the host build's outputs for them (one per line).
//   make_pil_inputs HEADER HOST_OUTPUTS

#include <cstdio>
#include <fstream>
#include <random>
#include <vector>

extern "C" {
#include "hs_pid.h"
}

#include "control/firmware_gains.h"
#include "sensors/potentiometer.h"
#include "simulation/simulator.h"

int main(int argc, char** argv) {
  using namespace hydroservo;
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_pil_inputs HEADER HOST_OUTPUTS\n");
    return 2;
  }
  // The paper's closed loop as the microcontroller sees it, then random extremes.
  Scenario s = DefaultScenario();
  std::get<MicrocontrollerPdOptions>(s.controller).firmware = true;
  const SimulationResult run = Simulate(s);
  const Potentiometer pot(s.sensor, std::get<PlantParameters>(s.plant).half_stroke_m);
  std::vector<int> r, y;
  for (double reference_m : run.signals.Column("reference_m"))
    r.push_back(pot.Counts(pot.Voltage(reference_m)));
  for (double position_m : run.signals.Column("position_m"))
    y.push_back(pot.Counts(pot.Voltage(position_m)));
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int> any(0, 1023);
  for (int k = 0; k < 500; ++k) {
    r.push_back(any(rng));
    y.push_back(any(rng));
  }
  const FirmwareScaling scaling{pot.resolution_m(), 10.0 / 1023, 1e-3, 1023};
  const std::vector<hs_pid_config> configs{ConvertGains(1000, 0, 7.4, 5e-3, scaling).config,
                                           ConvertGains(1500, 800, 5, 2e-3, scaling).config};
  std::ofstream h(argv[1]);
  h << "/* Written by make_pil_inputs: do not edit. */\n#include <avr/pgmspace.h>\n";
  h << "#define PIL_STEPS " << r.size() << "\n#define PIL_CONFIGS " << configs.size() << "\n";
  h << "static const hs_pid_config kPilConfigs[] = {\n";
  for (const auto& c : configs)
    h << "  {" << c.kp_q8 << ", " << c.ki_q18 << ", " << c.kd_q4 << ", " << c.a_q12 << ", "
      << c.out_max << "},\n";
  h << "};\nstatic const int16_t kPilReference[] PROGMEM = {";
  for (std::size_t k = 0; k < r.size(); ++k) h << (k % 16 ? " " : "\n  ") << r[k] << ",";
  h << "\n};\nstatic const int16_t kPilMeasured[] PROGMEM = {";
  for (std::size_t k = 0; k < y.size(); ++k) h << (k % 16 ? " " : "\n  ") << y[k] << ",";
  h << "\n};\n";
  std::ofstream out(argv[2]);
  for (const auto& c : configs) {
    hs_pid_state state;
    hs_pid_init(&state);
    for (std::size_t k = 0; k < r.size(); ++k)
      out << hs_pid_step(&c, &state, static_cast<int16_t>(r[k]), static_cast<int16_t>(y[k]))
          << "\n";
  }
  return 0;
}
