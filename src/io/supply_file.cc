#include "io/supply_file.h"

#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace hydroservo {
namespace {

constexpr std::string_view kTablePrefix = "[supply] ";

/// The number at info's key, checked against its rule.
template <class Info>
double ReadRuled(TomlTableReader& t, const Info& info) {
  const double v = t.Number(info.key, 0.0);
  if (!info.Admits(v))
    t.Fail(info.key, fmt::format("= {:g} {} violates the rule {} ({})", v, info.unit, info.Rule(),
                                 info.description));
  return v;
}

}  // namespace

SupplyOptions ReadSupply(TomlTableReader& t, const SupplyPlantContext& plant) {
  SupplyOptions o;
  const std::string kind = t.String("kind", std::string(ToString(SupplyKind::kConstant)));
  if (kind == ToString(SupplyKind::kPump)) {
    o.kind = SupplyKind::kPump;
  } else if (kind == ToString(SupplyKind::kPressureCompensated)) {
    o.kind = SupplyKind::kPressureCompensated;
    o.pump.compensator.emplace();
  } else if (kind != ToString(SupplyKind::kConstant)) {
    t.Fail("kind", fmt::format("= \"{}\" is not allowed; allowed: {}", kind, SupplyKindList()));
  }
  const auto table = SupplyParameterTable();
  for (const SupplyParameterInfo& info : table) {
    if (!t.Has(info.key)) {
      t.Accept(info.key);
      continue;
    }
    if (o.kind == SupplyKind::kConstant)
      t.Fail(info.key,
             "is a key of the pump supply; this [supply] is kind = \"constant\" (the "
             "plant's supply_pressure_pa): set kind = \"pump\" to use it");
    o.pump.*info.member = ReadRuled(t, info);
  }
  for (const CompensatorParameterInfo& info : CompensatorParameterTable()) {
    if (!t.Has(info.key)) {
      t.Accept(info.key);
      continue;
    }
    if (!o.pump.compensator)
      t.Fail(info.key, fmt::format("is a key of the pressure-compensated pump; this [supply] is "
                                   "kind = \"{}\": set kind = \"pressure_compensated\" to use it",
                                   kind));
    (*o.pump.compensator).*info.member = ReadRuled(t, info);
  }
  t.RejectUnknownKeys();
  if (o.kind == SupplyKind::kConstant) return o;
  try {
    Validate(o.pump, plant);
  } catch (const SupplyKeyError& e) {
    // At the key the message is about, else at the first key its default follows from; the
    // location names the table, so the message's own "[supply] " goes.
    std::string message = e.what();
    if (message.starts_with(kTablePrefix)) message.erase(0, kTablePrefix.size());
    for (std::string_view key : e.keys())
      if (t.Has(key)) t.Fail(key, message);
    t.Fail("kind", message);
  }
  return o;
}

}  // namespace hydroservo
