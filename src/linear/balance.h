#pragma once

#include <Eigen/Dense>

#include "linear/state_space.h"

namespace hydroservo {

/// Parlett-Reinsch balancing in place: a diagonal similarity (powers of 2, so exact) that evens
/// out row and column norms. Eigenvalues stay the same and are computed far more accurately for
/// matrices whose entries span many orders, as companion matrices and hydraulic models do.
void Balance(Eigen::MatrixXd& a);

/// The realization with A balanced by diagonal similarity (powers of 2, as LAPACK's gebal), B and
/// C scaled with it: a companion form holds coefficients from 1 to 1e20 or more and its matrix
/// exponential loses most digits; the balanced one has the same response to the digit.
StateSpace Balanced(StateSpace s);

}  // namespace hydroservo
