#pragma once
// The linear models a tuned loop's margins are read on: the plant from the valve command to the
// loop's output (position, or the press's piston force), linearized where the loop works. The
// paper's plant has one model (at rest, eq. 10's 5 states); the single-rod two-chamber plant
// has two per point, extending and retracting, since its gains depend on the direction of
// motion (different areas, different metering edges).

#include <string>
#include <vector>

#include "linear/transfer_function.h"
#include "simulation/scenario.h"

namespace hydroservo {

/// One linearization: the plant G(s) (m/V or N/V) and where it was taken.
struct LoopModel {
  std::string label;  ///< "extending at x = -0.05 m", "at rest"
  TransferFunction plant{Polynomial({0.0}), Polynomial({1.0})};
};

/// The share of the full-opening speed (TwoChamberDerived) that each direction's steady motion
/// is taken at: slow enough to be the loop's small-signal motion near its target, fast enough
/// that the metering edges of that direction alone are open.
inline constexpr double kDirectionSpeedShare = 0.01;

/// Position loop: the paper's plant at rest (Linearize, analytic) and extending and retracting at
/// kDirectionSpeedShare of its no-load speed (its volumes do not depend on the position); the
/// two-chamber plant at each of `positions_m`, extending and retracting at kDirectionSpeedShare
/// of that direction's full-opening speed (FindSteadyMotion, LinearizePlant).
/// @throws std::invalid_argument as FindSteadyMotion, or for a plant with a spring (no free
///         integrator is needed here, but the two-chamber plant must have a steady motion).
std::vector<LoopModel> PositionLoopModels(const Scenario& s,
                                          const std::vector<double>& positions_m);

/// The press point: the piston where a workpiece ([external_force] kind = "workpiece") pushes
/// back press_force_n at rest, x_w + F / k_w; with other terms beside it (a tool's weight), the
/// point where their sum at rest is press_force_n.
/// @throws std::invalid_argument unless the plant is two-chamber with a workpiece and the
///         controller a press_cycle.
double PressPositionM(const Scenario& s);

/// Force loop of a press cycle: the two-chamber plant from the command to the piston force
/// A1 P1 - A2 P2 at the press point, pressing on (extending) and easing off (retracting) at
/// kDirectionSpeedShare of each direction's full-opening speed.
/// @throws std::invalid_argument as PressPositionM and FindSteadyMotion; std::runtime_error when
///         the transfer function loses digits against its state space.
std::vector<LoopModel> ForceLoopModels(const Scenario& s);

/// The low-frequency velocity gain K_v (m/s per V) of a position model K_v / s (...): lim s G(s).
/// @throws std::invalid_argument when G has no free integrator (a spring holds the piston).
double VelocityGain(const TransferFunction& position_per_volt);

}  // namespace hydroservo
