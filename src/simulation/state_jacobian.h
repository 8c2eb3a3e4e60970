#pragma once
// d(dx/dt)/dx of the integrated states, for the implicit methods (bdf, rosenbrock).

#include "model/plant.h"
#include "simulation/plant_system.h"
#include "simulation/small_matrix.h"

namespace hydroservo {

/// The n x n Jacobian of f's n = f.integrated_states states (the plant's, then the controller's)
/// at (t_s, x) in f's mode under f's law, into `a` (inline storage: no heap): the plant's
/// automatic-differentiation Jacobian in the free mode (Plant::Linearize is of that mode), with the
/// command's dependence on the state (a continuous law) by differences of the scalar command; a
/// held mode's plant rows, and the controller's own rows, by forward differences of f from f0 =
/// f(t_s, x). A difference increment is sqrt(eps) of the state's scale, max(|x_j|, atol_j / rtol).
void StateJacobian(const PlantSystem& f, double t_s, const StateVector& x, const StateVector& f0,
                   const StateVector& atol, double rtol, SmallMatrix& a);

}  // namespace hydroservo
