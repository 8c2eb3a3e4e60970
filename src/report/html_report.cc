#include "report/html_report.h"

#include <fmt/format.h>

namespace hydroservo {
namespace {

std::string Escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// The SVG without its XML prolog and doctype, which cannot stand inside HTML.
std::string InlineSvg(const std::string& svg) {
  const auto start = svg.find("<svg");
  return start == std::string::npos ? svg : svg.substr(start);
}

}  // namespace

std::string HtmlReport(const std::string& title, const std::vector<ReportSection>& sections) {
  std::string h = fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n"
      "<style>\nbody {{ font-family: sans-serif; max-width: 1000px; margin: 2em auto; color: #222; "
      "}}\n"
      "table {{ border-collapse: collapse; margin: 1em 0; }}\n"
      "td, th {{ border: 1px solid #ccc; padding: 0.3em 0.6em; text-align: left; }}\n"
      "th {{ background: #f0f0f0; }}\nfigure.plot {{ margin: 1em 0; }}\n</style>\n</head>\n"
      "<body>\n<h1>{}</h1>\n",
      Escape(title), Escape(title));
  int figure = 0;
  for (const ReportSection& s : sections) {
    h += fmt::format("<h2>{}</h2>\n", Escape(s.title));
    if (!s.text.empty()) h += fmt::format("<p>{}</p>\n", Escape(s.text));
    for (const Table& t : s.tables) {
      h += fmt::format("<table>\n<caption>{}</caption>\n<tr>", Escape(t.caption));
      for (const auto& c : t.header) h += fmt::format("<th>{}</th>", Escape(c));
      h += "</tr>\n";
      for (const auto& row : t.rows) {
        h += "<tr>";
        for (const auto& c : row) h += fmt::format("<td>{}</td>", Escape(c));
        h += "</tr>\n";
      }
      h += "</table>\n";
    }
    for (const std::string& svg : s.svg)
      h += fmt::format("<figure class=\"plot\" id=\"plot-{}\">\n{}\n</figure>\n", figure++,
                       InlineSvg(svg));
  }
  h += "<script>\nfor (const f of document.querySelectorAll('figure.plot')) {\n"
       "  const r = f.getBoundingClientRect();\n"
       "  f.dataset.renderedWidth = Math.round(r.width);\n"
       "  f.dataset.renderedHeight = Math.round(r.height);\n"
       "  f.dataset.paths = f.querySelectorAll('path, polyline').length;\n}\n</script>\n";
  h += "</body>\n</html>\n";
  return h;
}

}  // namespace hydroservo
