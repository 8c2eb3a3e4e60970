#pragma once
// The identification pipeline: each record detrended, the frequency response at its excited
// lines, a frequency-domain fit to start from (unstable poles reflected), and the output-error fit
// on the time data from each record's estimated start.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "identification/decimate_record.h"
#include "identification/detrend.h"
#include "identification/frf_estimate.h"
#include "identification/record.h"
#include "identification/tf_fit.h"

namespace hydroservo {

/// How the fit starts: from the frequency response at the excited lines (periodic excitation:
/// sine tests, multisines), from the records in the time domain (SRIVC: any input, chirps
/// included), or the first when every record's input is periodic and the second otherwise.
enum class IdentifyMethod { kAuto, kFrequency, kTime };

/// @throws std::invalid_argument naming the allowed names.
IdentifyMethod ParseIdentifyMethod(const std::string& name);

struct IdentifyOptions {
  ModelStructure structure;
  /// Transient left out of the frequency estimates (s, >= 0); unset: a fifth of each record, at
  /// most 2 s.
  std::optional<double> skip_s = std::nullopt;
  DetrendMode detrend = DetrendMode::kInitial;
  IdentifyMethod method = IdentifyMethod::kAuto;
  /// The input's dead time (s): rounded to whole samples. Ignored when estimate_delay is set.
  double delay_s = 0.0;
  /// Estimate the dead time in [0, max_delay_s] (time-domain fits of each whole-sample delay).
  bool estimate_delay = false;
  double max_delay_s = 0.05;
  /// The output-error fit's evaluation limit per parameter (FitOutputError), >= 1.
  int evaluations_per_parameter = kEvaluationsPerParameter;
  /// Records with more samples than this in all are fitted decimated (DecimateRecord, by the
  /// factor that brings them below it) when the model found on them lies within the decimated
  /// band, and on every sample otherwise; >= 100.
  std::size_t fit_samples_at_most = kFitSamplesAtMost;
  /// When given, runs before each start of the time-domain fit (FitTimeDomain) and each of the
  /// output-error fit's evaluations (FitOutputError), and may throw to stop the identification:
  /// Python checks for Ctrl-C there.
  std::function<void()> poll = {};
  /// @throws std::invalid_argument naming --skip-s when it is negative, --delay-s or
  ///         --max-delay-s when negative or not finite, evaluations_per_parameter below 1,
  ///         fit_samples_at_most below 100, and the structure's rules.
  void Validate() const;
};

/// What one record gave and what was taken out of it.
struct RecordReport {
  Removed removed;       ///< by the detrending
  EstimatedStart start;  ///< the model's estimated start on it (its y left empty)
  Linearity linearity;
  double fit_percent = 0.0;        ///< of `model`, from the estimated start
  double sum_squared_error = 0.0;  ///< sum of (y - y_model)^2 over the record, from that start
  std::size_t samples = 0;
};

struct IdentifyResult {
  /// The start the output-error fit refined: Levy + SK on the frequency response (stabilized),
  /// or the time-domain SRIVC estimate.
  TransferFunction output_error_start{Polynomial({0.0}), Polynomial({1.0})};
  bool time_domain = false;  ///< which of the two it was
  /// Why the time-domain start was tried, when chosen automatically: the frequency path's
  /// refusal, or a record whose input is not periodic.
  std::string time_domain_reason;
  /// Unstable poles of the Levy + SK fit reflected before OE; when there were any, the OE fit
  /// also starts from the best lower structure with a stable frequency-domain fit, padded with
  /// fast poles and zeros, and keeps the better of the two.
  int reflected_start_poles = 0;
  TransferFunction model{Polynomial({0.0}), Polynomial({1.0})};  ///< output error
  std::vector<FrfPoint> frf;          ///< every record's lines, by frequency
  std::vector<RecordReport> records;  ///< per estimation record, in order
  int output_error_iterations = 0;
  FitStatus output_error_status = FitStatus::kFailed;  ///< of the output-error fit kept
  /// What the fit itself found doubtful, one sentence each: an output-error fit that did not
  /// converge (its evaluation limit, a failure); on the time-domain path, a start (SRIVC) whose
  /// response to a record the output-error fit moved far from (an estimate the records did not
  /// pin down, refined into whatever minimum was nearest).
  std::vector<std::string> warnings;
  /// The records were fitted on every decimation-th sample (1: on all), and why, or why not
  /// when they were long enough to be (empty when they were not).
  std::size_t decimation = 1;
  std::string decimation_note;
  int delay_samples = 0;  ///< the input's dead time the model is fitted with
  double delay_s = 0.0;   ///< the same in seconds: the model is model(s) e^{-s delay_s}
  double mean_fit_percent() const;
  /// Akaike's criterion over the estimation records as MATLAB's aic: N ln(V) + 2 d, V the mean
  /// squared error over all N samples and d the structure's parameters (the constant N (ln 2 pi
  /// + 1) left out: it does not change the ranking).
  double aic(const ModelStructure& m) const;
};

/// @throws std::invalid_argument when the records excite too few frequencies for the structure,
///         or a line lies above a record's Nyquist frequency.
IdentifyResult Identify(const std::vector<IoRecord>& records, const IdentifyOptions& o);

/// On the time-domain path, a warning when the output-error fit's response to a record differs
/// from its start's by more than 10 % of the fit's spread: SRIVC's estimate is consistent under
/// noise and the fit only polishes it, so a fit that moved far from it found a minimum the
/// records do not pin down. nullopt when they agree.
std::optional<std::string> StartDisagreement(const std::vector<IoRecord>& records,
                                             const TransferFunction& start,
                                             const TransferFunction& fit);

/// The model on a record it was not fitted to: detrended as the estimation records, its input
/// delayed by o.delay_s (set it to the fit's delay_s), simulated from its estimated start.
RecordReport ValidateOn(const TransferFunction& model, IoRecord r, const IdentifyOptions& o);

/// The absolute time the frequency estimates of r start at.
double SkipFor(const IoRecord& r, std::optional<double> skip_s);

}  // namespace hydroservo
