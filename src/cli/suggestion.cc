#include "cli/suggestion.h"

#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "io/closest_name.h"

namespace hydroservo::cli {
namespace {

std::vector<std::string> CommandNames(const CLI::App& app) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    names.push_back(sub->get_name());
  return names;
}

std::vector<std::string> LongOptions(const CLI::App& command) {
  std::vector<std::string> names;
  for (const CLI::Option* o : command.get_options())
    for (const std::string& name : o->get_lnames()) names.push_back("--" + name);
  return names;
}

}  // namespace

std::optional<std::string> Suggestion(const CLI::App& app, int argc, const char* const* argv) {
  int at = 1;
  while (at < argc && argv[at][0] == '-') ++at;  // --version, --help before the command
  if (at == argc) return std::nullopt;
  const std::string command = argv[at];
  const std::vector<std::string> commands = CommandNames(app);
  const CLI::App* sub = nullptr;
  for (const CLI::App* s : app.get_subcommands([](const CLI::App*) { return true; }))
    if (s->get_name() == command) sub = s;
  if (!sub) {
    const auto near = ClosestName(command, commands);
    if (!near) return std::nullopt;
    return fmt::format("unknown command \"{}\" (did you mean \"{}\"?); commands: {}", command,
                       *near, fmt::join(commands, ", "));
  }
  for (int i = at + 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (arg == "--") break;  // what follows is positional
    if (arg.size() < 3 || arg.substr(0, 2) != "--") continue;
    const std::string name(arg.substr(0, arg.find('=')));
    if (sub->get_option_no_throw(name) != nullptr) continue;
    if (const auto near = ClosestName(name, LongOptions(*sub)))
      return fmt::format("{}: unknown option \"{}\" (did you mean \"{}\"?)", command, name, *near);
  }
  return std::nullopt;
}

}  // namespace hydroservo::cli
