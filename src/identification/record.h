#pragma once
// One input-output record for identification: time, input and output samples.

#include <string>
#include <vector>

namespace hydroservo {

struct IoRecord {
  std::string name;  ///< the file it came from
  std::vector<double> t_s, u, y;
};

/// True when the samples are evenly spaced (to 1e-6 of the step).
bool IsUniform(const IoRecord& r);

}  // namespace hydroservo
