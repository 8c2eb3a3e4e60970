#include "report/reproduction.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>

#include <fmt/format.h>

#include "identification/identify.h"
#include "io/record_from_signals.h"
#include "linear/discretize.h"
#include "linear/frequency_response.h"
#include "linear/pole_placement.h"
#include "linear/time_response.h"
#include "model/derived.h"
#include "model/linearize.h"
#include "model/signal_names.h"
#include "sensors/potentiometer.h"
#include "simulation/experiment.h"
#include "simulation/metrics.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

// The step metrics of one of the paper's runs, which the table reads: a run whose metrics were
// withheld (unsettled, a limit cycle) is a broken reproduction, not a number to print.
RunMetrics SettledMetrics(const SignalLog& log, const Reference& reference, const char* run) {
  RunMetrics m = ComputeMetrics(log, reference, true);
  if (!m.rise_time_s || !m.settling_time_s || !m.overshoot_percent)
    throw std::logic_error(fmt::format(
        "reproduce: the paper's {} run has no step metrics (unsettled: {}, limit cycle: {})", run,
        m.unsettled, m.oscillation.has_value()));
  return m;
}

std::string G(double v, int digits = 4) { return fmt::format("{:.{}g}", v, digits); }

// a - b at a's instants, b interpolated linearly between its own (and held beyond its ends).
PlotSeries Difference(const std::string& label, const PlotSeries& a, const PlotSeries& b) {
  PlotSeries d{label, a.x, {}};
  std::size_t j = 0;
  for (std::size_t i = 0; i < a.x.size(); ++i) {
    while (j + 2 < b.x.size() && b.x[j + 1] < a.x[i]) ++j;
    double at = b.y.empty() ? NAN : b.y[j];
    if (j + 1 < b.x.size() && b.x[j + 1] > b.x[j]) {
      const double w = std::clamp((a.x[i] - b.x[j]) / (b.x[j + 1] - b.x[j]), 0.0, 1.0);
      at = b.y[j] + w * (b.y[j + 1] - b.y[j]);
    }
    d.y.push_back(a.y[i] - at);
  }
  return d;
}

PlotSeries FromLog(const std::string& label, const SignalLog& log, std::string_view signal,
                   double scale = 1.0) {
  PlotSeries s{label, {}, {}};
  const auto t = log.Column(signal_name::kTimeS), y = log.Column(signal);
  s.x.assign(t.begin(), t.end());
  for (double v : y) s.y.push_back(v * scale);
  return s;
}

void Constants(Reproduction& out) {
  const PlantParameters p = ParameterSet("paper-5.2");
  const PlantParameters table1 = ParameterSet("paper-table1");
  const DerivedQuantities d = Derive(p);
  auto& t = out.table;
  t.push_back({"C_0 = C_d w / sqrt(rho)",
               "4.9427e-5",
               G(d.c0, 5),
               CompareFormula(d.c0, "4.9427e-5"),
               "",
               {{"c0", d.c0}}});
  t.push_back({"gamma = 4 beta_e C_0 / V_t",
               "2.917e9",
               G(d.gamma, 4),
               CompareFormula(d.gamma, "2.917e9"),
               "",
               {{"gamma", d.gamma}}});
  t.push_back({"alpha = 4 beta_e A / V_t",
               "7.2e9",
               G(d.alpha, 4),
               CompareFormula(d.alpha, "7.2e9"),
               fmt::format("the paper's own formula with its own values gives {}", G(d.alpha, 4)),
               {{"alpha_pa_per_m", d.alpha}}});
  // The paper's "beta = 29.5" is sqrt(rho); say so only when it is.
  const double root_rho = std::sqrt(p.density_kg_m3);
  t.push_back({"beta = 4 beta_e C_tm / V_t",
               "29.5",
               G(d.beta, 4) + " 1/s",
               CompareFormula(d.beta, "29.5"),
               RoundsTo(root_rho, "29.5") ? fmt::format("29.5 is sqrt(rho) = sqrt({:g}) = {:.2f}",
                                                        p.density_kg_m3, root_rho)
                                          : "",
               {{"beta_per_s", d.beta}, {"sqrt_rho", root_rho}}});
  t.push_back({"maximum flow Q_max",
               "2.5e-5 m^3/s",
               G(d.max_flow_m3_s, 4) + " m^3/s",
               CompareResult(d.max_flow_m3_s, "2.5e-5"),
               fmt::format("C_0 x_v,max sqrt(P_s) with the paper's constants, {:.1f} % above the "
                           "paper's valve limit",
                           100.0 * (d.max_flow_m3_s / 2.5e-5 - 1.0)),
               {{"max_flow_m3_s", d.max_flow_m3_s}}});
  // Which of the two bulk moduli the printed gamma = 4 beta_e C_0 / V_t belongs to.
  const double gamma_table1 = 4.0 * table1.bulk_modulus_pa * d.c0 / p.total_volume_m3;
  t.push_back({"bulk modulus beta_e",
               "7.60e8 Pa (Table 1), 3.6e8 Pa (sec. 5.2)",
               G(p.bulk_modulus_pa, 2) + " Pa",
               CompareTwoPrinted("7.60e8", "3.6e8", p.bulk_modulus_pa),
               fmt::format("gamma = 4 beta_e C_0 / V_t is {} with sec. 5.2's value and {} with "
                           "Table 1's; the paper prints 2.917e9",
                           G(d.gamma, 4), G(gamma_table1, 4)),
               {{"bulk_modulus_pa", p.bulk_modulus_pa}, {"gamma_with_table1", gamma_table1}}});
  // The text's pair on eq. 11 (in cm) as the linear analysis (`analyze --pd 0.074,10.46`) sees it.
  const TransferFunction text_loop = Feedback(LoopTransfer({0.074, 0.0, 10.46, 0.0}, PaperEq11()));
  double slow_pole = -INFINITY;  // the slowest: the one nearest the imaginary axis
  for (const Complex& pole : text_loop.Poles()) slow_pole = std::max(slow_pole, pole.real());
  const double text_settling_s = ComputeStepInfo(text_loop).settling_time_s;
  t.push_back(
      {"PD gains",
       "Kd = 10.46, Kp = 0.074 (sec. 3); Kp = 10, Kd = 0.074 (sec. 5)",
       "Kp = 10 V/cm, Kd = 0.074 V/(cm/s)",
       AllOf({CompareTwoPrinted("0.074", "10", 10.0), CompareTwoPrinted("10.46", "0.074", 0.074)}),
       fmt::format("the text's pair leaves a closed-loop pole at {} rad/s ({:.0f} s to settle "
                   "within 2 %); the experiments' pair is the one run here",
                   G(slow_pole, 2), text_settling_s),
       {{"text_pair_slow_pole_rad_s", slow_pole}, {"text_pair_settling_time_s", text_settling_s}}});
}

void ClosedLoop(Reproduction& out) {
  // Linear: eq. 11 (taken in cm) under C(s) = 10 + 0.074 s, a 3.9 cm step.
  const TransferFunction t = Feedback(LoopTransfer({10.0, 0.0, 0.074, 0.0}, PaperEq11()));
  const TimeResponse lin = StepResponse(t, 1.0, 1001);
  const TimeResponse lin_v = ImpulseResponse(t, 1.0, 1001);
  const StepInfo lin_info = ComputeStepInfo(t);
  // The same linear loop sampled as the microcontroller runs it: eq. 11 behind a zero-order hold
  // at 1 kHz, the PD on a backward difference, one sample of delay.
  const double ts = 1e-3;
  const TransferFunction gd = C2d(PaperEq11(), ts, DiscretizationMethod::kZoh);
  const TransferFunction pd_delay(Polynomial({10.0 * ts + 0.074, -0.074}),
                                  Polynomial({ts, 0.0, 0.0}), ts);
  const TimeResponse lin_d = StepResponse(Feedback(Series(pd_delay, gd)), 1.0);
  // Nonlinear: the default scenario (microcontroller) and the continuous PD.
  const Scenario mcu = DefaultScenario();
  Scenario cont = mcu;
  cont.controller = ContinuousPdOptions{};
  const SignalLog mcu_log = Simulate(mcu).signals, cont_log = Simulate(cont).signals;
  const RunMetrics m_mcu = SettledMetrics(mcu_log, mcu.reference, "microcontroller");
  const RunMetrics m_cont = SettledMetrics(cont_log, cont.reference, "continuous");
  double lin_peak_v = 0.0;
  for (double v : lin_v.y) lin_peak_v = std::max(lin_peak_v, std::abs(v) * 0.039);

  // The valve's cruise limit: the piston cannot cross 10 % to 90 % of the step faster than at the
  // no-load speed Q_max / A (it exceeds it only briefly, as its inertia drives P_L below zero).
  const DerivedQuantities d = Derive(std::get<PlantParameters>(mcu.plant));
  const double step_m = 0.039;
  const double min_rise_s = 0.8 * step_m / d.no_load_speed_m_s;
  const Potentiometer pot(mcu.sensor, std::get<PlantParameters>(mcu.plant).half_stroke_m);
  const double overshoot_percent = std::max(*m_mcu.overshoot_percent, *m_cont.overshoot_percent);

  auto& tab = out.table;
  tab.push_back(
      {"rise time (39 mm step)",
       "0.28 s",
       fmt::format("{:.3f} s (microcontroller), {:.3f} s (continuous), {:.3f} s (linear eq. 11)",
                   *m_mcu.rise_time_s, *m_cont.rise_time_s, lin_info.rise_time_s),
       CompareResult(*m_mcu.rise_time_s, "0.28"),
       fmt::format("the valve saturates: 10-90 % is {:.1f} mm, which takes {:.3f} s at the no-load "
                   "speed Q_max / A = {:.4f} m/s; the linear model has no saturation",
                   0.8 * step_m * 1e3, min_rise_s, d.no_load_speed_m_s),
       {{"rise_time_microcontroller_s", *m_mcu.rise_time_s},
        {"rise_time_continuous_s", *m_cont.rise_time_s},
        {"rise_time_linear_s", lin_info.rise_time_s},
        {"rise_time_at_no_load_speed_s", min_rise_s}}});
  tab.push_back(
      {"velocity",
       "0.125 m/s",
       fmt::format("{:.4f} m/s peak (nonlinear), {:.3f} m/s (linear)", m_mcu.peak_speed_m_s,
                   lin_peak_v),
       CompareResult(m_mcu.peak_speed_m_s, "0.125"),
       fmt::format("the paper's valve constants limit the cruise to Q_max / A = {:.4f} m/s; "
                   "the peak passes it briefly, while P_L < 0 slows the piston to it",
                   d.no_load_speed_m_s),
       {{"peak_speed_microcontroller_m_s", m_mcu.peak_speed_m_s},
        {"peak_speed_linear_m_s", lin_peak_v},
        {"no_load_speed_m_s", d.no_load_speed_m_s}}});
  tab.push_back({"position",
                 "39 mm",
                 fmt::format("{:.2f} mm (microcontroller), {:.2f} mm (continuous)",
                             m_mcu.final_position_m * 1e3, m_cont.final_position_m * 1e3),
                 CompareResult(m_mcu.final_position_m * 1e3, "39"),
                 fmt::format("the microcontroller's {}-bit ADC resolves {:.3f} mm",
                             mcu.sensor.adc_bits, pot.resolution_m() * 1e3),
                 {{"final_position_microcontroller_m", m_mcu.final_position_m},
                  {"final_position_continuous_m", m_cont.final_position_m},
                  {"adc_resolution_m", pot.resolution_m()}}});
  tab.push_back({"overshoot",
                 "small (< 5 % in the comparison)",
                 fmt::format("{:.3f} % (microcontroller), {:.3f} % (continuous)",
                             *m_mcu.overshoot_percent, *m_cont.overshoot_percent),
                 CompareBound(overshoot_percent, 5.0),
                 "",
                 {{"overshoot_microcontroller_percent", *m_mcu.overshoot_percent},
                  {"overshoot_continuous_percent", *m_cont.overshoot_percent}}});

  Figure step{"step_response", {}};
  Plot pos{"39 mm step, Kp = 10 V/cm, Kd = 0.074 V/(cm/s) (paper Figs. 19-20)",
           "time (s)",
           "position (mm)",
           {}};
  // The microcontroller's curve lies within a millimetre of the continuous one, and the sampled
  // eq. 11 within a fraction of one of eq. 11: each pair is a solid line under a dashed one, and
  // the plot below draws what separates them.
  pos.series.push_back(FromLog("reference", mcu_log, signal_name::kReferenceM, 1e3));
  pos.series.back().dash = LineDash::kDotted;
  pos.series.push_back(
      FromLog("nonlinear, microcontroller 1 kHz", mcu_log, signal_name::kPositionM, 1e3));
  pos.series.push_back(FromLog("nonlinear, continuous PD", cont_log, signal_name::kPositionM, 1e3));
  pos.series.back().dash = LineDash::kDashed;
  PlotSeries linear{"linear eq. 11", lin.t_s, {}};
  for (double y : lin.y) linear.y.push_back(39.0 * y);
  pos.series.push_back(linear);
  PlotSeries linear_d{"linear eq. 11, sampled 1 kHz", lin_d.t_s, {}};
  for (double y : lin_d.y) linear_d.y.push_back(39.0 * y);
  linear_d.dash = LineDash::kDashed;
  pos.series.push_back(linear_d);
  Plot vel{"velocity (paper Figs. 21-22)", "time (s)", "velocity (m/s)", {}};
  vel.series.push_back(
      FromLog("nonlinear, microcontroller 1 kHz", mcu_log, signal_name::kVelocityMS));
  vel.series.push_back(FromLog("nonlinear, continuous PD", cont_log, signal_name::kVelocityMS));
  vel.series.back().dash = LineDash::kDashed;
  PlotSeries linear_v{"linear eq. 11", lin_v.t_s, {}};
  for (double v : lin_v.y) linear_v.y.push_back(0.039 * v);
  vel.series.push_back(linear_v);
  Plot diff{"what the position plot hides: the sampled loops against the continuous ones",
            "time (s)",
            "difference (mm)",
            {Difference("microcontroller - continuous PD", pos.series[1], pos.series[2]),
             Difference("eq. 11 sampled - eq. 11", linear_d, linear)}};
  diff.series.back().dash = LineDash::kDashed;
  step.plots = {pos, diff, vel};
  out.sections.push_back({"Closed loop: step and velocity responses",
                          "The paper's loop with the gains of its experiments, on the linear model "
                          "of eq. 11 and on the nonlinear 5-state model, continuous and sampled by "
                          "the microcontroller.",
                          {},
                          {}});
  out.figures.push_back(step);
  out.figure_section.push_back(static_cast<int>(out.sections.size()) - 1);

  Figure signals{"closed_loop_signals", {}};
  Plot pl{"load pressure",
          "time (s)",
          "P_{L} (MPa)",
          {FromLog("microcontroller", mcu_log, signal_name::kLoadPressurePa, 1e-6)}};
  Plot sp{"spool position",
          "time (s)",
          "x_{v} (mm)",
          {FromLog("microcontroller", mcu_log, signal_name::kSpoolPositionM, 1e3)}};
  Plot cmd{"valve command",
           "time (s)",
           "u (V)",
           {FromLog("microcontroller", mcu_log, signal_name::kCommandV)}};
  Plot flow{"load flow",
            "time (s)",
            "Q_{L} (l/min)",
            {FromLog("microcontroller", mcu_log, signal_name::kLoadFlowM3S, 6e4)}};
  signals.plots = {pl, sp, cmd, flow};
  out.figures.push_back(signals);
  out.figure_section.push_back(static_cast<int>(out.sections.size()) - 1);
}

void Identification(Reproduction& out) {
  const Scenario base = DefaultScenario();
  ExperimentOptions sine;
  for (double f = 1.0; f <= 6.0 + 1e-9; f += 0.5) sine.frequencies_hz.push_back(f);
  sine.periods = 5;
  sine.settle_s = 0.5;
  std::vector<IoRecord> records;
  for (const ExperimentRun& run : PlanExperiment(base, sine))
    records.push_back(RecordFromSignals(run.name, Simulate(run.scenario).signals));
  ExperimentOptions ms = sine;
  ms.kind = ExcitationKind::kMultisine;
  ms.periods = 4;
  const ExperimentRun validation_run = PlanExperiment(base, ms).front();
  const IoRecord validation =
      RecordFromSignals("multisine", Simulate(validation_run.scenario).signals);
  const IdentifyResult second = Identify(records, {{2, 0, true}, 0.5});
  const IdentifyResult third = Identify(records, {{3, 0, true}, 0.5});
  const double fit2 = FitPercent(validation.y, SimulateRecord(second.model, validation));
  const double fit3 = FitPercent(validation.y, SimulateRecord(third.model, validation));
  const TransferFunction m3 = third.model.Normalized();
  // Eq. 11's coefficients against ours with the numerator in cm/V, the paper's reading.
  const double num_cm = 100.0 * m3.num().coefficient(0);
  const double a2 = m3.den().coefficient(2), a1 = m3.den().coefficient(1);
  const double wn = std::sqrt(a1), zeta = a2 / (2.0 * wn);
  const double paper_wn = std::sqrt(10560.0), paper_zeta = 205.5 / (2.0 * paper_wn);
  out.table.push_back(
      {"identified model (sine tests 1-6 Hz, 5 MPa)",
       "9272 / (s^3 + 205.5 s^2 + 10560 s) (cm/V)",
       m3.ToString() + " (m/V)",
       AllOf(
           {CompareResult(num_cm, "9272"), CompareResult(a2, "205.5"), CompareResult(a1, "10560")}),
       fmt::format("natural frequency {:.1f} vs {:.1f} rad/s, damping {:.2f} vs {:.2f}: the "
                   "model's is that of its valve, the paper's {:g} (sec. 5.2)",
                   wn, paper_wn, zeta, paper_zeta,
                   std::get<PlantParameters>(base.plant).valve_damping_ratio),
       {{"numerator_cm_per_v", num_cm},
        {"denominator_s2", a2},
        {"denominator_s1", a1},
        {"natural_frequency_rad_s", wn},
        {"damping_ratio", zeta}}});
  out.table.push_back({"fit, second / third order",
                       "74.16 % / 80.77 %",
                       fmt::format("{:.2f} % / {:.2f} % (validation on a multisine)", fit2, fit3),
                       AllOf({CompareResult(fit2, "74.16"), CompareResult(fit3, "80.77")}),
                       "the model is cleaner than a rig: no sensor noise, no unmodelled "
                       "dynamics beyond the hydraulic resonance",
                       {{"fit_second_order_percent", fit2}, {"fit_third_order_percent", fit3}}});
  Figure bode{"bode_identification", {}};
  Plot mag{"frequency response (paper Fig. 2)", "frequency (rad/s)", "|G| (dB, m/V)", {}, true};
  Plot ph{"", "frequency (rad/s)", "phase (deg)", {}, true};
  const std::vector<double> w = LogSpace(2 * M_PI * 0.5, 2 * M_PI * 20, 200);
  const TransferFunction eq11_m(PaperEq11().num() * 0.01, PaperEq11().den());
  for (const auto& [label, g] : std::vector<std::pair<std::string, TransferFunction>>{
           {"eq. 11 (taken in cm, shown in m)", eq11_m},
           {"identified, second order", second.model},
           {"identified, third order", third.model}}) {
    PlotSeries m{label, {}, {}}, p{label, {}, {}};
    for (const BodePoint& b : Bode(g, w)) {
      m.x.push_back(b.frequency_rad_s);
      m.y.push_back(b.magnitude_db);
      p.x.push_back(b.frequency_rad_s);
      p.y.push_back(b.phase_deg);
    }
    mag.series.push_back(m);
    ph.series.push_back(p);
  }
  PlotSeries mm{"measured (sine tests)", {}, {}, true}, mp{"measured (sine tests)", {}, {}, true};
  for (const FrfPoint& f : third.frf) {
    mm.x.push_back(f.frequency_rad_s);
    mm.y.push_back(20 * std::log10(std::abs(f.response)));
    mp.x.push_back(f.frequency_rad_s);
    const double model = PhaseDeg(third.model, f.frequency_rad_s);
    const double measured = std::arg(f.response) * 180 / M_PI;
    mp.y.push_back(measured - 360 * std::round((measured - model) / 360));
  }
  mag.series.push_back(mm);
  ph.series.push_back(mp);
  bode.plots = {mag, ph};
  out.sections.push_back(
      {"Identification (section 2.3)",
       "Open-loop sine tests on the nonlinear model at 1, 1.5, ..., 6 Hz, fitted "
       "with second- and third-order models that keep the cylinder's integrator.",
       {},
       {}});
  out.figures.push_back(bode);
  out.figure_section.push_back(static_cast<int>(out.sections.size()) - 1);
}

void ParameterEffects(Reproduction& out) {
  struct Study {
    std::string name, label, unit;
    double PlantParameters::*member;
    std::vector<double> values;
    double scale;  // display scale
  };
  const std::vector<Study> studies{
      {"leakage",
       "leakage C_{tm}",
       "m^{3}/(s Pa)",
       &PlantParameters::leakage_m3_per_s_pa,
       {7.52e-13, 7.52e-12, 7.52e-11},
       1.0},
      {"bulk_modulus",
       "bulk modulus",
       "Pa",
       &PlantParameters::bulk_modulus_pa,
       {1e8, 3.6e8, 7.6e8},
       1.0},
      {"mass", "mass", "kg", &PlantParameters::mass_kg, {4.6, 9.19, 20.0}, 1.0},
      {"friction",
       "Coulomb friction",
       "N",
       &PlantParameters::coulomb_friction_n,
       {0.0, 0.247, 20.0},
       1.0},
      {"supply_pressure",
       "supply pressure",
       "Pa",
       &PlantParameters::supply_pressure_pa,
       {3e6, 5e6, 7e6},
       1.0},
      {"stiffness",
       "environmental stiffness",
       "N/m",
       &PlantParameters::spring_stiffness_n_per_m,
       {0.0, 1e3, 1e4},
       1.0},
  };
  Table table{"Effect of the parameters on the microcontroller loop (39 mm step)",
              {"parameter", "value", "rise time (s)", "overshoot (%)", "final position (mm)",
               "peak |P_L| (MPa)"},
              {}};
  std::vector<Figure> figures;
  for (const Study& st : studies) {
    Figure f{"effect_" + st.name, {}};
    Plot p{"effect of " + st.label, "time (s)", "position (mm)", {}};
    for (double v : st.values) {
      Scenario s = DefaultScenario();
      std::get<PlantParameters>(s.plant).*st.member = v;
      const SignalLog log = Simulate(s).signals;
      const RunMetrics m = ComputeMetrics(log, s.reference, true);
      p.series.push_back(FromLog(fmt::format("{} = {:g} {}", st.label, v, st.unit), log,
                                 signal_name::kPositionM, 1e3));
      table.rows.push_back({PlainText(st.label), PlainText(fmt::format("{:g} {}", v, st.unit)),
                            m.rise_time_s ? G(*m.rise_time_s) : "-",
                            m.overshoot_percent ? G(*m.overshoot_percent, 3) : "-",
                            G(m.final_position_m * 1e3, 5),
                            G(m.max_abs_load_pressure_pa * 1e-6, 3)});
    }
    f.plots = {p};
    figures.push_back(f);
  }
  out.sections.push_back(
      {"Errors in the system parameters (sections 5.2-5.3)",
       "Each parameter at a lower, the nominal and a higher value, the others at "
       "paper-5.2; a spring load (environmental stiffness) leaves a steady-state "
       "error that the P gain cannot remove.",
       {table},
       {}});
  for (Figure& f : figures) {
    out.figures.push_back(f);
    out.figure_section.push_back(static_cast<int>(out.sections.size()) - 1);
  }
}

}  // namespace

Reproduction Reproduce() {
  Reproduction out;
  out.sections.push_back({"The paper versus hydroservo", "", {}, {}});
  Constants(out);
  ClosedLoop(out);
  Identification(out);
  ParameterEffects(out);
  Table t{"Quantities of the paper and hydroservo's values",
          {"quantity", "paper", "hydroservo", "agreement", "note"},
          {}};
  for (const ReproductionRow& r : out.table)
    t.rows.push_back(
        {r.quantity, r.paper, r.hydroservo, std::string(VerdictName(r.agreement)), r.note});
  out.sections.front().tables.push_back(t);
  return out;
}

}  // namespace hydroservo
