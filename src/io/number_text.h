#pragma once
// A number read from text, the one way every reader does it: the whole text, a finite value.

#include <string>
#include <string_view>

namespace hydroservo {

/// Reads `text` whole as a finite number (strtod's syntax: "1e-3", " 2.5", "-0"); a subnormal
/// (5.6e-309) is finite and read, an overflow ("1e999"), "nan", "inf", an empty text or one with a
/// rest ("1.5 mm") is not. `scratch` holds the text for strtod, kept by the caller so that a long
/// column allocates once. No exception: a bad field in a long record costs no more than a good one.
/// @return false, `value` untouched, when the text is not a finite number.
bool ParseFiniteNumber(std::string_view text, std::string& scratch, double& value);

/// As above, with a scratch of its own.
bool ParseFiniteNumber(std::string_view text, double& value);

}  // namespace hydroservo
