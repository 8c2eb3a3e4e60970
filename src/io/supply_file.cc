#include "io/supply_file.h"

#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace hydroservo {

SupplyOptions ReadSupply(TomlTableReader& t, const SupplyPlantContext& plant) {
  SupplyOptions o;
  const std::string kind = t.String("kind", std::string(ToString(SupplyKind::kConstant)));
  if (kind == ToString(SupplyKind::kPump)) {
    o.kind = SupplyKind::kPump;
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
    const double v = t.Number(info.key, 0.0);
    if (!info.Admits(v))
      t.Fail(info.key, fmt::format("= {:g} {} violates the rule {} ({})", v, info.unit, info.Rule(),
                                   info.description));
    o.pump.*info.member = v;
  }
  t.RejectUnknownKeys();
  if (o.kind == SupplyKind::kConstant) return o;
  try {
    Validate(o.pump, plant);
  } catch (const std::invalid_argument& e) {
    // At the key the message is about, when the file has it.
    const std::string message = e.what();
    for (const SupplyParameterInfo& info : table)
      if (t.Has(info.key) && message.find(std::string(info.key) + " =") != std::string::npos)
        t.Fail(info.key, message);
    t.Fail("kind", message);
  }
  return o;
}

}  // namespace hydroservo
