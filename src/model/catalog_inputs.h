#pragma once
// A valve's and a cylinder's datasheet values (issue 27 section 2), which a `[plant]` table may
// give instead of the model's keys: the rated flow at the rated drop instead of the area
// gradient, the bandwidth in Hz instead of the natural frequency, bore, rod and stroke instead of
// areas and half stroke. Each plant kind's descriptor lists the ones it takes (CatalogKeys) and
// turns them into its parameters (ApplyCatalog).

#include <optional>
#include <span>
#include <string_view>

namespace hydroservo {

/// The catalog values a file gave; nullopt: the model's key (or its default) holds.
struct CatalogInputs {
  std::optional<double> rated_flow_m3_per_s;     ///< Q_N at full command
  std::optional<double> rated_pressure_drop_pa;  ///< dp_N across both metering edges (P-A + B-T)
  std::optional<double> valve_bandwidth_hz;      ///< f_90, where the spool lags the command 90 deg
  std::optional<double> bore_m;                  ///< D, the piston's diameter
  std::optional<double> rod_diameter_m;          ///< d
  std::optional<double> stroke_m;                ///< L, end stop to end stop

  bool empty() const {
    return !rated_flow_m3_per_s && !rated_pressure_drop_pa && !valve_bandwidth_hz && !bore_m &&
           !rod_diameter_m && !stroke_m;
  }
};

/// The catalogs' rated drop when a file gives a rated flow alone: 70 bar, 35 bar per edge.
inline constexpr double kDefaultRatedPressureDropPa = 7e6;

/// One catalog key: the model key it stands for (a file gives one of the two, never both) and,
/// when it only qualifies another catalog key, that key (`rated_pressure_drop_pa` qualifies
/// `rated_flow_m3_per_s`).
struct CatalogKey {
  std::string_view key;
  std::string_view unit;
  std::string_view description;
  std::optional<double> CatalogInputs::*member;
  std::string_view replaces;  ///< the model key
  std::string_view needs;     ///< the catalog key this one needs, empty when none
};

/// The valve's catalog keys, the same for every kind: area_gradient_m and
/// valve_natural_frequency_rad_s.
std::span<const CatalogKey> ValveCatalogKeys();

/// w from the rated flow: at full opening x_v,max the valve passes Q_N when the drop across its
/// two metering edges is dp_N, Q_N = C_d w x_v,max sqrt(2/rho) r_edge, where r_edge is the
/// plant's regularized root over what one edge drops (`root_of_rated_drop`, sqrt(dp_N / 2) for
/// a two-chamber edge away from p_cr).
double AreaGradientForRatedFlow(double rated_flow_m3_per_s, double discharge_coefficient,
                                double density_kg_m3, double max_spool_position_m,
                                double root_of_rated_drop);

/// w_e from f_90: the spool x_v'' + 2 zeta w_e x_v' + w_e^2 x_v = w_e^2 k_u u lags the command
/// by exactly 90 deg at w = w_e whatever zeta, so w_e = 2 pi f_90.
double NaturalFrequencyForBandwidth(double valve_bandwidth_hz);

/// pi d^2 / 4.
double CircleAreaM2(double diameter_m);

}  // namespace hydroservo
