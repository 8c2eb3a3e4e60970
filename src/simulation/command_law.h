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
        LawState unused;  // continuous laws keep no state (a PID's integral needs sampling)
        const LawInput in{signal->Value(t_s), signal->Rate(t_s), signal->Acceleration(t_s),
                          x[kPosition],       x[kVelocity],      x[kLoadPressure]};
        return LawCommand(*law, *plant, unused, in, 0.0);
      }
      case Kind::kHeld:
        break;
    }
    return held_v;
  }
  /// False when the command is constant over the interval (no need to watch it inside a step).
  bool varies() const { return kind != Kind::kHeld; }
};

}  // namespace hydroservo
