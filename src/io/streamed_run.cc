#include "io/streamed_run.h"

#include <algorithm>

#include "io/signals_csv.h"
#include "model/signal_names.h"
#include "simulation/kept_signals.h"

namespace hydroservo {
namespace {

// The rows as CSV into the file, and the metrics' columns into memory.
class StreamedSignals final : public SignalSink {
 public:
  StreamedSignals(AtomicFile& file, std::vector<std::string> also_keep)
      : file_(file), kept_(std::move(also_keep)) {}

  void Begin(const std::vector<std::string>& names, std::size_t expected_rows) override {
    file_.Write(SignalsCsvHeader(names));
    const auto time = std::find(names.begin(), names.end(), signal_name::kTimeS);
    time_column_ = time == names.end() ? -1 : static_cast<int>(time - names.begin());
    kept_.Begin(names, expected_rows);
  }
  void Append(std::span<const double> row) override {
    text_.clear();
    AppendSignalsCsvRow(text_, row, time_column_);
    file_.Write(text_);
    kept_.Append(row);
  }
  SignalLog TakeKept() { return kept_.Take(); }

 private:
  AtomicFile& file_;
  int time_column_ = -1;
  std::string text_;  // one row's text, its capacity reused
  KeptSignals kept_;
};

}  // namespace

SimulationResult SimulateStreamed(const Scenario& s, AtomicFile& signals_csv,
                                  SimulateOptions options, std::vector<std::string> also_keep) {
  StreamedSignals sink(signals_csv, std::move(also_keep));
  options.record_signals = true;
  options.signal_sink = &sink;
  SimulationResult r = Simulate(s, options);
  r.signals = sink.TakeKept();
  return r;
}

}  // namespace hydroservo
