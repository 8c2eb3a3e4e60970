#pragma once
// The few columns of a run that its figures of merit read, kept while the rest streams to disk:
// a run of 2e6 rows holds 5 columns of the paper's plant (80 MB) rather than its 9 and their CSV
// text (some 500 MB).

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "simulation/signal_log.h"
#include "simulation/signal_sink.h"

namespace hydroservo {

/// The signals ComputeMetrics, ComputeForceMetrics (the press verdict and dwell included),
/// EndStopContacts, ComputeSupplyExtremes and ResultWarnings read: a metric that reads another must
/// add it here.
std::span<const std::string_view> MetricSignalNames();

/// A sink that keeps the columns named in MetricSignalNames (and also_keep) that the run has, in
/// their order in the run's rows. Why columns rather than online accumulators: the step metrics
/// need the whole position trace after the step (the final value, known last, sets the rise levels
/// and the settling band, and the limit-cycle test reads the last quarter of the rows), and so does
/// the press verdict its force; keeping the columns reuses the very code an in-memory run's metrics
/// use, so the two give the same bytes by construction.
class KeptSignals final : public SignalSink {
 public:
  /// `also_keep`: columns a caller reads besides the metrics' (experiment's records: command_v).
  explicit KeptSignals(std::vector<std::string> also_keep = {})
      : also_keep_(std::move(also_keep)) {}
  void Begin(const std::vector<std::string>& names, std::size_t expected_rows) override;
  void Append(std::span<const double> row) override;

  const SignalLog& log() const { return log_; }
  /// The kept log, moved out: the sink is empty afterwards.
  SignalLog Take() { return std::move(log_); }

 private:
  std::vector<std::string> also_keep_;
  std::vector<std::size_t> kept_;  // the kept columns' indices in a row
  std::vector<double> row_;
  SignalLog log_;
};

}  // namespace hydroservo
