#pragma once
// "Did you mean" for the command line: the subcommand or option nearest a misspelt one, as the
// scenario readers already say for keys.

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

namespace hydroservo::cli {

/// For a command line CLI11 refused: an unknown command ("simulat") or an unknown long option of
/// the command ("--ou" of simulate), the message naming it and the nearest known name, when one
/// is near enough (io/closest_name.h); nullopt otherwise.
std::optional<std::string> Suggestion(const CLI::App& app, int argc, const char* const* argv);

}  // namespace hydroservo::cli
