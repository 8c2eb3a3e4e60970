#pragma once
// A plant's Jacobians, apart from plant.h: only the translation units that linearize parse Eigen.

#include <Eigen/Dense>

namespace hydroservo {

/// The Jacobians of the derivatives at an operating point: dx/dt = A dx + B du.
struct PlantJacobian {
  Eigen::MatrixXd a;  ///< d(dx/dt)/dx, states x states
  Eigen::VectorXd b;  ///< d(dx/dt)/du, the valve command (V)
};

}  // namespace hydroservo
