#pragma once
// An example at the foot of every subcommand's --help: a command that runs as written (from the
// repository's root, for the example scenarios), with what it does.

namespace CLI {
class App;
}

namespace hydroservo::cli {

/// Sets the footer of each subcommand of `app` that has an example here.
void AddHelpExamples(CLI::App& app);

}  // namespace hydroservo::cli
