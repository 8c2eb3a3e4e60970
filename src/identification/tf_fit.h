#pragma once
// Continuous transfer functions fitted to data: to frequency-response points (Levy's linear least
// squares refined by Sanathanan-Koerner iterations) and to time records (output error,
// Levenberg-Marquardt), with MATLAB compare's fit %.

#include <functional>
#include <stdexcept>
#include <utility>
#include <vector>

#include "identification/fit_status.h"
#include "identification/frf_estimate.h"
#include "identification/record.h"
#include "linear/state_space.h"
#include "linear/transfer_function.h"

namespace hydroservo {

/// The highest denominator order a fit takes: each front end (the CLI's --order, Python's
/// order=) checks against it and names its own argument.
inline constexpr int kMaxDenominatorOrder = 10;

struct ModelStructure {
  int den_order = 3;        ///< denominator degree, the integrator included
  int num_order = 0;        ///< numerator degree (zeros)
  bool integrator = false;  ///< a known pole at s = 0 (the cylinder)
  /// @throws std::invalid_argument when the orders do not make a proper model.
  void Validate() const;
  int parameters() const { return num_order + 1 + den_order - (integrator ? 1 : 0); }
};

/// Minimizes sum |A(jw) G(jw) - B(jw)|^2 / |A_prev(jw) G(jw)|^2 (relative error, A monic),
/// starting from Levy's A_prev = 1. Frequencies are scaled by their geometric mean for
/// conditioning.
TransferFunction FitFrequencyResponse(const std::vector<FrfPoint>& points, const ModelStructure& m,
                                      int iterations = 30);

/// Fewer frequencies than a structure's coefficients need: no data fix them, in either domain.
class TooFewFrequencies : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// FitFrequencyResponse's check of the structure and of the points' count alone.
/// @throws std::invalid_argument as FitFrequencyResponse does for the structure,
///         TooFewFrequencies for the count.
void CheckFrequencyPointCount(std::size_t points, const ModelStructure& m);

/// `g` with the roots of its denominator in the right half-plane reflected into the left
/// (p -> -conj(p): the magnitude response is kept), the known integrator left where it is: the
/// continuous-time form of MATLAB's polystab, so that an output-error fit starts from a model
/// whose simulation does not diverge.
/// @returns the model and how many poles were reflected.
std::pair<TransferFunction, int> ReflectUnstablePoles(const TransferFunction& g,
                                                      const ModelStructure& m);

/// The model's output from rest for a record's input, held between samples (zero-order hold).
std::vector<double> SimulateRecord(const TransferFunction& g, const IoRecord& r);

/// SimulateRecord's recursion one sample at a time (balanced realization, exact zero-order
/// hold), for callers that use each output once and need not store the record's.
class HeldSimulation {
 public:
  explicit HeldSimulation(const TransferFunction& g);
  /// The output at the current sample for the input u held from it.
  double Output(double u) const;
  /// To the next sample, dt_s after the current one, the input u held over it.
  void Advance(double u, double dt_s);

 private:
  StateSpace s_;
  double dt_cached_s_ = -1.0;
  // Row-major copies: at a few states Eigen's dynamic-size products cost more in dispatch than
  // in arithmetic, and a record has 1e5 samples.
  std::vector<double> phi_, gamma_, c_, x_, next_;
};

/// The model's output from the start that fits the record best: the initial state and a constant
/// input offset (the command that holds the plant still, a valve's null offset) solved by linear
/// least squares for the given model, as MATLAB's compare estimates initial conditions. An
/// integrating model's initial state takes up any offset of the position, and the input offset
/// the drift it makes.
struct EstimatedStart {
  std::vector<double> y;      ///< the model's output
  double input_offset = 0.0;  ///< c in y = G (u + c)
  double initial_output = 0.0;
};
EstimatedStart SimulateFromEstimatedStart(const TransferFunction& g, const IoRecord& r);

/// |y - mean(y)|^2: the output's spread that the fit % and the output-error costs are relative to.
double SquaredSpread(const std::vector<double>& y);

/// 100 (1 - |y - y_model| / |y - mean(y)|), as MATLAB's compare.
double FitPercent(const std::vector<double>& y, const std::vector<double>& y_model);

/// sum over the records of |y - y_model|^2 / |y - mean(y)|^2, each simulated from its estimated
/// start: what FitOutputError minimizes.
double SimulationCost(const std::vector<IoRecord>& records, const TransferFunction& g);

struct OutputErrorResult {
  TransferFunction model;
  int iterations = 0;
  double cost = 0.0;                      ///< SimulationCost of `model`
  FitStatus status = FitStatus::kFailed;  ///< how Levenberg-Marquardt ended
};

/// Refines `initial` to minimize the simulation error over the records (Eigen's
/// Levenberg-Marquardt on coefficients relative to the initial ones), each record simulated from
/// its estimated start (SimulateFromEstimatedStart: the linear parameters projected out), over
/// stable models only: a trial model's unstable poles are reflected into the left half-plane.
/// At most evaluations_per_parameter (parameters + 1) evaluations; the last iterate is returned
/// whatever the status. `poll`, when given, runs before each evaluation (one simulation of the
/// records) and may throw to stop the fit (Python checks for Ctrl-C there).
/// @throws std::invalid_argument when evaluations_per_parameter < 1; what `poll` throws.
OutputErrorResult FitOutputError(const std::vector<IoRecord>& records,
                                 const TransferFunction& initial, const ModelStructure& m,
                                 int evaluations_per_parameter = kEvaluationsPerParameter,
                                 const std::function<void()>& poll = {});

}  // namespace hydroservo
