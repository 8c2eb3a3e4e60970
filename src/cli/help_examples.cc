#include "cli/help_examples.h"

#include <string>

#include <CLI/CLI.hpp>

namespace hydroservo::cli {
namespace {

struct Example {
  const char* command;  ///< the subcommand
  const char* text;     ///< the footer: "hydroservo ..." lines, each with a line that says why
};

// One place for them all, so that a look at this list shows whether a command lacks one; the
// CLI test runs the short ones.
constexpr Example kExamples[] = {
    {"params",
     "  hydroservo params --set paper-table1\n"
     "      Table 1's parameters with C_0, gamma, alpha, Q_max and w_h (SI units)"},
    {"simulate",
     "  hydroservo simulate examples/paper_mcu.toml --out run\n"
     "      the paper's PD on the PIC: run/signals.csv (t_s, position_m, ...), run/metrics.json;\n"
     "      its [solver] method is \"auto\" (the default), \"dopri5\", \"rosenbrock\", \"bdf\"\n"
     "      or \"rk4\", and the summary's solver line names the one that ran and why (README,\n"
     "      Solvers)"},
    {"bench",
     "  hydroservo bench examples/paper_mcu.toml --repeat 20\n"
     "      the median CPU time of 20 runs and the solver's counters"},
    {"analyze",
     "  hydroservo analyze --pd 10,0.074 --bode 0.1:1000:200 --bode-file bode.csv\n"
     "      paper-eq11 (V to cm) with Kp = 10 V/cm, Kd = 0.074 V s/cm; 200 frequencies from\n"
     "      0.1 to 1000 rad/s\n"
     "  hydroservo analyze --linearize examples/paper_mcu.toml --pd 1000,7.4\n"
     "      the linearized model (V to m): the same loop as Kp = 1000 V/m, Kd = 7.4 V s/m"},
    {"c2d",
     "  hydroservo c2d --num 9272 --den 1,205.5,10560,0 --ts 0.001 --method zoh\n"
     "      eq. 11 sampled at 1 kHz with a zero-order hold"},
    {"experiment",
     "  hydroservo experiment --freqs-hz 1:6:11 --out sine\n"
     "      11 sine tests from 1 to 6 Hz (every 0.5 Hz), one CSV each in sine/"},
    {"identify",
     "  hydroservo identify sine/*.csv --order 3 --integrator\n"
     "      a third-order model with an integrator fitted to the sine tests above"},
    {"reproduce",
     "  hydroservo reproduce --out paper\n"
     "      the paper's experiments on the model, compared with its numbers: paper/report.html"},
    {"plot",
     "  hydroservo plot run\n"
     "      every signals or Bode CSV in run/ as SVG and PNG, gathered in run/report.html"},
    {"sweep",
     "  hydroservo sweep examples/paper_mcu.toml --vary plant.mass_kg=5:20:4 --out mass\n"
     "      4 runs, mass 5, 10, 15 and 20 kg (LO:HI:N, in the key's unit): mass/sweep.csv\n"
     "  hydroservo sweep --monte-carlo 200 --spread plant.bulk_modulus_pa=0.1 --out mc\n"
     "      200 draws with a 10 % standard deviation of the bulk modulus"},
    {"compare",
     "  hydroservo compare --controllers pd,pid --out cmp\n"
     "      the paper's PD and the PID on the step and the press stroke, plotted in cmp/"},
    {"tune",
     "  hydroservo tune --controller pid --out tuned.toml\n"
     "      the PID's gains for the lowest ITAE within the margins; then simulate tuned.toml"},
    {"firmware",
     "  hydroservo firmware examples/paper_mcu.toml --out fw\n"
     "      fw/hs_pid_config.h: the gains in the firmware's fixed point, to build with "
     "firmware/hs_pid.c"},
    {"keys",
     "  hydroservo keys > keys.md\n"
     "      every [plant], [supply] and [controller] key as Markdown (the manual's "
     "docs/reference/keys.md)"},
};

}  // namespace

void AddHelpExamples(CLI::App& app) {
  for (const Example& e : kExamples)
    for (CLI::App* command : app.get_subcommands({}))
      if (command->get_name() == e.command) {
        const bool several = std::string(e.text).find("\n  hydroservo") != std::string::npos;
        command->footer(std::string(several ? "\nExamples:\n" : "\nExample:\n") + e.text);
      }
}

}  // namespace hydroservo::cli
