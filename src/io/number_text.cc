#include "io/number_text.h"

#include <cmath>
#include <cstdlib>

namespace hydroservo {

// strtod, not std::stod (which throws on the ERANGE a subnormal raises too) nor std::from_chars
// (which refuses a subnormal as out of range).
bool ParseFiniteNumber(std::string_view text, std::string& scratch, double& value) {
  scratch.assign(text);
  if (scratch.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(scratch.c_str(), &end);
  if (end == scratch.c_str() || static_cast<std::size_t>(end - scratch.c_str()) != scratch.size() ||
      !std::isfinite(v))
    return false;
  value = v;
  return true;
}

bool ParseFiniteNumber(std::string_view text, double& value) {
  std::string scratch;
  return ParseFiniteNumber(text, scratch, value);
}

}  // namespace hydroservo
