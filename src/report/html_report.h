#pragma once
// One self-contained HTML page: tables and the figures' SVG inline, nothing fetched, so it opens
// offline in any browser.

#include <string>
#include <vector>

namespace hydroservo {

struct Table {
  std::string caption;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

struct ReportSection {
  std::string title;
  std::string text;  ///< a paragraph, plain text
  std::vector<Table> tables;
  std::vector<std::string> svg;  ///< figures, as SVG documents
};

/// The page. Each figure sits in <figure class="plot" id="plot-N">; a small inline script writes
/// its rendered width and height into data-rendered-width / -height, which the browser test reads.
std::string HtmlReport(const std::string& title, const std::vector<ReportSection>& sections);

}  // namespace hydroservo
