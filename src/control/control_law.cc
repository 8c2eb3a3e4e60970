#include "control/control_law.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include <fmt/format.h>

#include <Eigen/Dense>

#include "control/anti_windup.h"
#include "control/option_checks.h"

#include "linear/polynomial.h"
#include "model/derived.h"
#include "model/linearize.h"

namespace hydroservo {
namespace {

double Feedforward(const LawOptions& o, const LawInput& in) {
  return o.velocity_feedforward_v_s_per_m * in.reference_rate_m_s +
         o.acceleration_feedforward_v_s2_per_m * in.reference_acceleration_m_s2;
}

// The PID's command before saturation: u = Kp e + I - Kd v + feedforward.
double PidCommandV(const LawOptions& o, const LawInput& in, double integral_v) {
  return o.kp_v_per_m * (in.reference_m - in.position_m) + integral_v -
         o.kd_v_s_per_m * in.velocity_m_s + Feedforward(o, in);
}

}  // namespace

std::string ToString(LawKind k) {
  switch (k) {
    case LawKind::kPid:
      return "pid";
    case LawKind::kStateFeedback:
      return "state_feedback";
    case LawKind::kSlidingMode:
      return "sliding_mode";
    case LawKind::kFeedbackLinearization:
      return "feedback_linearization";
  }
  return "?";
}

void LawOptions::Validate() const {
  RequirePositive("output_limit_v", output_limit_v);
  RequireNonNegative("kp_v_per_m", kp_v_per_m);
  RequireNonNegative("ki_v_per_m_s", ki_v_per_m_s);
  RequireNonNegative("kd_v_s_per_m", kd_v_s_per_m);
  RequirePositive("tracking_time_s", tracking_time_s);
  RequireFinite("velocity_feedforward_v_s_per_m", velocity_feedforward_v_s_per_m);
  RequireFinite("acceleration_feedforward_v_s2_per_m", acceleration_feedforward_v_s2_per_m);
  RequireFinite("kx_v_per_m", kx_v_per_m);
  RequireFinite("kv_v_s_per_m", kv_v_s_per_m);
  RequireFinite("kpl_v_per_pa", kpl_v_per_pa);
  RequirePositive("lambda_per_s", lambda_per_s);
  RequireNonNegative("switching_gain_v", switching_gain_v);
  RequirePositive("boundary_layer_m_s", boundary_layer_m_s);
  RequirePositive("velocity_gain_m_s_per_v", velocity_gain_m_s_per_v);
  RequirePositive("linearization_gain_per_s", linearization_gain_per_s);
}

double PidIntegralRate(const LawOptions& o, const LawInput& in, double integral_v) {
  return IntegralRateVPerS(o, in.reference_m - in.position_m, PidCommandV(o, in, integral_v));
}

double SampleLaw(const LawOptions& o, const PlantParameters* p, LawState& s, const LawInput& in,
                 double sample_period_s) {
  const double u = LawCommand(o, p, s, in);
  if (o.kind == LawKind::kPid && o.ki_v_per_m_s > 0.0)
    s.integral_v += PidIntegralRate(o, in, s.integral_v) * sample_period_s;
  return u;
}

double LawCommand(const LawOptions& o, const PlantParameters* plant, const LawState& s,
                  const LawInput& in) {
  const double e = in.reference_m - in.position_m;
  const double limit = o.output_limit_v;
  switch (o.kind) {
    case LawKind::kPid:
      return std::clamp(PidCommandV(o, in, s.integral_v), -limit, limit);
    case LawKind::kStateFeedback:
      return std::clamp(o.kx_v_per_m * e - o.kv_v_s_per_m * in.velocity_m_s -
                            o.kpl_v_per_pa * in.load_pressure_pa + Feedforward(o, in),
                        -limit, limit);
    case LawKind::kSlidingMode: {
      const double surface = (in.reference_rate_m_s - in.velocity_m_s) + o.lambda_per_s * e;
      const double equivalent =
          (in.reference_rate_m_s + o.lambda_per_s * e) / o.velocity_gain_m_s_per_v;
      const double switching =
          o.switching_gain_v * std::clamp(surface / o.boundary_layer_m_s, -1.0, 1.0);
      return std::clamp(equivalent + switching, -limit, limit);
    }
    case LawKind::kFeedbackLinearization: {
      const PlantParameters& p = *plant;
      const double v_star = in.reference_rate_m_s + o.linearization_gain_per_s * e;
      const double flow = p.piston_area_m2 * v_star + p.leakage_m3_per_s_pa * in.load_pressure_pa;
      // Eq. 4 solved for the spool: the drop across the metering edge that flow would use.
      const double sign = flow >= 0.0 ? 1.0 : -1.0;
      const double drop =
          std::max(p.supply_pressure_pa - sign * in.load_pressure_pa, p.transition_pressure_pa);
      const double spool = flow / (Derive(p).c0 * std::sqrt(drop));
      return std::clamp(spool / p.spool_gain_m_per_v(), -limit, limit);
    }
  }
  return 0.0;
}

LawOptions DesignLaw(LawKind kind, const PlantParameters& p) {
  LawOptions o;
  o.kind = kind;
  const Linearization lin = Linearize(p, {});
  o.velocity_gain_m_s_per_v = lin.velocity_gain_m_s_per_v;
  o.velocity_feedforward_v_s_per_m = 1.0 / lin.velocity_gain_m_s_per_v;
  if (kind == LawKind::kStateFeedback) {
    // Position, velocity, load pressure with the valve taken as static (x_v = k_u u): Ackermann's
    // formula for a slow real pole and a damped pair, the pressure feedback adding the damping
    // the hydraulic resonance lacks.
    const Eigen::Matrix3d a = lin.model.a.topLeftCorner(3, 3);
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    b(2) = lin.model.a(2, 3) * p.spool_gain_m_per_v();
    const std::vector<std::complex<double>> poles{{-20.0, 0.0}, {-300.0, 300.0}, {-300.0, -300.0}};
    const Polynomial phi = Polynomial::FromRoots(poles);
    Eigen::Matrix3d phi_a = Eigen::Matrix3d::Zero(), power = Eigen::Matrix3d::Identity();
    for (int k = 0; k <= 3; ++k) {
      phi_a += phi.coefficient(k) * power;
      power = power * a;
    }
    Eigen::Matrix3d controllability;
    controllability << b, a * b, a * a * b;
    const Eigen::RowVector3d k = Eigen::RowVector3d(0, 0, 1) * controllability.inverse() * phi_a;
    o.kx_v_per_m = k(0);
    o.kv_v_s_per_m = k(1);
    o.kpl_v_per_pa = k(2);
  }
  return o;
}

}  // namespace hydroservo
