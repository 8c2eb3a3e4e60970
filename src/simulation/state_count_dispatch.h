#pragma once
// A stepper sized at compile time to the run's state count, chosen at run time: its loops over
// the integrated states then have a bound the compiler knows (unrolled, no tail), and none runs
// over the whole capacity.

#include <cstddef>
#include <memory>

#include "model/plant.h"
#include "simulation/stepper.h"

namespace hydroservo {

/// A SizedStepper<state_count> built from args. A plain recursive function template (clang 14
/// crashes on lambdas over an index pack inside a template).
/// @pre 1 <= state_count <= kMaxStates (a larger count gets SizedStepper<kMaxStates>).
template <template <std::size_t> class SizedStepper, std::size_t N = 1, class... Args>
std::unique_ptr<Stepper> MakeForStateCount(std::size_t state_count, const Args&... args) {
  if constexpr (N == kMaxStates) {
    return std::make_unique<SizedStepper<N>>(args...);
  } else {
    if (state_count <= N) return std::make_unique<SizedStepper<N>>(args...);
    return MakeForStateCount<SizedStepper, N + 1>(state_count, args...);
  }
}

}  // namespace hydroservo
