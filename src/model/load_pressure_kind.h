#pragma once
// The paper's symmetric plant, `[plant] kind = "load_pressure"`, as a plant kind descriptor.

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "model/parameters.h"
#include "model/plant_kind.h"

namespace hydroservo {

struct LoadPressureKind {
  using Options = PlantParameters;
  using Parameters = PlantParameters;
  static constexpr std::string_view kName = "load_pressure";
  static constexpr std::string_view kSummary = "the paper's symmetric plant";

  static std::span<const ParameterInfo> Table() { return ParameterTable(); }
  static const PlantParameters& ParametersOf(const PlantParameters& o) { return o; }
  static PlantParameters& ParametersOf(PlantParameters& o) { return o; }
  /// Valve keys, and bore_m with an optional rod_diameter_m for piston_area_m2 (the double-rod
  /// annulus pi (D^2 - d^2) / 4, both sides alike), stroke_m for half_stroke_m.
  static std::vector<CatalogKey> CatalogKeys();
  /// The rated flow through its orifice law, Q = C_d w x_v r(dp_N) / sqrt(rho) at P_L = 0.
  static void ApplyCatalog(const CatalogInputs& c, PlantParameters& p);
  static std::vector<std::string> SetNames() { return ParameterSetNames(); }
  static PlantParameters FromSet(std::string_view name) { return ParameterSet(name); }
  static void Validate(const PlantParameters& o) { hydroservo::Validate(o); }
  static std::unique_ptr<Plant> Make(const PlantParameters& o);
  /// Section 5.2's constants, the blocked piston, and the valve coefficients at `at`; a note
  /// quotes the paper's printed value only for one of its own parameter sets.
  static std::vector<DerivedSection> Derived(const PlantParameters& o,
                                             const ValveOperatingPoint& at);
  static std::pair<double, double> FullOpeningSpeeds(const PlantParameters& o);
  /// The double-rod cylinder has one area on both sides.
  static std::pair<double, double> PistonAreasM2(const PlantParameters& o) {
    return {o.piston_area_m2, o.piston_area_m2};
  }
};

}  // namespace hydroservo
