#include "model/catalog_inputs.h"

#include <array>
#include <cmath>
#include <numbers>

namespace hydroservo {
namespace {

using C = CatalogInputs;

const auto kValveKeys = std::to_array<CatalogKey>({
    {"rated_flow_m3_per_s", "m^3/s", "rated flow Q_N at full command and the rated drop",
     &C::rated_flow_m3_per_s, "area_gradient_m", ""},
    {"rated_pressure_drop_pa", "Pa",
     "rated drop dp_N across both metering edges (70 bar: 35 per edge)", &C::rated_pressure_drop_pa,
     "area_gradient_m", "rated_flow_m3_per_s"},
    {"valve_bandwidth_hz", "Hz", "valve bandwidth f_90 (the -90 deg frequency)",
     &C::valve_bandwidth_hz, "valve_natural_frequency_rad_s", ""},
});

}  // namespace

std::span<const CatalogKey> ValveCatalogKeys() { return kValveKeys; }

double AreaGradientForRatedFlow(double rated_flow_m3_per_s, double discharge_coefficient,
                                double density_kg_m3, double max_spool_position_m,
                                double root_of_rated_drop) {
  return rated_flow_m3_per_s / (discharge_coefficient * max_spool_position_m *
                                std::sqrt(2.0 / density_kg_m3) * root_of_rated_drop);
}

double NaturalFrequencyForBandwidth(double valve_bandwidth_hz) {
  return 2.0 * std::numbers::pi * valve_bandwidth_hz;
}

double CircleAreaM2(double diameter_m) { return std::numbers::pi * diameter_m * diameter_m / 4.0; }

}  // namespace hydroservo
