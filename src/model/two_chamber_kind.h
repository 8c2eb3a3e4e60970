#pragma once
// The single- or double-rod cylinder, `[plant] kind = "two_chamber"`, as a plant kind descriptor.

#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "model/external_force.h"
#include "model/plant_kind.h"
#include "model/two_chamber_parameters.h"

namespace hydroservo {

/// `[plant] kind = "two_chamber"` with the forces on its piston, `[external_force]` or
/// `[[external_force]]`.
struct TwoChamberOptions {
  TwoChamberParameters parameters;
  ExternalForces external_force;
};

struct TwoChamberKind {
  using Options = TwoChamberOptions;
  using Parameters = TwoChamberParameters;
  static constexpr std::string_view kName = "two_chamber";
  static constexpr std::string_view kSummary = "a single- or double-rod cylinder";

  static std::span<const TwoChamberParameterInfo> Table() { return TwoChamberParameterTable(); }
  static const TwoChamberParameters& ParametersOf(const TwoChamberOptions& o) {
    return o.parameters;
  }
  static TwoChamberParameters& ParametersOf(TwoChamberOptions& o) { return o.parameters; }
  /// Valve keys, and bore_m for cap_area_m2 (pi D^2 / 4), rod_diameter_m for rod_side_area_m2
  /// (A1 - pi d^2 / 4), stroke_m for half_stroke_m.
  static std::vector<CatalogKey> CatalogKeys();
  /// The rated flow through one edge's law, dp_N / 2 per edge (laps not counted).
  static void ApplyCatalog(const CatalogInputs& c, TwoChamberParameters& p);
  static std::vector<std::string> SetNames() { return {}; }
  static TwoChamberOptions FromSet(std::string_view) { return {}; }
  static void Validate(const TwoChamberOptions& o) { hydroservo::Validate(o.parameters); }
  static std::unique_ptr<Plant> Make(const TwoChamberOptions& o);
  /// DESIGN.md 2b's frequencies, speeds and forces, the blocked chambers, the null leakage; the
  /// operating point is unused (its valve has no single load pressure).
  static std::vector<DerivedSection> Derived(const TwoChamberOptions& o,
                                             const ValveOperatingPoint& at);
  static std::pair<double, double> FullOpeningSpeeds(const TwoChamberOptions& o);
  static std::pair<double, double> PistonAreasM2(const TwoChamberOptions& o) {
    return {o.parameters.cap_area_m2, o.parameters.rod_side_area_m2};
  }
};

}  // namespace hydroservo
