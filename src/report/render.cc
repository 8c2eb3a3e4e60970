#include "report/render.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {

std::vector<std::string> RenderFigures(const std::vector<Figure>& figures, const std::string& dir) {
  std::vector<std::string> svgs;
  for (const Figure& f : figures) {
    const std::filesystem::path stem = std::filesystem::path(dir) / f.name;
    const std::string svg_path = stem.string() + ".svg";
    RenderFigure(f, ImageFormat::kSvg, svg_path);
    RenderFigure(f, ImageFormat::kPng, stem.string() + ".png");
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
