#include "simulation/kept_signals.h"

#include <algorithm>
#include <array>

#include "model/signal_names.h"

namespace hydroservo {

std::span<const std::string_view> MetricSignalNames() {
  static constexpr std::array<std::string_view, 11> kNames{
      signal_name::kTimeS, signal_name::kReferenceM, signal_name::kPositionM,
      signal_name::kVelocityMS, signal_name::kLoadPressurePa, signal_name::kCapPressurePa,
      signal_name::kRodPressurePa, signal_name::kPistonForceN, signal_name::kExternalForceN,
      // ComputeSupplyExtremes'
      signal_name::kSupplyPressurePa, signal_name::kAccumulatorOilVolumeM3};
  return kNames;
}

void KeptSignals::Begin(const std::vector<std::string>& names, std::size_t expected_rows) {
  const std::span<const std::string_view> wanted = MetricSignalNames();
  std::vector<std::string> kept_names;
  kept_.clear();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (std::find(wanted.begin(), wanted.end(), names[i]) != wanted.end() ||
        std::find(also_keep_.begin(), also_keep_.end(), names[i]) != also_keep_.end()) {
      kept_.push_back(i);
      kept_names.push_back(names[i]);
    }
  log_ = SignalLog(std::move(kept_names));
  log_.reserve(expected_rows);
  row_.resize(kept_.size());
}

void KeptSignals::Append(std::span<const double> row) {
  for (std::size_t k = 0; k < kept_.size(); ++k) row_[k] = row[kept_[k]];
  log_.Append(row_);
}

}  // namespace hydroservo
