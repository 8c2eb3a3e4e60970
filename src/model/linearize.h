#pragma once
// The 5-state model linearized at an operating point, and its reduction to the paper's
// third-order form K w^2 / (s (s^2 + 2 d w s + w^2)) (eq. 10-11).

#include "linear/state_space.h"
#include "linear/transfer_function.h"
#include "model/parameters.h"

namespace hydroservo {

struct OperatingPoint {
  double spool_position_m = 0.0;
  double load_pressure_pa = 0.0;
  double velocity_m_s = 0.0;
};

struct Linearization {
  /// States as the plant's (x1..x5, deviations), input the valve command (V), output the position
  /// (m). The analytic Jacobian of LoadPressurePlant::Derivatives, regularized orifice included.
  StateSpace model;
  TransferFunction full{Polynomial({0.0}), Polynomial({1.0})};  ///< position / command, m/V
  /// P_L / command, Pa/V: the valve times c K_q (s^2 + (f/m) s + k/m) over the hydraulic
  /// denominator of `full` (with no spring the common factor s taken out of both).
  TransferFunction load_pressure{Polynomial({0.0}), Polynomial({1.0})};
  TransferFunction force{Polynomial({0.0}), Polynomial({1.0})};  ///< A P_L / command, N/V
  /// k_u K_v w_e^2 / (s (s^2 + 2 zeta w_e s + w_e^2)): the valve kept, the hydraulic-mechanical
  /// part replaced by its low-frequency gain K_v (velocity per spool metre).
  TransferFunction third_order{Polynomial({0.0}), Polynomial({1.0})};
  double velocity_gain_m_s_per_v = 0.0;    ///< K of the third-order form
  double flow_gain_m2_s = 0.0;             ///< K_q of the regularized orifice
  double flow_pressure_m3_per_s_pa = 0.0;  ///< K_c
  /// dF_f/dv of the friction law the tanh smooths (viscous and Stribeck while moving; the
  /// smoothing's own F_c / v_s at rest is left out: it is no damping)
  double friction_slope_n_s_per_m = 0.0;
  double hydraulic_natural_frequency_rad_s = 0.0;  ///< of the neglected pair
  double hydraulic_damping_ratio = 0.0;
  /// The reduction is fair when the neglected resonance lies well above the valve's: the ratio
  /// w_h / w_e, with a warning when it is below 3 or the plant has no free integrator.
  double separation = 0.0;
  bool third_order_fair = false;
};

/// @throws std::invalid_argument for invalid parameters or |P_L| >= P_s.
Linearization Linearize(const PlantParameters& p, const OperatingPoint& op);

/// The paper's identified model, eq. 11: 9272 / (s^3 + 205.5 s^2 + 10560 s). Units are not stated;
/// valve volts to centimetres is the reading that fits the reported speeds.
TransferFunction PaperEq11();

}  // namespace hydroservo
