#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/coefficients.h"
#include "cli/commands.h"
#include "linear/discretize.h"

namespace hydroservo::cli {
namespace {

struct C2dOptions {
  std::string num, den;
  double ts = 0.0;
  std::string method = "zoh";
  double prewarp_rad_s = 0.0;
  bool json = false;
};

int Run(const C2dOptions& o) {
  const TransferFunction g(Polynomial(ParseNumbers("--num", o.num)),
                           Polynomial(ParseNumbers("--den", o.den)));
  if (o.prewarp_rad_s != 0.0 && o.method != "tustin")
    throw std::invalid_argument("--prewarp goes with --method tustin");
  const TransferFunction d =
      C2d(g, o.ts, ParseDiscretizationMethod(o.method), o.prewarp_rad_s).Normalized();
  if (o.json) {
    const nlohmann::ordered_json j{{"method", o.method},
                                   {"sample_time_s", o.ts},
                                   {"numerator", d.num().coefficients()},
                                   {"denominator", d.den().coefficients()}};
    std::puts(j.dump(2).c_str());
    return 0;
  }
  fmt::print("c2d ({}, T = {:g} s) of {}\n", o.method, o.ts, g.ToString());
  fmt::print("  num (z, highest power first): {}\n", fmt::join(d.num().coefficients(), " "));
  fmt::print("  den (z, highest power first): {}\n", fmt::join(d.den().coefficients(), " "));
  return 0;
}

}  // namespace

void AddC2dCommand(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<C2dOptions>();
  CLI::App* cmd = app.add_subcommand("c2d", "discretize a continuous transfer function");
  cmd->add_option("--num", o->num, "numerator coefficients, highest power first")->required();
  cmd->add_option("--den", o->den, "denominator coefficients, highest power first")->required();
  cmd->add_option("--ts", o->ts, "sample time (s)")->required();
  cmd->add_option("--method", o->method, "zoh, foh, tustin, backward_euler or matched")
      ->capture_default_str();
  cmd->add_option("--prewarp", o->prewarp_rad_s, "tustin prewarp frequency (rad/s)");
  cmd->add_flag("--json", o->json, "print JSON");
  cmd->callback([o, &exit_code] { exit_code = Run(*o); });
}

}  // namespace hydroservo::cli
