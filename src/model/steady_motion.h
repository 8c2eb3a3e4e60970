#pragma once
// The operating point a linearization is taken at (Simulink's findop, Simscape's trim): the piston
// held at a position, or moving through it at a constant velocity, with every other state at rest
// and the command that holds it there.

#include "model/plant.h"

namespace hydroservo {

struct SteadyMotion {
  StateVector x{};         ///< the plant's states at the operating point
  double command_v = 0.0;  ///< the valve command that holds it
  int newton_iterations = 0;
};

/// Solves dx/dt = 0 for every state but the position (whose rate is the velocity) in the plant's
/// free mode, for the states other than position_m and velocity_m_s and the command, by damped
/// Newton iterations on the plant's automatic-differentiation Jacobian, started from `guess`.
/// A plant with pressure states (unit Pa) that start at 0 starts them from half the supply, where a
/// blocked valve leaves a symmetric cylinder; a spool at 0 starts
/// cracked open toward the motion (1 %, then 10 % and 40 %, of its stroke moving, past an
/// overlapped valve's closed band; 1e-6 of it at rest).
/// @throws std::invalid_argument for a position outside the stroke, when the plant has no
///         position_m or velocity_m_s state, the
///         iteration does not converge (the steady motion does not exist, or is not unique: a
///         closed valve with no leakage holds any pressures), or the command it needs lies beyond
///         the valve's (saying how far).
SteadyMotion FindSteadyMotion(const Plant& plant, const StateVector& guess, double position_m,
                              double velocity_m_s);

}  // namespace hydroservo
