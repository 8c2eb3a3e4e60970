// The closed-loop case: a step record of the paper's loop (reference in, position out),
// fitted in the time domain, against the poles of the analytic linearization's closed loop.

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "identification/identify.h"
#include "linear/pole_placement.h"
#include "model/linearize.h"
#include "simulation/simulator.h"

namespace hydroservo {
namespace {

TEST(ClosedLoopIdentification, AStepRecordOfThePapersLoopGivesItsClosedLoopPoles) {
  // The continuous PD on the paper's plant without Coulomb friction (whose tanh would make the
  // small step's loop nonlinear), a 1 mm step after 0.1 s at rest: small enough that the valve
  // and the orifice stay near their linearization.
  Scenario s = DefaultScenario();
  PlantParameters& p = std::get<PlantParameters>(s.plant);
  p.coulomb_friction_n = 0.0;
  const ContinuousPdOptions pd;
  s.controller = pd;
  s.reference = Reference::Step({0.0, 0.001, 0.1});
  s.duration_s = 1.1;
  const SignalLog log = Simulate(s).signals;
  IoRecord r;
  r.name = "closed_loop_step";
  const auto t = log.Column("t_s"), ref = log.Column("reference_m"), x = log.Column("position_m");
  r.t_s.assign(t.begin(), t.end());
  r.u.assign(ref.begin(), ref.end());
  r.y.assign(x.begin(), x.end());

  const IdentifyResult fit = Identify({r}, IdentifyOptions{{5, 0, false}});
  EXPECT_TRUE(fit.time_domain);
  // The loop's poles: 1 + (Kp + Kd s) G(s) = 0 with G the 5-state linearization at rest (the
  // derivative acts on the motion, so the zeros differ from a series PD's; the poles do not).
  const TransferFunction loop = Feedback(
      LoopTransfer(PidTransfer{pd.kp_v_per_m, 0.0, pd.kd_v_s_per_m, 0.0}, Linearize(p, {}).full));
  const std::vector<Complex> want = loop.Poles(), got = fit.model.Poles();
  ASSERT_EQ(got.size(), want.size());
  for (const Complex& w : want) {
    const auto nearest = std::min_element(got.begin(), got.end(), [&](Complex a, Complex b) {
      return std::abs(a - w) < std::abs(b - w);
    });
    EXPECT_LT(std::abs(*nearest - w), 0.02 * std::abs(w)) << "pole " << w;
  }
}

}  // namespace
}  // namespace hydroservo
