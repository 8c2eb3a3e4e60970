#pragma once
// What drives the valve during one integration interval.

#include "control/continuous_pd.h"
#include "control/control_law.h"
#include "model/servo_plant.h"
#include "simulation/reference.h"

namespace hydroservo {

/// The valve command as a function of time and plant state over one interval: held by a
/// sampled controller, a continuous PD on the true state, or an open-loop waveform.
struct CommandLaw {
  enum class Kind { kHeld, kContinuousPd, kOpenLoop, kContinuousLaw };
  Kind kind = Kind::kHeld;
  double held_v = 0.0;
  const ContinuousPdOptions* pd = nullptr;  ///< kContinuousPd
  const Reference* signal = nullptr;        ///< position reference (PD) or command in V (open loop)
  const LawOptions* law = nullptr;          ///< kContinuousLaw, with the plant it needs
  const PlantParameters* plant = nullptr;

  double Command(double t_s, const PlantState& x) const {
    switch (kind) {
      case Kind::kContinuousPd:
        return ContinuousPdCommand(*pd, signal->Value(t_s), x[kPosition], x[kVelocity]);
      case Kind::kOpenLoop:
        return signal->Value(t_s);
      case Kind::kContinuousLaw: {
        LawState state{x[kControllerIntegral]};  // a PID's integral is a state of the ODE
        return LawCommand(*law, *plant, state, Input(t_s, x), 0.0);
      }
      case Kind::kHeld:
        break;
    }
    return held_v;
  }
  /// d/dt of the controller's own state x6: a continuous PID's integral term, else 0.
  double IntegralRate(double t_s, const PlantState& x) const {
    if (kind != Kind::kContinuousLaw || law->kind != LawKind::kPid || law->ki_v_per_m_s == 0.0)
      return 0.0;
    return PidIntegralRate(*law, Input(t_s, x), x[kControllerIntegral]);
  }
  LawInput Input(double t_s, const PlantState& x) const {
    return {signal->Value(t_s), signal->Rate(t_s), signal->Acceleration(t_s),
            x[kPosition],       x[kVelocity],      x[kLoadPressure]};
  }
  /// False when the command is constant over the interval (no need to watch it inside a step).
  bool varies() const { return kind != Kind::kHeld; }
};

}  // namespace hydroservo
