#pragma once
// Discrete-time models as MATLAB's System Identification Toolbox names them: ARX
// A(q) y = B(q) u(t - nk) + e by linear least squares, and output error y = B(q)/F(q) u(t - nk)
// + e by Levenberg-Marquardt from the ARX estimate, each with its continuous equivalent (the
// inverse of the zero-order hold) when one exists.

#include <optional>
#include <string>
#include <vector>

#include "identification/fit_status.h"
#include "identification/record.h"
#include "linear/transfer_function.h"

namespace hydroservo {

enum class DiscreteModel { kArx, kOutputError };

/// @throws std::invalid_argument naming the allowed names.
DiscreteModel ParseDiscreteModel(const std::string& name);

/// na poles (ARX's A, OE's F), nb coefficients of B, nk samples of delay (>= 0).
struct DiscreteOrders {
  int na = 2;
  int nb = 2;
  int nk = 1;
  /// @throws std::invalid_argument naming --na, --nb or --nk and the rule.
  void Validate() const;
};

struct DiscreteFit {
  /// B(z) / A(z) in positive powers of z with the records' sample time: z^-nk (b1 + b2 z^-1 + ...)
  /// / (1 + a1 z^-1 + ...).
  TransferFunction model{Polynomial({0.0}), Polynomial({1.0})};
  std::vector<double> fit_percent;  ///< per record, the model simulated from rest
  /// How the output-error fit's Levenberg-Marquardt ended; nullopt for ARX (linear least
  /// squares, solved directly).
  std::optional<FitStatus> status;
  std::optional<TransferFunction> continuous;  ///< d2c (zoh), when it exists
  std::string no_continuous_because;           ///< else why not
};

/// Jointly over the records (from rest, detrended so, one uniform sample step); output error
/// from the ARX estimate with at most evaluations_per_parameter (na + nb + 1) evaluations.
/// @throws std::invalid_argument when the records are not uniformly sampled with one step or are
///         too short for the orders, or evaluations_per_parameter < 1.
DiscreteFit FitDiscrete(const std::vector<IoRecord>& records, DiscreteModel kind,
                        const DiscreteOrders& orders,
                        int evaluations_per_parameter = kEvaluationsPerParameter);

}  // namespace hydroservo
