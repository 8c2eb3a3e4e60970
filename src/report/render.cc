#include "report/render.h"

#include <unistd.h>

#include <sys/wait.h>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "io/atomic_file.h"
#include "io/whole_file.h"
#include "report/child_process.h"
#include "report/figure_files.h"

namespace hydroservo {
namespace {

constexpr const char* kFigureMark = "hydroservo figure ";

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using TempFile = std::unique_ptr<std::FILE, FileCloser>;

TempFile NewTempFile() {
  TempFile f(std::tmpfile());
  if (!f)
    throw std::runtime_error(
        fmt::format("figures: cannot create a temporary file: {}", std::strerror(errno)));
  return f;
}

std::string ReadAll(std::FILE* f) {
  std::rewind(f);
  std::string text;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, f)) > 0;) text.append(buffer, n);
  return text;
}

// Gnuplot's messages, each line after a figure mark prefixed with that figure; the figure of the
// last mark, the one gnuplot was drawing when it stopped.
std::string Attributed(const std::string& messages, std::string& figure) {
  std::istringstream in(messages);
  std::string out;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(kFigureMark, 0) == 0) {
      figure = line.substr(std::strlen(kFigureMark));
      continue;
    }
    if (!line.empty()) out += fmt::format("gnuplot (figure {}): {}\n", figure, line);
  }
  return out;
}

// A hidden folder in the figures' folder, removed with all it holds, the script included,
// however the rendering ends; named as a temporary, so that the next run into the folder removes
// it if this process is killed (io/output_folder.h).
class StagingFolder {
 public:
  explicit StagingFolder(const std::filesystem::path& dir)
      : path_(CreateTemporaryFolder(dir / ".hydroservo-figures")) {}
  ~StagingFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// What gnuplot left of a figure's file: none when it stopped before it.
std::string FigureBytes(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec) ? ReadWholeFile(path) : std::string();
}

// Runs gnuplot on the script, given as a file: gnuplot reads its stdin unbuffered, one system
// call per byte, but a script file through stdio's buffer. Its stdout and stderr go to a temporary
// file, so that neither side waits on a full pipe.
void RunGnuplot(const std::string& script, const std::filesystem::path& script_path) {
  {
    std::ofstream out(script_path, std::ios::binary);
    out << script;
    out.flush();
    if (!out)
      throw std::runtime_error(fmt::format("figures: cannot write the gnuplot script {}: {}",
                                           script_path.string(), std::strerror(errno)));
  }
  TempFile output = NewTempFile();
  int status = 0;
  try {
    status = RunChild({"gnuplot", script_path.string()}, fileno(output.get()));
  } catch (const InterruptedBySignal&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(
        fmt::format("figures: {}; scripts/setup.sh installs gnuplot-nox", e.what()));
  }
  std::string figure = "(before the first)";
  const std::string messages = Attributed(ReadAll(output.get()), figure);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(fmt::format(
        "figure {}: gnuplot failed ({}):\n{}", figure,
        WIFEXITED(status)
            ? fmt::format("exit code {}", WEXITSTATUS(status))
            : fmt::format("killed by signal {}", WIFSIGNALED(status) ? WTERMSIG(status) : 0),
        messages));
  std::fputs(messages.c_str(), stderr);
}

}  // namespace

std::vector<std::string> RenderFigures(const std::vector<Figure>& figures, RunFiles& files) {
  if (figures.empty()) return {};
  const std::filesystem::path& dir = files.dir();
  const StagingFolder staging(dir);
  RunGnuplot(GnuplotScript(figures, staging.path().string()), staging.path() / "figures.gp");
  // Every file checked before any joins the run's files.
  std::vector<std::string> svgs, pngs;
  for (const Figure& f : figures) {
    const std::filesystem::path stem = staging.path() / f.name;
    std::string svg = FigureBytes(stem.string() + ".svg");
    if (!IsCompleteSvg(svg))
      throw std::runtime_error(fmt::format(
          "{}.svg: gnuplot wrote {} bytes and no end of the figure (a full disk?); the earlier "
          "figures are kept",
          (dir / f.name).string(), svg.size()));
    std::string png = FigureBytes(stem.string() + ".png");
    if (!IsCompletePng(png))
      throw std::runtime_error(fmt::format(
          "{}.png: gnuplot wrote {} bytes and no end of the image (a full disk?); the earlier "
          "figures are kept",
          (dir / f.name).string(), png.size()));
    svgs.push_back(std::move(svg));
    pngs.push_back(std::move(png));
  }
  for (std::size_t i = 0; i < figures.size(); ++i) {
    files.Add(figures[i].name + ".svg").Write(svgs[i]);
    files.Add(figures[i].name + ".png").Write(pngs[i]);
  }
  return svgs;
}

}  // namespace hydroservo
