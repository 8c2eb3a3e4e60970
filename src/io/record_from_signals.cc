#include "io/record_from_signals.h"

#include "io/record_csv.h"

namespace hydroservo {

IoRecord RecordFromSignals(const std::string& name, const SignalLog& signals) {
  const RecordColumns columns;
  const auto t = signals.Column(columns.time), u = signals.Column(columns.input),
             y = signals.Column(columns.output);
  return {name, {t.begin(), t.end()}, {u.begin(), u.end()}, {y.begin(), y.end()}};
}

}  // namespace hydroservo
