#pragma once
// The firmware a scenario's controller runs: its law and its gains in fixed point.

#include <optional>

#include "control/firmware_gains.h"
#include "control/sampled_law.h"
#include "simulation/scenario.h"

namespace hydroservo {

/// The sampled law the firmware runs for this controller (pd_microcontroller as the PID with
/// Ki = 0), firmware = true or not; nullopt for another kind.
std::optional<MicrocontrollerLawOptions> FirmwareLaw(const ControllerOptions& c);

/// The gains without the report rows of keys the controller's kind does not have: a
/// pd_microcontroller runs the firmware's PID with Ki = 0 but has no ki_v_per_m_s key.
FirmwareGains OnlyKindKeys(const ControllerOptions& c, FirmwareGains g);

/// The firmware's gains when the scenario runs it (firmware = true), else none.
std::optional<FirmwareGains> RunFirmwareGains(const Scenario& s);

}  // namespace hydroservo
