// Figure files are complete or refused: a PNG cut anywhere after its header, an SVG cut before
// its closing tag.

#include "report/figure_files.h"

#include <string>

#include <gtest/gtest.h>

namespace hydroservo {
namespace {

// The smallest PNG: the signature, a 1x1 grey IHDR, one IDAT and IEND, CRCs as zlib computes
// them (python3 -c 'import zlib, struct; ...').
const std::string kPng(
    "\x89PNG\r\n\x1a\n"
    "\0\0\0\x0dIHDR\0\0\0\x01\0\0\0\x01\x08\0\0\0\0\x3a\x7e\x9b\x55"
    "\0\0\0\x0aIDAT\x78\x9c\x63\x60\0\0\0\x02\0\x01\x48\xaf\xa4\x71"
    "\0\0\0\0IEND\xae\x42\x60\x82",
    67);

TEST(FigureFiles, ACompletePngIsAccepted) { EXPECT_TRUE(IsCompletePng(kPng)); }

TEST(FigureFiles, APngCutAnywhereAfterItsHeaderIsRefused) {
  for (std::size_t n = 0; n < kPng.size(); ++n)
    EXPECT_FALSE(IsCompletePng(kPng.substr(0, n))) << n << " bytes";
}

TEST(FigureFiles, AnSvgMustCloseItsElement) {
  const std::string svg = "<?xml version=\"1.0\"?>\n<svg width=\"900\">\n<g/>\n</svg>\n\n";
  EXPECT_TRUE(IsCompleteSvg(svg));
  for (std::size_t n = 0; n < svg.find("</svg>") + 6; ++n)
    EXPECT_FALSE(IsCompleteSvg(svg.substr(0, n))) << n << " bytes";
  EXPECT_FALSE(IsCompleteSvg("</svg>"));
}

}  // namespace
}  // namespace hydroservo
