#include "report/render.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

extern char** environ;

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

// Runs gnuplot on the script, given as a file: gnuplot reads its stdin unbuffered, one system
// call per byte, but a script file through stdio's buffer. Its stdout and stderr go to a temporary
// file, so that neither side waits on a full pipe.
void RunGnuplot(const std::string& script) {
  char path[] = "/tmp/hydroservo-figures-XXXXXX.gp";
  const int fd = mkstemps(path, 3);
  if (fd < 0)
    throw std::runtime_error(
        fmt::format("figures: cannot create a temporary file: {}", std::strerror(errno)));
  const struct Unlink {
    const char* path;
    ~Unlink() { std::remove(path); }
  } unlink_script{path};
  std::FILE* file = fdopen(fd, "w");
  if (file == nullptr) ::close(fd);
  const TempFile input(file);
  if (!input || std::fwrite(script.data(), 1, script.size(), input.get()) != script.size() ||
      std::fflush(input.get()) != 0)
    throw std::runtime_error(fmt::format("figures: cannot write the gnuplot script {}", path));
  TempFile output = NewTempFile();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fileno(output.get()), STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fileno(output.get()), STDERR_FILENO);
  char name[] = "gnuplot";
  char* argv[] = {name, path, nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, name, &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawned != 0)
    throw std::runtime_error(
        fmt::format("figures: cannot run gnuplot ({}); scripts/setup.sh installs gnuplot-nox",
                    std::strerror(spawned)));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("figures: lost the gnuplot process");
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

std::vector<std::string> RenderFigures(const std::vector<Figure>& figures, const std::string& dir) {
  if (figures.empty()) return {};
  RunGnuplot(GnuplotScript(figures, dir));
  std::vector<std::string> svgs;
  for (const Figure& f : figures) {
    const std::string svg_path = (std::filesystem::path(dir) / f.name).string() + ".svg";
    std::ifstream in(svg_path);
    std::ostringstream text;
    text << in.rdbuf();
    if (text.str().empty())
      throw std::runtime_error(fmt::format("{}: gnuplot wrote nothing", svg_path));
    svgs.push_back(text.str());
  }
  return svgs;
}

}  // namespace hydroservo
