#pragma once

#include <Eigen/Dense>

namespace hydroservo {

/// Parlett-Reinsch balancing in place: a diagonal similarity (powers of 2, so exact) that evens
/// out row and column norms. Eigenvalues stay the same and are computed far more accurately for
/// matrices whose entries span many orders, as companion matrices and hydraulic models do.
void Balance(Eigen::MatrixXd& a);

}  // namespace hydroservo
