#include "io/metrics_json.h"

namespace hydroservo {
namespace {

nlohmann::ordered_json OrNull(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json MetricsToJson(const RunMetrics& m, const SolverCounters& c,
                                     SolverMethod method) {
  nlohmann::ordered_json j;
  j["rise_time_s"] = OrNull(m.rise_time_s);
  j["settling_time_s"] = OrNull(m.settling_time_s);
  j["overshoot_percent"] = OrNull(m.overshoot_percent);
  j["steady_state_error_m"] = OrNull(m.steady_state_error_m);
  j["unsettled"] = m.unsettled;
  j["coarse_grid"] = m.coarse_grid;
  j["sustained_oscillation"] = nullptr;
  if (m.oscillation)
    j["sustained_oscillation"] = {{"amplitude_m", m.oscillation->amplitude_m},
                                  {"frequency_hz", m.oscillation->frequency_hz},
                                  {"mean_m", m.oscillation->mean_m}};
  j["peak_speed_m_s"] = m.peak_speed_m_s;
  j["max_abs_load_pressure_pa"] = m.max_abs_load_pressure_pa;
  j["final_position_m"] = m.final_position_m;
  j["rms_tracking_error_m"] = OrNull(m.rms_tracking_error_m);
  j["max_tracking_error_m"] = OrNull(m.max_tracking_error_m);
  j["solver"] = {{"method", ToString(method)},
                 {"steps", c.steps},
                 {"rejected_steps", c.rejected_steps},
                 {"rhs_evaluations", c.rhs_evaluations},
                 {"controller_samples", c.controller_samples},
                 {"spool_stop_events", c.spool_stop_events}};
  return j;
}

nlohmann::ordered_json ForceMetricsToJson(const ForceMetrics& m) {
  nlohmann::ordered_json j;
  j["max_cap_pressure_pa"] = m.max_cap_pressure_pa;
  j["max_rod_pressure_pa"] = m.max_rod_pressure_pa;
  j["min_chamber_pressure_pa"] = m.min_chamber_pressure_pa;
  j["max_abs_piston_force_n"] = m.max_abs_piston_force_n;
  j["dwell"] = nullptr;
  if (m.dwell)
    j["dwell"] = {{"start_s", m.dwell->start_s},
                  {"covered_s", m.dwell->covered_s},
                  {"mean_external_force_n", m.dwell->mean_external_force_n},
                  {"max_external_force_error_n", m.dwell->max_external_force_error_n},
                  {"mean_piston_force_n", m.dwell->mean_piston_force_n}};
  return j;
}

}  // namespace hydroservo
