#include "study/loop_models.h"

#include <cmath>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>

#include "model/derived.h"
#include "model/linearize.h"
#include "model/plant_linearization.h"
#include "model/signal_names.h"
#include "model/two_chamber_derived.h"
#include "simulation/components.h"

namespace hydroservo {
namespace {

// The m a(v, P1) = A1 check of the force model: rounding of the Jacobian's entries only.
constexpr double kAreaShare = 1e-9;

struct Direction {
  const char* name;
  double velocity_m_s;
};

// Extending and retracting at kDirectionSpeedShare of each direction's full-opening speed.
std::vector<Direction> Directions(const TwoChamberParameters& p, const char* extend,
                                  const char* retract) {
  const TwoChamberDerived d = DeriveTwoChamber(p);
  return {{extend, kDirectionSpeedShare * d.extend_speed_m_s},
          {retract, -kDirectionSpeedShare * d.retract_speed_m_s}};
}

PlantLinearization LinearizeAt(const Scenario& s, const Plant& plant, double position_m,
                               double velocity_m_s) {
  const std::vector<StateInfo> states(plant.states().begin(), plant.states().end());
  return LinearizePlant(
      plant, FindSteadyMotion(plant, InitialState(s, plant, states), position_m, velocity_m_s));
}

const TwoChamberOptions& RequireTwoChamber(const Scenario& s, const char* job) {
  const auto* two = std::get_if<TwoChamberOptions>(&s.plant);
  if (!two)
    throw std::invalid_argument(fmt::format(
        "{} needs the two-chamber plant ([plant] kind = \"two_chamber\"), whose chamber pressures "
        "give the piston force",
        job));
  return *two;
}

}  // namespace

std::vector<LoopModel> PositionLoopModels(const Scenario& s,
                                          const std::vector<double>& positions_m) {
  if (const PlantParameters* paper = s.paper_plant()) {
    // Its volumes do not depend on the position: at rest (the least damped: the closed spool
    // adds no flow-pressure coefficient) and moving either way at kDirectionSpeedShare of the
    // no-load speed, where the loop works.
    const std::unique_ptr<Plant> plant = MakePlant(s);
    const double v_m_s = kDirectionSpeedShare * Derive(*paper).no_load_speed_m_s;
    std::vector<LoopModel> models{{"at rest", Linearize(*paper, {}).full}};
    for (const Direction& d : {Direction{"extending", v_m_s}, Direction{"retracting", -v_m_s}})
      models.push_back({fmt::format("{} at {:.4g} m/s", d.name, d.velocity_m_s),
                        LinearizeAt(s, *plant, 0.0, d.velocity_m_s).full});
    return models;
  }
  const TwoChamberOptions& two = RequireTwoChamber(s, "the position loop's model");
  const std::unique_ptr<Plant> plant = MakePlant(s);
  std::vector<LoopModel> models;
  for (double x : positions_m)
    for (const Direction& d : Directions(two.parameters, "extending", "retracting"))
      models.push_back({fmt::format("{} at {:.4g} m/s, x = {:.4g} m", d.name, d.velocity_m_s, x),
                        LinearizeAt(s, *plant, x, d.velocity_m_s).full});
  return models;
}

double PressPositionM(const Scenario& s) {
  const TwoChamberOptions& two = RequireTwoChamber(s, "the force loop");
  const auto* cycle = std::get_if<PressCycleOptions>(&s.controller);
  if (!cycle)
    throw std::invalid_argument(
        "the force loop is the press cycle's: [controller] kind = \"press_cycle\"");
  const ExternalForce* workpiece = two.external_force.workpiece();
  if (workpiece == nullptr)
    throw std::invalid_argument(
        "the force loop's model presses a workpiece: [external_force] kind = \"workpiece\" "
        "(its stiffness sets the loop's gain)");
  const ExternalForce& f = *workpiece;
  double x_m = f.workpiece_position_m + cycle->press_force_n / f.workpiece_stiffness_n_per_m;
  // Other terms beside the workpiece (a tool's weight, a second part): the piston holds their sum
  // at rest, so the point is the root of sum F_i(x, 0) = F, by bisection from the contact, where
  // the sum rises with x (time tables at t = 0).
  if (two.external_force.terms.size() > 1) {
    const auto excess_n = [&](double x) {
      return two.external_force.Force(0.0, x, 0.0) - cycle->press_force_n;
    };
    double lo = f.workpiece_position_m, hi = two.parameters.half_stroke_m;
    if (excess_n(lo) >= 0.0)
      throw std::invalid_argument(fmt::format(
          "the external forces reach press_force_n = {:g} N before the workpiece is touched: the "
          "force loop has no press point",
          cycle->press_force_n));
    x_m = hi;  // beyond the stroke unless a root lies within it
    if (excess_n(hi) >= 0.0) {
      for (int i = 0; i < 200 && hi - lo > 1e-12 * (1.0 + std::abs(hi)); ++i) {
        const double mid = 0.5 * (lo + hi);
        (excess_n(mid) < 0.0 ? lo : hi) = mid;
      }
      x_m = 0.5 * (lo + hi);
    }
  }
  if (!(x_m < two.parameters.half_stroke_m))
    throw std::invalid_argument(fmt::format(
        "the press point x_w + F / k_w = {:.4g} m lies beyond the stroke ({:g} m): the piston "
        "cannot press {:g} N on this workpiece",
        x_m, two.parameters.half_stroke_m, cycle->press_force_n));
  return x_m;
}

std::vector<LoopModel> ForceLoopModels(const Scenario& s) {
  const double x_m = PressPositionM(s);
  const TwoChamberParameters& p = std::get<TwoChamberOptions>(s.plant).parameters;
  const std::unique_ptr<Plant> plant = MakePlant(s);
  const int v = plant->StateIndex(signal_name::kVelocityMS),
            p1 = plant->StateIndex(signal_name::kCapPressurePa),
            p2 = plant->StateIndex(signal_name::kRodPressurePa),
            x = plant->StateIndex(signal_name::kPositionM);
  std::vector<LoopModel> models;
  for (const Direction& d : Directions(p, "pressing on", "easing off")) {
    const PlantLinearization lin = LinearizeAt(s, *plant, x_m, d.velocity_m_s);
    // m v' = A1 P1 - A2 P2 - (friction, spring, workpiece in x and v): the piston force is
    // F = m (v' - a_vx x - a_vv v), so F(s) = m (s^2 - a_vv s - a_vx) X(s), exact for the
    // linearization when the chamber pressures enter v' through the areas alone (no seal
    // friction f_p (P1 + P2)).
    const Eigen::MatrixXd& a = lin.model.a;
    if (!(std::abs(p.mass_kg * a(v, p1) - p.cap_area_m2) <= kAreaShare * p.cap_area_m2 &&
          std::abs(p.mass_kg * a(v, p2) + p.rod_side_area_m2) <= kAreaShare * p.cap_area_m2))
      throw std::invalid_argument(
          "the force loop's model needs the chamber pressures to act through the areas alone: "
          "seal_friction_n_per_pa = 0");
    const Polynomial mechanics = Polynomial({1.0, -a(v, v), -a(v, x)}) * p.mass_kg;
    models.push_back({fmt::format("{} at {:.4g} m/s, x = {:.5g} m", d.name, d.velocity_m_s, x_m),
                      TransferFunction(lin.full.num() * mechanics, lin.full.den())});
  }
  return models;
}

double VelocityGain(const TransferFunction& g) {
  const Polynomial& den = g.den();
  if (den.coefficient(0) != 0.0 || den.coefficient(1) == 0.0)
    throw std::invalid_argument(
        "the position model has no single free integrator (a spring holds the piston): no "
        "velocity gain K_v to design with");
  return g.num().coefficient(0) / den.coefficient(1);
}

}  // namespace hydroservo
