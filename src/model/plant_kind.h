#pragma once
// What every plant kind declares about itself, once: its name, parameter table, parameter sets,
// factory and derived quantities. The reader, the writer, `params` (CLI and Python) and the run
// warnings iterate these descriptors (model/plant_kinds.h lists them) instead of switching on the
// kind.

#include <concepts>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "model/catalog_inputs.h"
#include "model/external_force.h"
#include "model/parameters.h"

namespace hydroservo {

class Plant;

/// One derived quantity as data, so that every face renders the same rows.
struct DerivedRow {
  std::string key;   ///< lower_snake with its unit, the JSON and Python key
  double value;      ///< in `unit`
  std::string unit;  ///< as printed, "m^3/s"
  std::string note;  ///< the formula or what it means, for the text table
};

/// Rows under one heading. `inputs` are the operating point the rows were computed at: JSON and
/// Python list them as values, the text names them in the title.
struct DerivedSection {
  std::string title;
  std::vector<DerivedRow> inputs;
  std::vector<DerivedRow> rows;
};

/// Where a kind linearizes its valve for the derived valve coefficients; a kind whose valve
/// coefficients follow from a steady motion instead ignores it.
struct ValveOperatingPoint {
  double spool_position_m = 0.0;
  double load_pressure_pa = 0.0;
};

/// A plant kind: an empty type whose static members describe it. `Options` is its alternative of
/// PlantOptions, `Parameters` the struct its table's member pointers address.
template <class K>
concept PlantKindDescriptor = requires(const typename K::Options& o, typename K::Options& m,
                                       std::string_view name, const ValveOperatingPoint& at,
                                       const CatalogInputs& c, typename K::Parameters& p) {
  { K::kName } -> std::convertible_to<std::string_view>;     // `[plant] kind`
  { K::kSummary } -> std::convertible_to<std::string_view>;  // for the list of kinds
  { K::Table() } -> std::same_as<std::span<const BasicParameterInfo<typename K::Parameters>>>;
  { K::ParametersOf(o) } -> std::same_as<const typename K::Parameters&>;
  { K::ParametersOf(m) } -> std::same_as<typename K::Parameters&>;
  // Built-in parameter sets, the first the default; empty when the kind has none.
  { K::SetNames() } -> std::same_as<std::vector<std::string>>;
  // The datasheet keys the kind takes instead of its table's (model/catalog_inputs.h).
  { K::CatalogKeys() } -> std::same_as<std::vector<CatalogKey>>;
  // Sets the table's members that the given catalog values stand for, from them and the other
  // members (the discharge coefficient, density, spool stop and p_cr of the rated flow).
  {K::ApplyCatalog(c, p)};
  // The options of a set, or the defaults for a kind without sets (`name` then unused).
  // @throws std::invalid_argument naming the allowed sets for an unknown one.
  { K::FromSet(name) } -> std::same_as<typename K::Options>;
  // Checks every parameter's rule and the rules between them.
  {K::Validate(o)};
  { K::Make(o) } -> std::same_as<std::unique_ptr<Plant>>;
  // @throws std::invalid_argument when a parameter violates its rule.
  { K::Derived(o, at) } -> std::same_as<std::vector<DerivedSection>>;
  // A1 and A2 (m^2), the cap and rod-side areas that turn chamber pressures into force.
  { K::PistonAreasM2(o) } -> std::same_as<std::pair<double, double>>;
  // The unloaded piston's speeds with the valve fully open, extending and retracting (m/s).
  { K::FullOpeningSpeeds(o) } -> std::same_as<std::pair<double, double>>;
};

/// Options that carry the force on their piston, the scenario's `[external_force]` table; the
/// reader refuses the table for a kind without it.
template <class O>
concept TakesExternalForce = requires(O& o) {
  { o.external_force } -> std::same_as<ExternalForces&>;
};

}  // namespace hydroservo
