#pragma once
// Matrices and vectors over the integrated states, inline up to kMaxStates: no heap allocation
// per step.

#include <Eigen/Core>

#include "model/plant.h"

namespace hydroservo {

inline constexpr int kMaxStatesInt = static_cast<int>(kMaxStates);
using SmallMatrix =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxStatesInt, kMaxStatesInt>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxStatesInt, 1>;

}  // namespace hydroservo
