#include "mcu/avr_targets.h"

namespace hydroservo {

AvrTarget& AvrTargets::Boot(const std::string& elf_path, const hs_pid_config& config,
                            double sample_period_s) {
  std::unique_ptr<AvrTarget>& target = loaded_[elf_path];
  if (!target) {
    target = std::make_unique<AvrTarget>(elf_path);
    ++loads_;
  }
  ++boots_;
  target->Boot(config, sample_period_s);
  return *target;
}

}  // namespace hydroservo
