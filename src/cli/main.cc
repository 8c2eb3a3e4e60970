// hydroservo: model, simulate and analyse electro-hydraulic servo systems.

#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "cli/help_examples.h"

int main(int argc, char** argv) {
  CLI::App app{
      "hydroservo: electro-hydraulic servo systems, from the valve to the microcontroller"};
  app.set_version_flag("--version", "hydroservo " HYDROSERVO_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  hydroservo::cli::AddParamsCommand(app, exit_code);
  hydroservo::cli::AddSimulateCommand(app, exit_code);
  hydroservo::cli::AddBenchCommand(app, exit_code);
  hydroservo::cli::AddAnalyzeCommand(app, exit_code);
  hydroservo::cli::AddC2dCommand(app, exit_code);
  hydroservo::cli::AddExperimentCommand(app, exit_code);
  hydroservo::cli::AddIdentifyCommand(app, exit_code);
  hydroservo::cli::AddReproduceCommand(app, exit_code);
  hydroservo::cli::AddPlotCommand(app, exit_code);
  hydroservo::cli::AddSweepCommand(app, exit_code);
  hydroservo::cli::AddCompareCommand(app, exit_code);
  hydroservo::cli::AddTuneCommand(app, exit_code);
  hydroservo::cli::AddFirmwareCommand(app, exit_code);
  hydroservo::cli::AddHelpExamples(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hydroservo: error: %s\n", e.what());
    return 1;
  }
  return exit_code;
}
