#pragma once
// The pump kinds' laws (DESIGN.md section 2c), scalar-templated for the linearization: a
// fixed-displacement or pressure-compensated pump behind a smooth check valve, a relief valve, the
// supply volume and an optional gas-charged accumulator, all on one node at the valve's P port,
// pressure p_s (gauge).

#include <cmath>
#include <functional>

#include "model/orifice.h"
#include "model/plant_kind.h"
#include "model/supply_options.h"

namespace hydroservo {

/// R(z) = 0 (z <= -e), (z + e)^2 / (4 e) (|z| < e), z (z >= e): a C1 ramp; K(z) = R(z) - R(z - 1)
/// is a C1 clamp to [0, 1], exact on [e, 1 - e], that opens the relief and bounds the
/// accumulator's oil volume without an event.
inline constexpr double kClampBlend = 0.01;

template <class T>
T SmoothRamp(const T& z) {
  constexpr double e = kClampBlend;
  if (z <= -e) return T(0.0);
  if (z >= e) return z;
  return (z + e) * (z + e) * (1.0 / (4.0 * e));
}
template <class T>
T SmoothRampSlope(const T& z) {
  constexpr double e = kClampBlend;
  if (z <= -e) return T(0.0);
  if (z >= e) return T(1.0);
  return (z + e) * (1.0 / (2.0 * e));
}
template <class T>
T SmoothClamp(const T& z) {
  return SmoothRamp(z) - SmoothRamp(T(z - 1.0));
}
template <class T>
T SmoothClampSlope(const T& z) {
  return SmoothRampSlope(z) - SmoothRampSlope(T(z - 1.0));
}

/// The supply node:
///
///     C(p_s) p_s' = Q_pump - Q_rv - Q_P - C_es (p_s - P_t)
///     C(p_s)      = V_s / beta_s + dV_L/dp (p_s)
///     Q_pump      = smax(eps D n / (2 pi) - C_lp (p_s - P_t)), smax(q) = (q + sqrt(q^2 + d^2)) /
///     2,
///                   d = 1e-3 D n / (2 pi): the outlet check valve, which never lets oil back
///     eps         = 1 for the fixed pump; with a compensator the displacement fraction,
///     eps*(p_s)   = 1 - K((p_s - p_set) / dp_c): full at p_set, zero at p_set + dp_c,
///     tau_c eps'  = eps*(p_s) - eps with a lag, else eps = eps*(p_s) (algebraic, no state),
///                   and Q_pump = eps D n / (2 pi) - C_lp (p_s - P_t) with no smax: the compensator
///                   regulates against its leakage (the case drain), which a check valve's
///                   smoothing d^2 / (4 |q|) > 0 would outgrow, creeping p_s up to the relief
///                   where nothing else draws (the valve shut, C_es = 0)
///     Q_rv        = K((p_c - p_crack) / dp_ov) K_rv r(p_s - P_t),
///                   K_rv = Q_rv,full / sqrt(p_crack + dp_ov - P_t)
///     tau_rv p_c' = p_s - p_c with a lag, else p_c = p_s
///     V_L(p)      = V_C K(V_L*(p) / V_C), V_C = V_T - V_dead,
///     V_L*(p)     = V_T (1 - ((p_0 + p_a) / (p + p_a))^(1/n)), p_a = 101325 Pa
///
/// The cracking pressure is gauge, as a relief valve's setting is read on a gauge, and K opens
/// from it (2c writes p - P_t - p_crack): K_rv's drop at full opening, p_crack + dp_ov - P_t, is
/// then the one the valve sees there. The states are p_s, then p_c when the relief lags, then eps
/// when the compensator lags. The flows' accessors take p_s and read the rest at its steady value
/// (p_c = p_s, eps = eps*(p_s)); the ...OfStates ones read the states.
class SupplyUnit {
 public:
  static constexpr double kAtmosphericPa = 101325.0;

  /// @pre `resolved` passed Validate and has no kFromPlant left.
  SupplyUnit(const PumpSupplyParameters& resolved, const SupplyPlantContext& plant);

  const PumpSupplyParameters& parameters() const { return p_; }
  double tank_pressure_pa() const { return tank_pa_; }
  int state_count() const { return 1 + (p_.has_relief_lag() ? 1 : 0) + (compensator_lag_ ? 1 : 0); }
  /// The displacement fraction's index among the supply's states, -1 when it is no state.
  int displacement_state() const { return compensator_lag_ ? state_count() - 1 : -1; }

  /// eps*(p_s): the displacement fraction the compensator sets at p_s, 1 without one.
  template <class T>
  T SteadyDisplacementFraction(const T& supply_pa) const {
    if (!p_.compensator) return T(1.0);
    return 1.0 - SmoothClamp(T((supply_pa - compensator_set_pa_) * inv_compensator_range_));
  }
  /// Q_pump at p_s with the displacement fraction eps.
  template <class T>
  T PumpFlow(const T& supply_pa, const T& fraction) const {
    using std::sqrt;
    const T q = fraction * theoretical_m3_s_ - p_.pump_leakage_m3_per_s_pa * (supply_pa - tank_pa_);
    if (p_.compensator) return q;
    return 0.5 * (q + sqrt(q * q + check_d2_));
  }
  /// Q_pump at p_s, the displacement at eps*(p_s).
  template <class T>
  T PumpFlow(const T& supply_pa) const {
    if (!p_.compensator) return PumpFlow(supply_pa, T(1.0));
    return PumpFlow(supply_pa, SteadyDisplacementFraction(supply_pa));
  }
  /// Q_rv at p_s with the opening read from p_c (p_s itself without a lag).
  template <class T>
  T ReliefFlow(const T& supply_pa, const T& control_pa) const {
    const T opening = SmoothClamp(T((control_pa - p_.relief_cracking_pressure_pa) * inv_override_));
    if (opening == 0.0) return T(0.0);
    return opening * relief_gain_ * RegularizedRoot(T(supply_pa - tank_pa_), p_cr2_);
  }
  template <class T>
  T LeakageFlow(const T& supply_pa) const {
    return p_.supply_leakage_m3_per_s_pa * (supply_pa - tank_pa_);
  }
  /// V_L*(p) / V_C, the unbounded oil volume over the usable one; -infinity at vacuum.
  template <class T>
  T UnboundedOilShare(const T& supply_pa) const {
    using std::pow;
    const T absolute_pa = supply_pa + kAtmosphericPa;
    if (absolute_pa <= 0.0) return T(-HUGE_VAL);
    return (p_.accumulator_volume_m3 / usable_m3_) *
           (1.0 - pow(T(precharge_absolute_pa_ / absolute_pa), inv_exponent_));
  }
  /// V_L(p_s), m^3; 0 without an accumulator.
  template <class T>
  T AccumulatorOilVolume(const T& supply_pa) const {
    if (!p_.has_accumulator()) return T(0.0);
    return usable_m3_ * SmoothClamp(UnboundedOilShare(supply_pa));
  }
  /// C(p_s), m^3/Pa.
  template <class T>
  T Capacitance(const T& supply_pa) const {
    using std::pow;
    T c = T(line_capacitance_);
    if (!p_.has_accumulator()) return c;
    const T z = UnboundedOilShare(supply_pa);
    const T slope = SmoothClampSlope(z);
    if (slope == 0.0) return c;
    const T absolute_pa = supply_pa + kAtmosphericPa;
    // dV_L*/dp = (V_T / n) (p_0a / p_a)^(1/n) / p_a
    const T dvdp = p_.accumulator_volume_m3 * inv_exponent_ *
                   pow(T(precharge_absolute_pa_ / absolute_pa), inv_exponent_) / absolute_pa;
    return c + slope * dvdp;
  }
  /// Q_pump and Q_rv at the supply's states s (p_s, then p_c and eps as state_count() has them).
  double PumpFlowOfStates(const double* s) const {
    return compensator_lag_ ? PumpFlow(s[0], s[displacement_state()]) : PumpFlow(s[0]);
  }
  double ReliefFlowOfStates(const double* s) const {
    return ReliefFlow(s[0], p_.has_relief_lag() ? s[1] : s[0]);
  }
  /// Q_pump - Q_rv - Q_P - C_es (p_s - P_t): the node's net inflow (m^3/s), the relief's opening
  /// read from control_pa, the pump's displacement fraction `fraction`.
  template <class T>
  T NetInflow(const T& supply_pa, const T& control_pa, const T& fraction,
              const T& draw_m3_s) const {
    return PumpFlow(supply_pa, fraction) - ReliefFlow(supply_pa, control_pa) - draw_m3_s -
           LeakageFlow(supply_pa);
  }
  /// The same at the steady displacement eps*(p_s).
  template <class T>
  T NetInflow(const T& supply_pa, const T& control_pa, const T& draw_m3_s) const {
    return PumpFlow(supply_pa) - ReliefFlow(supply_pa, control_pa) - draw_m3_s -
           LeakageFlow(supply_pa);
  }
  /// The supply states' derivatives for S = state_count() states: s and ds point at p_s (then
  /// p_c, then eps). S a constant, so that no access past a one-state supply is compiled.
  template <int S, class T>
  void Derivatives(const T* s, const T& draw_m3_s, T* ds) const {
    if constexpr (S == 1) {
      ds[0] = NetInflow(s[0], s[0], draw_m3_s) / Capacitance(s[0]);
    } else {
      const bool relief_lag = p_.has_relief_lag();
      const T control = relief_lag ? s[1] : s[0];
      const T fraction = compensator_lag_ ? s[S - 1] : SteadyDisplacementFraction(s[0]);
      ds[0] = NetInflow(s[0], control, fraction, draw_m3_s) / Capacitance(s[0]);
      if (relief_lag) ds[1] = (s[0] - s[1]) * (1.0 / p_.relief_time_constant_s);
      if (compensator_lag_)
        ds[S - 1] = (SteadyDisplacementFraction(s[0]) - s[S - 1]) * inv_compensator_tau_;
    }
  }
  void Derivatives(const double* s, double draw_m3_s, double* ds) const {
    switch (state_count()) {
      case 1:
        return Derivatives<1>(s, draw_m3_s, ds);
      case 2:
        return Derivatives<2>(s, draw_m3_s, ds);
      default:
        return Derivatives<3>(s, draw_m3_s, ds);
    }
  }

  /// The p_s where the node's net inflow vanishes, draw_at(p) being the valve's draw at p_s = p
  /// with the rest of the state held (the relief reading p_s): bisection, so any monotone draw
  /// converges to the last bit.
  /// @throws std::invalid_argument when the inflow stays positive up to 1e3 times p_crack.
  double StaticPressure(const std::function<double(double)>& draw_at) const;

  /// The energy the node holds at p_to beyond what it holds at p_from: int (p - P_t) C(p) dp
  /// (J), the oil's compression and the accumulator gas's, by Gauss-Legendre quadrature on 64
  /// panels between each pair of the clamp's corners, where C's slope jumps (C is smooth between
  /// them).
  double StoredEnergyChange(double p_from, double p_to) const;

 private:
  PumpSupplyParameters p_;
  double tank_pa_;
  double p_cr2_;
  double theoretical_m3_s_;
  double check_d2_;  // d^2 of the check valve's smooth max
  double inv_override_;
  double relief_gain_;       // K_rv
  double line_capacitance_;  // V_s / beta_s
  double usable_m3_;         // V_C = V_T - V_dead
  double precharge_absolute_pa_;
  double inv_exponent_;
  bool compensator_lag_;
  double compensator_set_pa_;     // p_set, 0 without a compensator
  double inv_compensator_range_;  // 1 / dp_c
  double inv_compensator_tau_;    // 1 / tau_c, 0 without a lag
};

/// `params`' rows of a pump supply: its keys as resolved (a default's source in its note), then
/// the theoretical flow and the pressure it stands at with the valve shut (the relief's, or the
/// compensator's balance with the leakage).
DerivedSection DescribeSupply(const SupplyOptions& supply, const SupplyPlantContext& plant);

}  // namespace hydroservo
