#include "model/external_force.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace hydroservo {

double ExternalForce::TableForce(double t_s) const {
  if (t_s <= times_s.front()) return forces_n.front();
  if (t_s >= times_s.back()) return forces_n.back();
  // First time above t_s: t_s lies in [times_s[i - 1], times_s[i]).
  const std::size_t i = static_cast<std::size_t>(
      std::upper_bound(times_s.begin(), times_s.end(), t_s) - times_s.begin());
  const double share = (t_s - times_s[i - 1]) / (times_s[i] - times_s[i - 1]);
  return forces_n[i - 1] + share * (forces_n[i] - forces_n[i - 1]);
}

bool ExternalForces::time_varying() const {
  return std::any_of(terms.begin(), terms.end(),
                     [](const ExternalForce& f) { return f.kind == ExternalForceKind::kTable; });
}

const ExternalForce* ExternalForces::workpiece() const {
  for (const ExternalForce& f : terms)
    if (f.kind == ExternalForceKind::kWorkpiece) return &f;
  return nullptr;
}

void Validate(const ExternalForces& f, double half_stroke_m, const std::string& where) {
  if (f.terms.empty())
    throw std::invalid_argument((where.empty() ? "" : where + ": ") +
                                "external_force holds no force (give one term, kind = \"none\" "
                                "for none)");
  for (const ExternalForce& term : f.terms) Validate(term, half_stroke_m, where);
}

void Validate(const ExternalForce& f, double half_stroke_m, const std::string& where) {
  const std::string prefix = where.empty() ? "" : where + ": ";
  const auto fail = [&](const std::string& what) { throw std::invalid_argument(prefix + what); };
  switch (f.kind) {
    case ExternalForceKind::kNone:
      return;
    case ExternalForceKind::kConstant:
      if (!std::isfinite(f.force_n))
        fail(fmt::format("{} = {:g} N must be finite", kExternalForceKey, f.force_n));
      return;
    case ExternalForceKind::kTable: {
      if (f.times_s.empty()) fail(fmt::format("{} must hold at least one time", kExternalTimesKey));
      if (f.times_s.size() != f.forces_n.size())
        fail(fmt::format("{} has {} entries but {} has {}: one force per time", kExternalTimesKey,
                         f.times_s.size(), kExternalForcesKey, f.forces_n.size()));
      for (std::size_t i = 0; i < f.times_s.size(); ++i) {
        if (!std::isfinite(f.times_s[i]))
          fail(fmt::format("{}[{}] = {:g} s must be finite", kExternalTimesKey, i, f.times_s[i]));
        if (!std::isfinite(f.forces_n[i]))
          fail(fmt::format("{}[{}] = {:g} N must be finite", kExternalForcesKey, i, f.forces_n[i]));
        if (i > 0 && !(f.times_s[i] > f.times_s[i - 1]))
          fail(fmt::format(
              "{}[{}] = {:g} s must be greater than {}[{}] = {:g} s (times strictly "
              "increasing)",
              kExternalTimesKey, i, f.times_s[i], kExternalTimesKey, i - 1, f.times_s[i - 1]));
      }
      return;
    }
    case ExternalForceKind::kWorkpiece:
      if (!(std::abs(f.workpiece_position_m) < half_stroke_m))
        fail(
            fmt::format("{} = {:g} m must lie inside the stroke (-{:g}, {:g}) m (half_stroke_m "
                        "= {:g} m)",
                        kWorkpiecePositionKey, f.workpiece_position_m, half_stroke_m, half_stroke_m,
                        half_stroke_m));
      if (!(f.workpiece_stiffness_n_per_m > 0.0) || !std::isfinite(f.workpiece_stiffness_n_per_m))
        fail(fmt::format("{} = {:g} N/m violates the rule > 0", kWorkpieceStiffnessKey,
                         f.workpiece_stiffness_n_per_m));
      if (!(f.workpiece_damping_n_s_per_m2 >= 0.0) ||
          !std::isfinite(f.workpiece_damping_n_s_per_m2))
        fail(fmt::format("{} = {:g} N s/m^2 violates the rule >= 0", kWorkpieceDampingKey,
                         f.workpiece_damping_n_s_per_m2));
      return;
  }
}

}  // namespace hydroservo
