// A root at z = 1 (a sampled integrator) told from roots crowding it: a new user's 2 kHz press,
// whose slow plant pole sampled at z = 0.99938 sat beside the loop's others, read "stable no" and
// "a pole at z = 1" while every pole lay inside the unit circle.

#include "linear/polynomial.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "linear/transfer_function.h"

namespace hydroservo {
namespace {

TEST(TransferFunction, ASampledIntegratorIsNotStableAndRootsCrowdingOneInsideAre) {
  // Four stable roots within 7e-4 of 1: their product at z = 1 is 1e-14 of the coefficients, as
  // small as rounding leaves a root at 1: stable, with a finite DC gain all the same.
  const std::vector<Complex> crowded{0.99938, 0.9995, Complex(0.9993, 2e-4),
                                     Complex(0.9993, -2e-4)};
  const Polynomial near = Polynomial::FromRoots(crowded);
  const TransferFunction closed(Polynomial({1.0}), near, 5e-4);
  EXPECT_TRUE(closed.IsStable());
  EXPECT_TRUE(std::isfinite(closed.DcGain()));
  // Two integrators beside stable roots, expanded: at 1 only to rounding, and found there.
  const Polynomial type2 =
      Polynomial::FromRoots({0.9, Complex(0.8, 0.1), Complex(0.8, -0.1), 1.0, 1.0});
  EXPECT_TRUE(type2.VanishesAtOne());
  const TransferFunction open(Polynomial({1.0}), type2, 5e-4);
  EXPECT_FALSE(open.IsStable());
  EXPECT_TRUE(std::isinf(open.DcGain()));
  EXPECT_FALSE(Polynomial({1.0}).VanishesAtOne());  // a constant has no root
}

}  // namespace
}  // namespace hydroservo
