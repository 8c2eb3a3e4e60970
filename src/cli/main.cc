// hydroservo: model, simulate and analyse electro-hydraulic servo systems.

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <new>

#include <CLI/CLI.hpp>

#include "cli/commands.h"
#include "cli/help_examples.h"
#include "cli/suggestion.h"
#include "report/child_process.h"

namespace {

// A full disk or a closed pipe loses what was printed without a word unless the last flush is
// checked: the exit code must say the output is incomplete (`--json > file` read by a pipeline).
int CheckStandardOutput(int exit_code) {
  // stdio first: std::cout, synced with it, would flush it too and its errno would be lost.
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int error = errno;
  std::cout.flush();
  if (flushed && !std::ferror(stdout) && std::cout.good()) return exit_code;
  std::fprintf(stderr, "hydroservo: error: cannot write to standard output: %s\n",
               flushed || error == 0 ? "an earlier write failed" : std::strerror(error));
  return exit_code == 0 ? 1 : exit_code;
}

}  // namespace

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
  hydroservo::cli::AddKeysCommand(app, exit_code);
  hydroservo::cli::AddHelpExamples(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 says "A subcommand is required" for a misspelt command: name the nearest one.
    const bool unknown_name = dynamic_cast<const CLI::ExtrasError*>(&e) != nullptr ||
                              dynamic_cast<const CLI::RequiredError*>(&e) != nullptr;
    if (const auto hint =
            unknown_name ? hydroservo::cli::Suggestion(app, argc, argv) : std::nullopt) {
      std::fprintf(stderr, "hydroservo: error: %s\nRun with --help for more information.\n",
                   hint->c_str());
      return CheckStandardOutput(e.get_exit_code());
    }
    return CheckStandardOutput(app.exit(e));
  } catch (const hydroservo::InterruptedBySignal& e) {
    // Every destructor on the way here has removed its temporary files: now stop as the signal
    // would have, so that a shell or a make sees the interrupt.
    std::fflush(stdout);
    std::signal(e.signal(), SIG_DFL);
    std::raise(e.signal());
    return 128 + e.signal();
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr,
                 "hydroservo: error: out of memory: the input asks for more than this machine "
                 "holds (a smaller duration, grid or file)\n");
    return CheckStandardOutput(1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hydroservo: error: %s\n", e.what());
    return CheckStandardOutput(1);
  }
  return CheckStandardOutput(exit_code);
}
