#pragma once

namespace hydroservo {

/// Illinois (modified regula falsi) root of g on [a, b] with g(a) > 0 >= g(b): where a witness
/// crosses zero within a step, for both integrators.
template <class G>
double LocateRoot(G g, double a, double ga, double b, double gb, double time_tolerance_s) {
  int side = 0;
  for (int i = 0; i < 100 && b - a > time_tolerance_s; ++i) {
    const double c = (a * gb - b * ga) / (gb - ga);
    const double gc = g(c);
    if (gc > 0.0) {
      a = c, ga = gc;
      if (side == -1) gb *= 0.5;
      side = -1;
    } else {
      b = c, gb = gc;
      if (side == 1) ga *= 0.5;
      side = 1;
    }
    if (gc == 0.0) return c;
  }
  return b;
}

}  // namespace hydroservo
