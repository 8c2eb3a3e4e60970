#include "simulation/scenario_firmware.h"

#include <algorithm>
#include <variant>

#include "model/plant_kinds.h"

namespace hydroservo {

std::optional<MicrocontrollerLawOptions> FirmwareLaw(const ControllerOptions& c) {
  if (const auto* m = std::get_if<MicrocontrollerPdOptions>(&c)) return AsLaw(*m);
  if (const auto* m = std::get_if<MicrocontrollerLawOptions>(&c)) return *m;
  return std::nullopt;
}

FirmwareGains OnlyKindKeys(const ControllerOptions& c, FirmwareGains g) {
  if (std::holds_alternative<MicrocontrollerPdOptions>(c))
    std::erase_if(g.report, [](const GainQuantization& q) { return q.key == "ki_v_per_m_s"; });
  return g;
}

std::optional<FirmwareGains> RunFirmwareGains(const Scenario& s) {
  const std::optional<MicrocontrollerLawOptions> law = FirmwareLaw(s.controller);
  if (!law || !law->firmware) return std::nullopt;
  return OnlyKindKeys(s.controller,
                      FirmwareGainsFor(*law, s.sensor, RangesOf(s.plant).half_stroke_m));
}

}  // namespace hydroservo
