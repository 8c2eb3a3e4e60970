// Writes the processor-in-the-loop inputs (pil_inputs.h: gains and a recorded sequence of ADC
// readings and references) and the host build's outputs for them (one per line).
//   make_pil_inputs HEADER HOST_OUTPUTS
// With --replay, the inputs of a scenario's firmware = true run (its references and ADC readings
// at each sample) and the outputs that run's firmware gave (its commands in PWM counts), for a
// build with the header `hydroservo firmware` writes:
//   make_pil_inputs --replay SCENARIO HEADER OUTPUTS

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

extern "C" {
#include "hs_pid.h"
}

#include "io/scenario_file.h"
#include "model/plant_kinds.h"
#include "sensors/potentiometer.h"
#include "simulation/scenario_firmware.h"
#include "simulation/simulator.h"

namespace {

using namespace hydroservo;

int Replay(const char* scenario, const char* header, const char* outputs) {
  const Scenario s = LoadScenario(scenario);
  const std::optional<MicrocontrollerLawOptions> law = FirmwareLaw(s.controller);
  // The log's rows are the samples, and the ADC reading follows from the logged position alone.
  if (!law || !law->firmware || s.output_step_s != law->sample_period_s ||
      s.sensor.noise_std_v != 0.0) {
    std::fprintf(stderr,
                 "%s: the replay needs firmware = true, output_step_s = sample_period_s and no "
                 "sensor noise\n",
                 scenario);
    return 2;
  }
  const SimulationResult run = Simulate(s);
  const Potentiometer pot(s.sensor, RangesOf(s.plant).half_stroke_m);
  const double volts_per_count = LoopScaling(*law, pot).volts_per_count;
  const auto reference = run.signals.Column("reference_m");
  const auto position = run.signals.Column("position_m");
  const auto command = run.signals.Column("command_v");
  // Sample k's output is applied delay_samples later: the command logged from then on.
  const std::size_t steps = command.size() - static_cast<std::size_t>(law->delay_samples);
  std::ofstream h(header);
  h << "/* Written by make_pil_inputs --replay: do not edit. */\n#ifdef __AVR__\n"
       "#include <avr/pgmspace.h>\n#else\n#define PROGMEM\n#endif\n";
  h << "#define PIL_STEPS " << steps << "\nstatic const int16_t kPilReference[] PROGMEM = {";
  for (std::size_t k = 0; k < steps; ++k)
    h << (k % 16 ? " " : "\n  ") << pot.Counts(pot.Voltage(reference[k])) << ",";
  h << "\n};\nstatic const int16_t kPilMeasured[] PROGMEM = {";
  for (std::size_t k = 0; k < steps; ++k)
    h << (k % 16 ? " " : "\n  ") << pot.Counts(pot.Voltage(position[k])) << ",";
  h << "\n};\n";
  std::ofstream out(outputs);
  for (std::size_t k = 0; k < steps; ++k)
    out << std::lround(command[k + law->delay_samples] / volts_per_count) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "--replay") return Replay(argv[2], argv[3], argv[4]);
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
      << c.out_max << ", " << static_cast<int>(c.input_frac_bits) << "},\n";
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
