#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "report/html_report.h"
#include "report/plot.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;

TEST(Plot, ScriptCarriesTheDataLabelsAndUnits) {
  Figure f{"demo",
           {{"a \"quoted\" title",
             "time (s)",
             "position (mm)",
             {{"measured", {0.0, 1.0}, {2.0, 3.0}, true, false}},
             true}}};
  const std::string s = GnuplotScript(f, ImageFormat::kSvg, "/tmp/x.svg");
  EXPECT_THAT(s, HasSubstr("set terminal svg"));
  EXPECT_THAT(s, HasSubstr("set title \"a \\\"quoted\\\" title\""));
  EXPECT_THAT(s, HasSubstr("set xlabel \"time (s)\""));
  EXPECT_THAT(s, HasSubstr("set logscale x"));
  EXPECT_THAT(s, HasSubstr("$d0 << EOD\n0 2\n1 3\nEOD"));
  EXPECT_THAT(s, HasSubstr("with points"));
  EXPECT_THAT(s, HasSubstr("title \"measured\""));
}

TEST(HtmlReport, IsSelfContainedAndEscapesText) {
  const std::string svg =
      "<?xml version=\"1.0\"?>\n<!DOCTYPE svg>\n<svg width=\"10\"><path d=\"M0 0\"/></svg>";
  const std::string h = HtmlReport("a < b", {{"s", "x & y", {{"t", {"k"}, {{"<1>"}}}}, {svg}}});
  EXPECT_THAT(h, HasSubstr("<title>a &lt; b</title>"));
  EXPECT_THAT(h, HasSubstr("<p>x &amp; y</p>"));
  EXPECT_THAT(h, HasSubstr("<td>&lt;1&gt;</td>"));
  EXPECT_THAT(h, HasSubstr("<figure class=\"plot\" id=\"plot-0\">\n<svg width=\"10\">"));
  EXPECT_EQ(h.find("<?xml"), std::string::npos);
  EXPECT_EQ(h.find("http"), std::string::npos);  // nothing to fetch
}

}  // namespace
}  // namespace hydroservo
