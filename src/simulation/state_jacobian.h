#pragma once
// d(dx/dt)/dx of the integrated states, for the implicit methods (bdf, rosenbrock).

#include <cstddef>
#include <functional>

#include <Eigen/Core>

#include "model/plant.h"
#include "simulation/command_law.h"

namespace hydroservo {

/// The right-hand side of all integrated states at (t, x), as the integrator evaluates it.
using StateRhs = std::function<void(double t_s, const StateVector& x, StateVector& dxdt)>;

/// The n x n Jacobian of the first n states (the plant's, then the controller's) at (t_s, x) in
/// `mode` under `law`: the plant's automatic-differentiation Jacobian in the free mode
/// (Plant::Linearize is of that mode), with the command's dependence on the state (a continuous
/// law) by differences of the scalar command; a held mode's plant rows, and the controller's own
/// rows, by forward differences of `rhs` from f0 = rhs(t_s, x). A difference increment is
/// sqrt(eps) of the state's scale, max(|x_j|, atol_j / rtol).
Eigen::MatrixXd StateJacobian(const Plant& plant, const CommandLaw& law, PlantMode mode, double t_s,
                              const StateVector& x, const StateVector& f0, std::size_t n,
                              const StateVector& atol, double rtol, const StateRhs& rhs);

}  // namespace hydroservo
