#pragma once
// A control law evaluated continuously on the plant's true signals; a PID's integral is the
// controller's continuous state, integrated with the plant.

#include "control/continuous_controller.h"
#include "control/sampled_law.h"

namespace hydroservo {

class ContinuousLawController final : public ContinuousController {
 public:
  /// `paper_plant` as for SampledLawController.
  /// @throws std::invalid_argument when the plant lacks a signal the law reads.
  ContinuousLawController(const LawOptions& o, const Plant& plant,
                          const PlantParameters* paper_plant);

  std::span<const StateInfo> continuous_states() const override;
  double Command(const ReferenceSample& r, const PlantSignals& y,
                 std::span<const double> xc) const override;
  void ContinuousDerivatives(const ReferenceSample& r, const PlantSignals& y,
                             std::span<const double> xc, std::span<double> dxc) const override;

 private:
  LawInput Input(const ReferenceSample& r, const PlantSignals& y) const;

  LawOptions o_;
  const PlantParameters* paper_plant_;
  bool integrates_;  // a PID with Ki > 0
  int position_, velocity_;
  int load_pressure_;  // -1 when the law does not read it
};

}  // namespace hydroservo
