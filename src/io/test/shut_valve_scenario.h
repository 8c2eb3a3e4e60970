#pragma once
// The supply tests' scenario: the two-chamber plant (P_s 10 MPa, P_t 0) with its valve shut
// (critical centre, spool centred, open loop at 0 V), so the pump feeds the supply volume and
// the relief alone.

#include <string>

namespace hydroservo {

/// That scenario's text for `[supply] kind = KIND` with the `supply` keys (lines), over
/// duration_s, with an `[initial]` table of `initial` when given.
inline std::string ShutValveScenario(const std::string& supply, const std::string& initial = "",
                                     const std::string& kind = "pump",
                                     const std::string& duration_s = "0.02") {
  return "[plant]\nkind = \"two_chamber\"\n[controller]\nkind = \"open_loop\"\n[command]\n"
         "kind = \"step\"\ninitial_v = 0.0\nfinal_v = 0.0\n[simulation]\nduration_s = " +
         duration_s + "\noutput_step_s = 1e-4\n[supply]\nkind = \"" + kind + "\"\n" + supply +
         (initial.empty() ? "" : "\n[initial]\n" + initial + "\n");
}

}  // namespace hydroservo
