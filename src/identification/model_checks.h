#pragma once
// Checks of a fitted model that a user should not miss: a fit can converge to a model that is
// unstable, over-parameterized, or good only on the data it was fitted to.

#include <optional>
#include <string>
#include <vector>

#include "identification/frf_estimate.h"
#include "identification/tf_fit.h"
#include "linear/transfer_function.h"

namespace hydroservo {

struct ModelCheckLimits {
  /// A pole damped less than this (-Re p / |p|) sits at the stability boundary the output-error
  /// fit enforces: the data asked for an unstable pole there (hydraulic modes are damped far more).
  double boundary_damping = 1e-3;
  /// A pole and a zero closer than this fraction of the pole's magnitude nearly cancel: their
  /// pair changes the response by about that fraction, within a fit's scatter.
  double cancellation_relative = 0.05;
  /// A validation fit more than this many points below the estimation fit: the model fits the
  /// estimation data's noise or nonlinearity, not the plant.
  double validation_drop_percent = 10.0;
};

/// Warnings, one sentence each: poles with Re p >= 0 (or damped less than boundary_damping) other
/// than the requested integrator, near
/// pole-zero cancellations, a negative estimation fit, a validation fit far below the estimation
/// fit.
std::vector<std::string> CheckModel(const TransferFunction& model, const ModelStructure& m,
                                    double estimation_fit_percent,
                                    std::optional<double> validation_fit_percent,
                                    const ModelCheckLimits& limits = {});

/// Warnings for poles the excitation cannot determine: faster than 10 times the highest excited
/// frequency, or a pair damped less than 0.05 beyond 3 times it (a resonance the records never
/// approach, whose frequency and damping are the fit's guess).
std::vector<std::string> PolesBeyondExcitation(const TransferFunction& model,
                                               double highest_excited_rad_s);

/// Above this distortion (the non-excited lines' share, in %) a record is not a linear system's
/// response: a saturating valve or a rate-limited loop distorts by tens of percent, a linear
/// loop under a logger's noise by a few.
inline constexpr double kMostDistortionPercent = 5.0;

/// A warning for each record whose distortion exceeds kMostDistortionPercent: a linear model
/// fits such a record only in part, however its fit reads. `names` are the records' names.
std::vector<std::string> NonlinearRecords(const std::vector<Linearity>& linearity,
                                          const std::vector<std::string>& names);

}  // namespace hydroservo
