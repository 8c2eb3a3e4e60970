#pragma once
// The two-chamber single-rod cylinder behind a four-edge valve (DESIGN.md section 2b), as a Plant.

#include <array>
#include <optional>
#include <span>
#include <string_view>

#include "model/end_stop.h"
#include "model/external_force.h"
#include "model/friction.h"
#include "model/orifice.h"
#include "model/plant.h"
#include "model/spool_valve.h"
#include "model/two_chamber_parameters.h"

namespace hydroservo {

/// Gauge pressures, x from mid-stroke, chamber 1 the cap side (A1), chamber 2 the rod side (A2):
///
///     V1 = V01 + A1 (L/2 + x)            V2 = V02 + A2 (L/2 - x)
///     x' = v
///     m v' = A1 P1 - A2 P2 - F_f(v, P1, P2) - k x - F_ext(t, x, v) + F_stop(x, v)
///     P1' = (beta_e / V1) c(P1, q1) q1,  q1 = Q_PA - Q_AT - A1 v - C_i (P1 - P2) - C_e P1
///     P2' = (beta_e / V2) c(P2, q2) q2,  q2 = Q_PB - Q_BT + A2 v + C_i (P1 - P2) - C_e P2
///     spool x_v (states 4, 5): SpoolValve, with its inelastic stop as the witness
///
/// Each edge e passes Q = C_d w a_e sqrt(2/rho) r(dp), a_e = max(0, +-x_v + u_e) (PA and BT open
/// with x_v > 0, PB and AT with x_v < 0), r = RegularizedRoot with p_cr = transition_pressure_pa.
/// F_f is friction.h's law with the Coulomb level raised by f_p (max(P1, 0) + max(P2, 0)) (f_p =
/// seal_friction_n_per_pa, Simscape's Cylinder Friction form); F_stop is end_stop.h's contact.
///
/// The cavitation floor P_c (cavitation_pressure_pa): c = 1 while a chamber fills (q >= 0); while
/// it drains, c fades the bulk modulus as the oil turns to vapour, c = s^2 (3 - 2 s) with s = (P -
/// P_c) / kCavitationBandPa clamped to [0, 1]. So the drain slows smoothly to a stop at P_c and the
/// model never crosses the floor, with no event, no chattering (c's slope is 0 at both ends of the
/// band). An integrator's step may cross it, by its error; below the floor c is odd, c(-s) =
/// -c(s) (-1 from s = -1 down), so a crossing is pulled back to P_c and its error is seen. The
/// stiffness is no larger than 1.5 beta_e |q| / (V kCavitationBandPa); filling is never slowed,
/// so a chamber leaves the floor the moment its net inflow turns positive.
class TwoChamberPlant : public Plant {
 public:
  enum StateSlot {
    kPosition = 0,
    kVelocity = 1,
    kCapPressure = 2,
    kRodPressure = 3,
    kSpoolPosition = 4,
    kSpoolVelocity = 5,
  };
  static constexpr int kStateCount = 6;
  enum OutputSlot {
    kPistonForce = 0,  ///< A1 P1 - A2 P2
    kExternalForceOutput = 1,
    kLoadPressure = 2,  ///< P1 - P2
    kFlowPA = 3,
    kFlowAT = 4,
    kFlowPB = 5,
    kFlowBT = 6,
    kFrictionForce = 7,  ///< F_f(v, P1, P2), opposing the motion
    kEndStopForce = 8,   ///< F_stop(x, v), positive pushing toward extension
  };
  /// The width (Pa) above the cavitation floor over which a draining chamber's bulk modulus fades.
  static constexpr double kCavitationBandPa = 5e4;

  /// @throws std::invalid_argument when a parameter or the external force violates its rule.
  explicit TwoChamberPlant(const TwoChamberParameters& parameters,
                           ExternalForces external_force = {});

  const TwoChamberParameters& parameters() const { return p_; }

  std::string_view kind() const override { return "two_chamber"; }
  std::span<const StateInfo> states() const override { return states_; }
  std::span<const OutputInfo> outputs() const override;

  void Derivatives(double t_s, const StateVector& x, double command_v, PlantMode mode,
                   StateVector& dxdt) const override;
  double Output(int output, double t_s, const StateVector& x, PlantMode mode) const override;
  PlantRanges ranges() const override {
    return {p_.half_stroke_m, p_.supply_pressure_pa, p_.max_command_v, p_.max_spool_position_m};
  }
  void ShiftDerivativeForCommand(StateVector& dxdt, double old_v, double new_v,
                                 PlantMode mode) const override;

  std::span<const WitnessInfo> witnesses(PlantMode mode) const override;
  double WitnessValue(int witness, const StateVector& x, double command_v,
                      PlantMode mode) const override;
  double WitnessRate(int witness, const StateVector& x, PlantMode mode) const override;
  PlantMode Reset(int witness, StateVector& x, PlantMode mode) const override;
  PlantMode InitialMode(StateVector& x) const override;
  const SpoolValve* spool() const override { return &spool_; }
  /// The end stops, then each external force term's contact.
  int kink_count() const override { return 1 + static_cast<int>(force_.terms.size()); }
  double KinkValue(int kink, const StateVector& x) const override {
    return kink == 0 ? EndStopContact(end_stop_, x[kPosition], x[kVelocity])
                     : force_.terms[static_cast<std::size_t>(kink - 1)].Contact(x[kPosition],
                                                                                x[kVelocity]);
  }
  bool time_varying() const override { return force_.time_varying(); }

  PlantJacobian Linearize(double t_s, const StateVector& x, double command_v) const override;
  void RemoveFrictionSmoothing(PlantJacobian& j, const StateVector& x) const override;

  /// A chamber pressure below the floor by more than a margin of 5 % of P_s, or above 2 P_s; a
  /// chamber squeezed below half its dead volume (the piston far beyond its end stop).
  std::optional<StateProblem> CheckState(const StateVector& x) const override;
  void ValidateInitialState(const StateVector& x) const override;

  /// The four edges' flows (m^3/s), each positive in its named direction (P to A, A to T, ...).
  template <class T>
  struct EdgeFlows {
    T pa, at, pb, bt;
  };
  /// The edge flows at spool opening spool_m (the opening the flow sees, SpoolValve::Opening).
  template <class T>
  EdgeFlows<T> Flows(const T& spool_m, const T& cap_pa, const T& rod_pa) const {
    return Flows(spool_m, cap_pa, rod_pa, T(p_.supply_pressure_pa));
  }
  /// The same with the P port at supply_pa (a supply unit's p_s).
  template <class T>
  EdgeFlows<T> Flows(const T& spool_m, const T& cap_pa, const T& rod_pa, const T& supply_pa) const {
    return {EdgeFlow<T>(spool_m + p_.lap_pa_m, supply_pa - cap_pa),
            EdgeFlow<T>(-spool_m + p_.lap_at_m, cap_pa - p_.tank_pressure_pa),
            EdgeFlow<T>(-spool_m + p_.lap_pb_m, supply_pa - rod_pa),
            EdgeFlow<T>(spool_m + p_.lap_bt_m, rod_pa - p_.tank_pressure_pa)};
  }

  /// The right-hand side of the class comment fed at supply pressure supply_pa, for double and
  /// AutoDiff; returns the flow the valve draws from its P port, Q_PA + Q_PB: the same edge
  /// flows the chambers receive, so a supply unit's oil is conserved to round-off.
  template <class T>
  T RhsAtSupply(double t_s, const T* x, const T& command_v, PlantMode mode, const T& supply_pa,
                T* dxdt) const;
  PowerTerms Powers(double t_s, const StateVector& x, PlantMode mode) const override {
    return PowersAtSupply(t_s, x, mode, p_.supply_pressure_pa);
  }
  /// The power terms with the P port at supply_pa; kSupplyPower is what the valve draws from P,
  /// (p_s - P_t) (Q_PA + Q_PB).
  PowerTerms PowersAtSupply(double t_s, const StateVector& x, PlantMode mode,
                            double supply_pa) const;
  StoredEnergies Stored(const StateVector& x) const override;
  /// Output `output` at supply pressure supply_pa.
  double OutputAtSupply(int output, double t_s, const StateVector& x, PlantMode mode,
                        double supply_pa) const;

 private:
  /// One edge: C_d w sqrt(2/rho) max(0, opening) r(dp); a closed edge costs no root.
  template <class T>
  T EdgeFlow(const T& opening_m, const T& drop_pa) const {
    if (opening_m <= 0.0) return T(0.0);
    return orifice_gain_ * opening_m * RegularizedRoot(drop_pa, p_cr2_);
  }

  /// Multiplies a chamber's pressure rate by the cavitation factor c of the class comment.
  template <class T>
  void FadeForCavitation(const T& pressure_pa, const T& net_inflow_m3_s, T& rate_pa_s) const {
    if (net_inflow_m3_s >= 0.0 || pressure_pa >= fade_top_pa_) return;
    const T s = (pressure_pa - p_.cavitation_pressure_pa) * (1.0 / kCavitationBandPa);
    if (s <= -1.0) {
      rate_pa_s = -rate_pa_s;
      return;
    }
    // Below the floor c is odd, c(-s) = -c(s): a step that overshot is pulled back, so an
    // explicit step's error estimate sees the overshoot (with c = 0 there it was absorbed, and
    // dopri5 left a chamber 10 kPa under the floor at an estimate of 30 Pa).
    if (s < 0.0) {
      rate_pa_s *= -s * s * (3.0 + 2.0 * s);
      return;
    }
    rate_pa_s *= s * s * (3.0 - 2.0 * s);
  }

  /// F_f(v, P1, P2) of the class comment: friction.h's law, the seals' level loaded by pressure.
  template <class T>
  T Friction(const T& velocity_m_s, const T& cap_pa, const T& rod_pa) const;

  TwoChamberParameters p_;
  ExternalForces force_;
  SpoolValve spool_;
  FrictionLaw friction_;
  FrictionLaw seal_direction_;  // a unit Coulomb level alone: tanh(v / v_s), the seals' direction
  EndStopLaw end_stop_;
  std::array<StateInfo, kStateCount> states_;
  double orifice_gain_;  // C_d w sqrt(2/rho)
  double p_cr2_;         // p_cr^2
  double inv_mass_;
  double cap_volume_mid_m3_;  // V01 + A1 L/2: V1 = this + A1 x
  double rod_volume_mid_m3_;  // V02 + A2 L/2: V2 = this - A2 x
  double fade_top_pa_;        // P_c + kCavitationBandPa
};

}  // namespace hydroservo
