#include "identification/model_checks.h"

#include <cmath>
#include <complex>

#include <fmt/format.h>

namespace hydroservo {
namespace {

std::string Show(std::complex<double> z) {
  if (z.imag() == 0.0) return fmt::format("{:.4g}", z.real());
  return fmt::format("{:.4g} {} {:.4g}j", z.real(), z.imag() < 0 ? '-' : '+', std::abs(z.imag()));
}

}  // namespace

std::vector<std::string> CheckModel(const TransferFunction& model, const ModelStructure& m,
                                    double estimation_fit_percent,
                                    std::optional<double> validation_fit_percent,
                                    const ModelCheckLimits& limits) {
  std::vector<std::string> warnings;
  std::vector<std::complex<double>> poles = model.Poles();
  // The requested integrator is an exact root at zero (Roots splits those off exactly).
  if (m.integrator)
    for (auto it = poles.begin(); it != poles.end(); ++it)
      if (*it == 0.0) {
        poles.erase(it);
        break;
      }
  for (const auto& p : poles) {
    if (p.imag() < 0.0 || p.real() < -limits.boundary_damping * std::abs(p)) continue;
    if (p.real() >= 0.0)
      warnings.push_back(fmt::format(
          "pole {} is {}: the model's response grows without bound (lower --order or --zeros)",
          Show(p), p.real() > 0.0 ? "in the right half-plane" : "on the imaginary axis"));
    else
      warnings.push_back(fmt::format(
          "pole {} is damped less than {:g} %: the fit is pressed against the stability boundary "
          "(lower --order or --zeros)",
          Show(p), 100 * limits.boundary_damping));
  }
  for (const auto& z : model.Zeros())
    for (const auto& p : model.Poles())
      if (z.imag() >= 0.0 && std::abs(p) > 0.0 &&
          std::abs(p - z) < limits.cancellation_relative * std::abs(p)) {
        warnings.push_back(fmt::format(
            "pole {} and zero {} nearly cancel (closer than {:g} % of the pole): the data do not "
            "support that many poles and zeros (lower --order and --zeros)",
            Show(p), Show(z), 100 * limits.cancellation_relative));
        break;
      }
  if (estimation_fit_percent < 0.0)
    warnings.push_back(fmt::format(
        "the fit on the estimation data is {:.4g} %: the model is worse than the data's mean",
        estimation_fit_percent));
  if (validation_fit_percent &&
      *validation_fit_percent < estimation_fit_percent - limits.validation_drop_percent)
    warnings.push_back(fmt::format(
        "the validation fit {:.4g} % is more than {:g} points below the estimation fit {:.4g} %: "
        "the model does not generalize (a lower order, or estimation data that excite more)",
        *validation_fit_percent, limits.validation_drop_percent, estimation_fit_percent));
  return warnings;
}

std::vector<std::string> PolesBeyondExcitation(const TransferFunction& model,
                                               double highest_excited_rad_s) {
  std::vector<std::string> warnings;
  for (const auto& p : model.Poles()) {
    const double w = std::abs(p);
    if (p.imag() < 0.0 || w == 0.0) continue;
    const double damping = -p.real() / w;
    const bool fast = w > 10.0 * highest_excited_rad_s;
    const bool undamped_resonance =
        p.imag() > 0.0 && damping < 0.05 && w > 3.0 * highest_excited_rad_s;
    if (fast || undamped_resonance)
      warnings.push_back(fmt::format(
          "pole {} ({:.4g} rad/s{}) lies {:.3g} times above the highest excited frequency {:.4g} "
          "rad/s: the records do not determine it (lower --order, or excite up to it)",
          Show(p), w, p.imag() > 0.0 ? fmt::format(", damping {:.2g}", damping) : "",
          w / highest_excited_rad_s, highest_excited_rad_s));
  }
  return warnings;
}

std::vector<std::string> NonlinearRecords(const std::vector<Linearity>& linearity,
                                          const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (std::size_t i = 0; i < linearity.size(); ++i)
    if (linearity[i].defined && linearity[i].distortion_percent > kMostDistortionPercent)
      out.push_back(fmt::format(
          "{} is visibly nonlinear: {:.3g} % of its output is at lines the input does not excite "
          "(above {:g} %: a saturating valve, a rate limit, friction, or noise as large); a linear "
          "model describes "
          "it only in part, however well it fits; a smaller amplitude keeps the loop linear",
          names[i], linearity[i].distortion_percent, kMostDistortionPercent));
  return out;
}

}  // namespace hydroservo
