#pragma once
// Figure files checked before they replace the ones of an earlier run: a full disk or a killed
// gnuplot leaves a PNG with a valid header and no end, or an SVG cut mid-element.

#include <string_view>

namespace hydroservo {

/// Starts with the PNG signature and ends with the IEND chunk.
bool IsCompletePng(std::string_view bytes);
/// Holds an <svg element and ends (trailing white space aside) with "</svg>".
bool IsCompleteSvg(std::string_view text);

}  // namespace hydroservo
