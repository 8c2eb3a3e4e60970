#pragma once
// The state-variable filter of continuous-time identification (Young's SRIVC, MATLAB's tfest with
// arbitrary inputs): a sampled signal through 1/F(s), with its derivatives up to the filter's
// order, exactly for a signal held or linear between samples.

#include <vector>

#include "linear/polynomial.h"

namespace hydroservo {

/// How the signal runs between its samples: held (a command from a DAC, as the output-error fit
/// simulates it) or linear (a measured, continuous signal).
enum class Hold { kZero, kFirst };

/// s^k / F(s) applied to x from rest (k = 0..n, n = deg F, F stable), one sample at a time: a
/// caller uses each sample's row once (SRIVC's normal equations) and need not store the record's
/// n + 1 columns. Time is in the units F's coefficients are in (a scaled time keeps the columns
/// comparable).
class FilterRecursion {
 public:
  /// @pre F stable (so nonzero leading coefficient); dt > 0.
  FilterRecursion(double dt, const Polynomial& filter, Hold hold);
  /// s^k / F(s) x at the current sample, k = 0..n, into out[0..n]; x is the current sample.
  void Row(double x, double* out) const;
  /// To the next sample: x the current sample, x_next the next (read by the first-order hold).
  void Advance(double x, double x_next);

 private:
  double lead_;
  Hold hold_;
  // Row-major: at a few states Eigen's dynamic-size products cost more in dispatch than in
  // arithmetic, and a record has 1e5 samples.
  std::vector<double> phi_, gamma_sample_, gamma_ramp_, last_row_, z_, next_;
};

}  // namespace hydroservo
