#include "linear/pole_placement.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {
namespace {

struct ThirdOrder {
  double b0, a2, a1, a0;
};

ThirdOrder Coefficients(const TransferFunction& plant) {
  const TransferFunction g = plant.Normalized();
  if (g.is_discrete() || g.den().degree() != 3 || g.num().degree() != 0)
    throw std::invalid_argument(
        "pole placement needs a continuous plant b0 / (s^3 + a2 s^2 + a1 s + a0), as eq. 11");
  return {g.num().coefficient(0), g.den().coefficient(2), g.den().coefficient(1),
          g.den().coefficient(0)};
}

Placement Finish(Placement p, const TransferFunction& plant) {
  const PidTransfer c{p.kp, p.ki, p.kd, 0.0};
  p.poles = Feedback(LoopTransfer(c, plant)).Poles();
  return p;
}

}  // namespace

Polynomial PidTransfer::Numerator() const {
  // Kp s (Tf s + 1) + Ki (Tf s + 1) + Kd s^2 over s (Tf s + 1); without Ki the s cancels.
  const Polynomial filter({tf_s, 1.0});
  if (ki == 0.0) return Polynomial({kp}) * filter + Polynomial({kd, 0.0});
  return Polynomial({kp, 0.0}) * filter + Polynomial({ki}) * filter + Polynomial({kd, 0.0, 0.0});
}

Polynomial PidTransfer::Denominator() const {
  const Polynomial filter({tf_s, 1.0});
  return ki == 0.0 ? filter : Polynomial({1.0, 0.0}) * filter;
}

TransferFunction LoopTransfer(const PidTransfer& c, const TransferFunction& plant) {
  return TransferFunction(c.Numerator() * plant.num(), c.Denominator() * plant.den(),
                          plant.sample_time_s());
}

namespace {

// The closed-loop characteristic polynomial is s^(3+i) + a2 s^(2+i) + (a1 + b0 Kd) s^(1+i)
// + (a0 + b0 Kp) s^i + b0 Ki with i = 1 for a PID and 0 for a PD: the gains fix every
// coefficient but the second, which stays a2.
Placement Place(const TransferFunction& plant, const std::vector<Complex>& poles, bool integral) {
  const ThirdOrder g = Coefficients(plant);
  const char* name = integral ? "PID" : "PD";
  const int shift = integral ? 1 : 0;
  Placement p;
  if (poles.size() != static_cast<std::size_t>(3 + shift)) {
    p.reason = fmt::format("a {} on a third-order plant places {} poles, not {}", name, 3 + shift,
                           poles.size());
    return p;
  }
  const Polynomial want = Polynomial::FromRoots(poles);
  const double second = want.coefficient(2 + shift);
  if (std::abs(second - g.a2) > 1e-9 * std::max(1.0, std::abs(g.a2))) {
    p.reason = fmt::format(
        "the {} cannot move the s^{} coefficient: the poles must sum to -a2 = {:g}, they sum to "
        "{:g}",
        name, 2 + shift, -g.a2, -second);
    return p;
  }
  p.reachable = true;
  p.kd = (want.coefficient(1 + shift) - g.a1) / g.b0;
  p.kp = (want.coefficient(shift) - g.a0) / g.b0;
  p.ki = integral ? want.coefficient(0) / g.b0 : 0.0;
  return Finish(p, plant);
}

}  // namespace

Placement PlacePd(const TransferFunction& plant, const std::vector<Complex>& poles) {
  return Place(plant, poles, false);
}

Placement PlacePd(const TransferFunction& plant, double zeta, double wn) {
  const ThirdOrder g = Coefficients(plant);
  const double third = -(g.a2 - 2.0 * zeta * wn);
  if (!(third < 0.0)) {
    Placement p;
    p.reason = fmt::format(
        "with zeta = {:g} and wn = {:g} rad/s the third pole lands at {:g} rad/s (it is "
        "-(a2 - 2 zeta wn)): not stable; ask for 2 zeta wn < a2 = {:g}",
        zeta, wn, third, g.a2);
    return p;
  }
  const double wd = wn * std::sqrt(std::max(0.0, 1.0 - zeta * zeta));
  const double re = -zeta * wn;
  std::vector<Complex> poles;
  if (zeta < 1.0) {
    poles = {{re, wd}, {re, -wd}, {third, 0.0}};
  } else {
    const double root = wn * std::sqrt(zeta * zeta - 1.0);
    poles = {{re + root, 0.0}, {re - root, 0.0}, {third, 0.0}};
  }
  return PlacePd(plant, poles);
}

Placement PlacePid(const TransferFunction& plant, const std::vector<Complex>& poles) {
  return Place(plant, poles, true);
}

}  // namespace hydroservo
