#include "model/plausible_values.h"

#include <array>

#include <fmt/format.h>

namespace hydroservo {
namespace {

// What a servo press's values span, from a 10 mm bore to a forging press, and the slip that
// most often puts a value outside: low and high bounds, each with its hint.
struct PlausibleRange {
  std::string_view key;
  double low, high;
  std::string_view below, above;
};

constexpr std::string_view kAreaAbove = "mm^2 typed as m^2? (1 mm^2 = 1e-6 m^2)";
constexpr std::string_view kAreaBelow = "an area below a 1 mm bore's";
constexpr std::string_view kVolumeAbove = "cm^3 or L typed as m^3? (1 L = 1e-3 m^3)";
constexpr std::string_view kPressureBelow = "bar or MPa typed as Pa? (1 bar = 1e5 Pa)";
constexpr std::string_view kPressureAbove = "a pressure above 1000 bar";

constexpr std::array<PlausibleRange, 13> kRanges{{
    {"piston_area_m2", 1e-6, 1.0, kAreaBelow, kAreaAbove},
    {"cap_area_m2", 1e-6, 1.0, kAreaBelow, kAreaAbove},
    {"rod_side_area_m2", 1e-6, 1.0, kAreaBelow, kAreaAbove},
    {"half_stroke_m", 1e-4, 5.0, "a stroke below 0.2 mm", "mm typed as m? (a stroke above 10 m)"},
    {"mass_kg", 1e-3, 1e6, "a mass below 1 g", "g typed as kg? (a mass above 1000 t)"},
    {"supply_pressure_pa", 1e5, 1e8, kPressureBelow, kPressureAbove},
    {"bulk_modulus_pa", 1e7, 1e10, "bar or MPa typed as Pa? (oil's is about 1.4e9 Pa)",
     "a stiffness above any oil's (oil's is about 1.4e9 Pa)"},
    {"total_volume_m3", 1e-9, 1.0, "a volume below 1 mm^3", kVolumeAbove},
    {"cap_dead_volume_m3", 0.0, 0.1, "", kVolumeAbove},
    {"rod_dead_volume_m3", 0.0, 0.1, "", kVolumeAbove},
    {"max_spool_position_m", 1e-6, 0.02, "a spool stroke below 1 um",
     "mm typed as m? (a spool stroke above 20 mm)"},
    {"valve_natural_frequency_rad_s", 0.0, 2 * 3.14159265358979 * 1e4, "",
     "a valve above 10 kHz (the key is in rad/s: 2 pi f)"},
    {"density_kg_m3", 500.0, 2000.0, "g/cm^3 typed as kg/m^3? (oil is about 870 kg/m^3)",
     "a density above any oil's (oil is about 870 kg/m^3)"},
}};

}  // namespace

std::optional<std::string> ImplausibleValue(std::string_view key, double value,
                                            std::string_view unit) {
  for (const PlausibleRange& r : kRanges) {
    if (r.key != key) continue;
    const bool low = value<r.low, high = value> r.high;
    if (!low && !high) return std::nullopt;
    return fmt::format("[plant] {} = {:g} {} is {} {:g} {}, beyond any real servo press: {}", key,
                       value, unit, low ? "below" : "above", low ? r.low : r.high, unit,
                       low ? r.below : r.above);
  }
  return std::nullopt;
}

}  // namespace hydroservo
