#pragma once
// Quantities derived from the two-chamber plant's parameters (DESIGN.md section 2b).

#include "model/two_chamber_parameters.h"

namespace hydroservo {

/// w_h(x) (rad/s): sqrt((beta_e / m) (A1^2 / V1(x) + A2^2 / V2(x))), the oil springs of both
/// chambers against the moving mass, at piston position x from mid-stroke.
double HydraulicFrequencyRadS(const TwoChamberParameters& p, double position_m);

struct TwoChamberDerived {
  double mid_stroke_frequency_rad_s;  ///< w_h(0)
  /// The minimum of w_h over the stroke and where it is: w_h^2 is convex in x, its stationary
  /// point V2 / V1 = (A2 / A1)^(3/2) is solved in closed form and clamped to the stroke.
  double min_frequency_rad_s;
  double min_frequency_position_m;
  /// The steady speeds (m/s, both positive) with the spool at its stop and no load: from
  /// C_d w a sqrt(2 dp / rho) through each open edge (a = x_v,max + that edge's lap), the chamber
  /// flows A v and A1 P1 = A2 P2, neglecting the orifice's laminar regularization, the leakage
  /// and the friction: v = C_d w sqrt(2/rho) sqrt((A1 P_s - A2 P_t) / (A1^3/a_PA^2 + A2^3/a_BT^2))
  /// extending, and the same with 1 <-> 2 and the edges PB, AT retracting (0 when P_t A1 >= P_s
  /// A2).
  double extend_speed_m_s;
  double retract_speed_m_s;
  /// The stall forces (N) of a valve without leakage: A1 P_s - A2 P_t pushing, A2 P_s - A1 P_t
  /// pulling. SolveBlockedChambers gives what the leakage lets the chambers reach.
  double extend_stall_force_n;
  double retract_stall_force_n;
};

TwoChamberDerived DeriveTwoChamber(const TwoChamberParameters& p);

/// The pressures a blocked piston (v = 0) settles at with the spool held at spool_position_m:
/// each chamber's net inflow (edges, internal and external leakage; the model's regularized
/// orifice) is 0, or the chamber rests at the cavitation floor or at P_s.
struct BlockedChambers {
  double cap_pressure_pa;
  double rod_pressure_pa;
  double piston_force_n;    ///< A1 P1 - A2 P2
  double supply_flow_m3_s;  ///< Q_PA + Q_PB drawn from the supply
};

/// Solves the two balances nested, each by bracketing on [P_c, P_s] and TOMS 748: a chamber's net
/// inflow falls as its own pressure rises, and the rod chamber's balance for a given cap pressure
/// leaves the cap chamber's net inflow still falling, so each root is unique.
/// @throws std::invalid_argument when a parameter violates its rule, |spool_position_m| >
///         x_v,max, or a chamber is sealed (no open edge and no leakage: its pressure is
///         undetermined).
BlockedChambers SolveBlockedChambers(const TwoChamberParameters& p, double spool_position_m);

/// The null leakage (m^3/s): the supply flow of a centred spool against a blocked piston, 0 when no
/// edge is open at x_v = 0 (an underlapped pair passes 2 C_d w u sqrt(2 (P_s - P) / rho)).
double NullLeakageFlow(const TwoChamberParameters& p);

}  // namespace hydroservo
