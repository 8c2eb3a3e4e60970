#include <algorithm>
#include <cmath>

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
             {{"measured", {1.0, 10.0}, {2.0, 3.0}, true}},
             true}}};
  const std::string s = GnuplotScript({f}, "/tmp");
  EXPECT_THAT(s, HasSubstr("print \"hydroservo figure demo\""));
  EXPECT_THAT(s, HasSubstr("set terminal svg"));
  EXPECT_THAT(s, HasSubstr("set output \"/tmp/demo.svg\""));
  EXPECT_THAT(s, HasSubstr("set terminal pngcairo"));
  EXPECT_THAT(s, HasSubstr("set output \"/tmp/demo.png\""));
  EXPECT_THAT(s, HasSubstr("set title \"a \\\"quoted\\\" title\""));
  EXPECT_THAT(s, HasSubstr("set xlabel \"time (s)\""));
  EXPECT_THAT(s, HasSubstr("set logscale x"));
  EXPECT_THAT(s, HasSubstr("$f0_0 << EOD\n1 2\n10 3\nEOD"));
  EXPECT_THAT(s, HasSubstr("with points"));
  EXPECT_THAT(s, HasSubstr("title \"measured\""));
  // The data once, drawn twice: SVG and PNG from one datablock.
  EXPECT_EQ(s.find("$f0_0 << EOD"), s.rfind("$f0_0 << EOD"));
}

TEST(Plot, TextIsLiteralButForSubscriptsAndSuperscripts) {
  EXPECT_EQ(GnuplotText("C_{tm}"), "\"C_{tm}\"");
  EXPECT_EQ(GnuplotText("m^{3}/s"), "\"m^{3}/s\"");
  // A key name: the underscore escaped for enhanced text (\_), the backslash doubled in quotes.
  EXPECT_EQ(GnuplotText("plant.mass_kg"), "\"plant.mass\\\\_kg\"");
  EXPECT_EQ(GnuplotText("x^2 & {a} @b ~c"), "\"x\\\\^2 \\\\& \\\\{a\\\\} \\\\@b \\\\~c\"");
  EXPECT_EQ(PlainText("leakage C_{tm} in m^{3}/(s Pa), plant.mass_kg"),
            "leakage C_tm in m^3/(s Pa), plant.mass_kg");
}

TEST(Plot, StackedPlotsShareTheirMarginsAndLongSeriesAreThinned) {
  PlotSeries a{"a curve with a long legend entry", {}, {}};
  for (int i = 0; i < 1000000; ++i) {
    a.x.push_back(1e-3 * i);
    a.y.push_back(std::sin(1e-3 * i));
  }
  Figure f{"two",
           {{"top", "t (s)", "y", {a}}, {"bottom", "t (s)", "u (V)", {{"u", {0, 1}, {0, 1}}}}}};
  const std::string s = GnuplotScript({f}, "/tmp");
  const std::size_t lines = static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
  EXPECT_LT(lines, 4u * 2 * kFigureWidthPx + 200);  // at most 4 points per column, 2 per pixel
  // Each plot of both images with the same margins: the right one holds the longest entry.
  std::size_t at = 0, count = 0;
  while ((at = s.find("set lmargin 12\nset rmargin 41\n", at)) != std::string::npos) ++count, ++at;
  EXPECT_EQ(count, 2u);  // once per image, before its multiplot
}

// A plot thinned while a long record is read draws the script the whole series draws: the points
// each pixel column shows are kept, and the range and extremes with them.
TEST(Plot, AThinnedPlotDrawsTheScriptOfTheWholeSeries) {
  PlotSeries reference{"reference", {}, {}, false, LineDash::kDashed}, position{"position", {}, {}};
  for (int i = 0; i < 200000; ++i) {
    const double t = 1e-4 * i;
    reference.x.push_back(t);
    reference.y.push_back(i % 50000 < 1000 ? std::nan("") : std::floor(t));
    position.x.push_back(t);
    position.y.push_back(std::sin(7.0 * t) + 0.01 * std::sin(1e3 * t));
  }
  Plot whole{"position", "time (s)", "position (mm)", {reference, position}, false};
  Plot thinned = whole;
  ThinToPixels(thinned);
  EXPECT_LT(thinned.series[0].x.size() + thinned.series[1].x.size(), 8u * 2 * kFigureWidthPx + 40);
  EXPECT_EQ(thinned.series[1].x.size(), thinned.series[1].y.size());
  EXPECT_EQ(GnuplotScript({Figure{"f", {thinned}}}, "/tmp"),
            GnuplotScript({Figure{"f", {whole}}}, "/tmp"));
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
