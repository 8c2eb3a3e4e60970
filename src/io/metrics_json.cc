#include "io/metrics_json.h"

#include <cmath>

namespace hydroservo {
namespace {

nlohmann::ordered_json OrNull(const std::optional<double>& v) {
  return v ? nlohmann::ordered_json(*v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

nlohmann::ordered_json EnergyBalanceToJson(const EnergyBalance& e) {
  return {{"pump_work_j", e.pump_work_j},
          {"relief_loss_j", e.relief_loss_j},
          {"valve_throttling_loss_j", e.valve_throttling_loss_j},
          {"leakage_loss_j", e.leakage_loss_j},
          {"stored_energy_change_j", e.stored_energy_change_j},
          {"load_work_j", e.load_work_j},
          {"friction_loss_j", e.friction_loss_j},
          {"external_work_j", e.external_work_j},
          {"end_stop_work_j", e.end_stop_work_j},
          {"kinetic_energy_change_j", e.kinetic_energy_change_j},
          {"spring_energy_change_j", e.spring_energy_change_j},
          {"balance_residual_j", e.balance_residual_j},
          {"efficiency", OrNull(e.efficiency)}};
}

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
  if (method == SolverMethod::kBdf || method == SolverMethod::kRosenbrock)
    j["solver"]["jacobian_evaluations"] = c.jacobian_evaluations;
  if (method == SolverMethod::kBdf) j["solver"]["restarts"] = c.restarts;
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

nlohmann::ordered_json PressVerdictToJson(const PressVerdict& v) {
  const auto number = [](double x) {
    return std::isnan(x) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(x);
  };
  nlohmann::ordered_json j;
  j["verdict"] = ToString(v.outcome);
  j["from_s"] = number(v.from_s);
  j["worst_error_n"] = v.worst_error_n;
  j["worst_error_at_s"] = number(v.worst_error_at_s);
  j["longest_in_band_s"] = v.longest_in_band_s;
  j["peak_force_n"] = number(v.peak_force_n);
  j["peak_at_s"] = number(v.peak_at_s);
  j["overshot"] = v.overshot;
  j["reason"] = v.reason;
  return j;
}

nlohmann::ordered_json FirmwareGainsToJson(const FirmwareGains& g) {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  const auto finite = [](double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
  };
  for (const GainQuantization& q : g.report)
    j.push_back({{"key", q.key},
                 {"unit", q.unit},
                 {"field", q.field},
                 {"requested", q.requested},
                 {"stored", q.stored},
                 {"quantized", finite(q.quantized)},
                 {"relative_error", finite(q.relative_error)},
                 {"lossy", q.lossy()}});
  return j;
}

nlohmann::ordered_json ProcessorLoadToJson(const ProcessorLoad& p) {
  return {{"mcu", p.mcu},
          {"clock_hz", p.clock_hz},
          {"samples", p.samples},
          {"cycles_per_sample_min", p.min_cycles},
          {"cycles_per_sample_max", p.max_cycles},
          {"cycles_per_sample_mean", p.mean_cycles},
          {"cycles_per_sample_period", p.period_cycles},
          {"cpu_load_max", p.max_load()},
          {"cpu_load_mean", p.mean_load()},
          {"latency_cycles_max", p.max_latency_cycles}};
}

nlohmann::ordered_json ControllerToJson(const ControllerOptions& c) {
  nlohmann::ordered_json j{{"kind", ControllerKind(c)}};
  for (const auto& [key, value] : ControllerGains(c).entries) j[key] = value;
  return j;
}

}  // namespace hydroservo
