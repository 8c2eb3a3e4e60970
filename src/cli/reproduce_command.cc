#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/progress.h"
#include "io/output_folder.h"
#include "io/run_manifest.h"
#include "report/html_report.h"
#include "report/render.h"
#include "report/reproduction.h"
#include "report/reproduction_json.h"

namespace hydroservo::cli {
namespace {

int Run(const std::string& out, bool quiet) {
  const OutputFolder folder(out, "reproduce");  // before the minutes of work, not after
  ProgressLine progress("reproduce", quiet);
  progress.Stage("running the paper's experiments on the model");
  Reproduction r = Reproduce();
  progress.Stage(fmt::format("drawing {} figures", r.figures.size()));
  RunFiles files(folder.dir());
  const std::vector<std::string> svgs = RenderFigures(r.figures, files);
  progress.Clear();
  for (std::size_t i = 0; i < svgs.size(); ++i)
    r.sections[static_cast<std::size_t>(r.figure_section[i])].svg.push_back(svgs[i]);
  const std::string report = (std::filesystem::path(out) / "report.html").string();
  files.Add("report.html").Write(HtmlReport("hydroservo: the paper reproduced", r.sections));
  files.Add("reproduction.json").Write(ReproductionJson(r.table).dump(2) + "\n");
  files.Commit({{"command", "reproduce"}});
  fmt::print("hydroservo reproduce: the paper's results on the model\n\n");
  for (const ReproductionRow& row : r.table) {
    fmt::print("  {}\n    paper:      {}\n    hydroservo: {}\n    [{}]{}{}\n", row.quantity,
               row.paper, row.hydroservo, VerdictName(row.agreement), row.note.empty() ? "" : " ",
               row.note);
  }
  fmt::print("\nwrote {} ({} figures as SVG and PNG beside it) and reproduction.json\n", report,
             r.figures.size());
  return 0;
}

}  // namespace

void AddReproduceCommand(CLI::App& app, int& exit_code) {
  auto out = std::make_shared<std::string>("hydroservo-reproduce");
  auto quiet = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "reproduce", "run the paper's experiments on the model and compare with its numbers");
  cmd->add_option("--out", *out, "folder for the report, the figures and the table")
      ->capture_default_str();
  AddQuietFlag(*cmd, *quiet);
  cmd->callback([out, quiet, &exit_code] { exit_code = Run(*out, *quiet); });
}

}  // namespace hydroservo::cli
