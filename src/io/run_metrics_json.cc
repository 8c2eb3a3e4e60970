#include "io/run_metrics_json.h"

#include "control/firmware_report.h"
#include "io/metrics_json.h"
#include "model/plant_kinds.h"
#include "simulation/end_stop_contacts.h"
#include "simulation/force_metrics.h"
#include "simulation/scenario_firmware.h"

namespace hydroservo {

nlohmann::ordered_json RunMetricsJson(const Scenario& s, const SimulationResult& r,
                                      const RunMetrics& m) {
  nlohmann::ordered_json j = MetricsToJson(m, r.counters, r.counters.method);
  // Why that method: what the file asked, and the stiffness estimate "auto" decides on.
  j["solver"]["requested"] = ToString(s.solver.method);
  j["solver"]["stiffness_index"] = r.solver.stiffness_index;
  // bdf's note of the summary line, for scripts (simulation/solver_choice.h).
  if (r.solver.method == SolverMethod::kBdf && r.solver.lightly_damped_mode_rad_s > 0.0) {
    j["solver"]["lightly_damped_mode_rad_s"] = r.solver.lightly_damped_mode_rad_s;
    j["solver"]["lightly_damped_mode_damping"] = r.solver.lightly_damped_mode_damping;
  }
  // Only when it ran (auto on a valve far faster than the hydraulics): other files keep their keys.
  if (r.counters.spool_in_closed_form) j["solver"]["spool_in_closed_form"] = true;
  j["status"] = TerminationStatusName(r.status);  // "completed": the CLI writes no other run
  j["controller"] = ControllerToJson(s.controller);
  if (const std::optional<FirmwareGains> firmware = RunFirmwareGains(s))
    j["controller"]["firmware"] = FirmwareGainsToJson(*firmware);
  if (r.processor) j["controller"]["processor"] = ProcessorLoadToJson(*r.processor);
  if (const auto force = ComputeForceMetrics(r.signals, PressDwell(s))) {
    j["chambers"] = ForceMetricsToJson(*force);
    if (force->press) j["press"] = PressVerdictToJson(*force->press);
  }
  j["energy"] = EnergyBalanceToJson(r.energy);
  nlohmann::ordered_json stops = nlohmann::ordered_json::array();
  for (const EndStopContact& c : EndStopContacts(r.signals, RangesOf(s.plant).half_stroke_m))
    stops.push_back({{"start_s", c.start_s},
                     {"end_s", c.end_s},
                     {"side", c.side > 0 ? "outer" : "inner"},
                     {"impact_speed_m_s", c.impact_speed_m_s},
                     {"max_penetration_m", c.max_penetration_m}});
  j["end_stop_contacts"] = stops;
  j["hydroservo_version"] = HYDROSERVO_VERSION;  // which tool wrote the numbers
  return j;
}

}  // namespace hydroservo
