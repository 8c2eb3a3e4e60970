#pragma once
// The regularized orifice root shared by every valve edge (DESIGN.md section 3).

#include <cmath>

namespace hydroservo {

/// sqrt(|dp|) with the sign of dp, regularized below p_cr: dp / (dp^2 + p_cr^2)^(1/4). Continuous
/// with a finite slope at dp = 0, as Simscape Fluids' laminar transition; `p_cr2_pa2` is p_cr^2.
/// Scalar-templated for automatic differentiation.
template <class T>
T RegularizedRoot(const T& drop_pa, double p_cr2_pa2) {
  using std::sqrt;
  // sqrt(sqrt(.)) = (.)^(1/4): two square roots are cheaper than pow.
  return drop_pa / sqrt(sqrt(drop_pa * drop_pa + p_cr2_pa2));
}

}  // namespace hydroservo
