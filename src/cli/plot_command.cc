#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>

#include <fmt/format.h>

#include "cli/commands.h"
#include "cli/progress.h"
#include "io/output_folder.h"
#include "io/run_manifest.h"
#include "report/csv_figures.h"
#include "report/html_report.h"
#include "report/render.h"

namespace hydroservo::cli {
namespace {

int Run(const std::string& dir, bool quiet) {
  if (!std::filesystem::is_directory(dir))
    throw std::invalid_argument(fmt::format("{}: not a folder of hydroservo output", dir));
  // Held while its tables are read and its figures written: no run replaces them meanwhile.
  const OutputFolder folder(dir, "plot");
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".csv") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ProgressLine progress("plot", quiet);
  std::vector<Figure> figures;
  for (std::size_t i = 0; i < files.size(); ++i) {
    progress.Count(static_cast<long>(i), static_cast<long>(files.size()), "CSV files read");
    // A run's signals as its run wrote them, or refused (CsvRowReader checks the manifest).
    if (auto f = FigureForCsvFile(files[i].string(), files[i].stem().string()))
      figures.push_back(*f);
  }
  if (figures.empty())
    throw std::invalid_argument(fmt::format(
        "{}: no signals or Bode CSV files to plot (from simulate, experiment, analyze --bode or "
        "identify)",
        dir));
  progress.Stage(fmt::format("drawing {} figure(s)", figures.size()));
  RunFiles out(folder.dir());
  const std::vector<std::string> svgs = RenderFigures(figures, out);
  progress.Clear();
  std::vector<ReportSection> sections;
  nlohmann::ordered_json tables = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < figures.size(); ++i) {
    sections.push_back({figures[i].name, "", {}, {svgs[i]}});
    tables.push_back(figures[i].name);
  }
  const std::string report = (std::filesystem::path(dir) / "report.html").string();
  out.Add("report.html").Write(HtmlReport("hydroservo: " + dir, sections));
  out.Commit({{"command", "plot"}, {"figures", tables}});
  fmt::print("hydroservo plot: {} figure(s) as SVG and PNG in {}, all in {}\n", figures.size(), dir,
             report);
  return 0;
}

}  // namespace

void AddPlotCommand(CLI::App& app, int& exit_code) {
  auto dir = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "plot", "plot the signals and Bode CSV files of a folder (SVG, PNG and an HTML report)");
  cmd->add_option("dir", *dir, "folder written by simulate, experiment, analyze or identify")
      ->required();
  AddQuietFlag(*cmd, *quiet);
  cmd->callback([dir, quiet, &exit_code] { exit_code = Run(*dir, *quiet); });
}

}  // namespace hydroservo::cli
