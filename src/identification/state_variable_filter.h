#pragma once
// The state-variable filter of continuous-time identification (Young's SRIVC, MATLAB's tfest with
// arbitrary inputs): a sampled signal through 1/F(s), with its derivatives up to the filter's
// order, exactly for a signal held or linear between samples.

#include <vector>

#include <Eigen/Dense>

#include "linear/polynomial.h"

namespace hydroservo {

/// How the signal runs between its samples: held (a command from a DAC, as the output-error fit
/// simulates it) or linear (a measured, continuous signal).
enum class Hold { kZero, kFirst };

/// Column k (k = 0..n) holds s^k / F(s) applied to x from rest, n = deg F, F monic and stable.
/// Time is in the units F's coefficients are in (a scaled time keeps the columns comparable).
/// @pre x is uniformly sampled with step dt (in the same time unit).
Eigen::MatrixXd FilteredDerivatives(const std::vector<double>& x, double dt,
                                    const Polynomial& filter, Hold hold);

}  // namespace hydroservo
