// The datasheet keys of `[plant]` (issue 27 section 2): each gives the model parameter a hand
// computation of the catalog convention gives, the writer keeps the form the file used, and a
// file giving both forms of one value is refused naming both keys.

#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/scenario_file.h"
#include "io/scenario_toml.h"
#include "io/test/scenario_error_of.h"

namespace hydroservo {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

constexpr double kPi = std::numbers::pi;

const TwoChamberParameters& TwoChamber(const Scenario& s) {
  return std::get<TwoChamberOptions>(s.plant).parameters;
}

// 40 L/min at 70 bar, a 100 Hz valve, a 50/28 cylinder of 300 mm stroke.
const std::string kTwoChamberCatalog = R"([plant]
kind = "two_chamber"
rated_flow_m3_per_s = 6.6666666666666664e-4
rated_pressure_drop_pa = 7e6
valve_bandwidth_hz = 100.0
bore_m = 0.05
rod_diameter_m = 0.028
stroke_m = 0.3
)";

TEST(CatalogKeys, TwoChamberValuesAreTheHandComputations) {
  const TwoChamberParameters p = TwoChamber(ParseScenario(kTwoChamberCatalog, "s.toml"));
  // Each edge drops 35 bar: Q_N = C_d w x_v,max sqrt(2 (dp_N / 2) / rho), the turbulent law.
  const double q = 6.6666666666666664e-4, dp = 7e6, cd = 0.61, rho = 870.0, xv = 5e-4;
  const double w_turbulent = q / (cd * xv * std::sqrt(dp / rho));
  EXPECT_NEAR(w_turbulent, 0.0243686, 1e-6);
  // The plant's root is regularized below p_cr = 1 bar: at 35 bar it is
  // (1 + (p_cr / 35 bar)^2)^(-1/4) = 1 - 2.04e-4 of the turbulent one, so w is that much larger.
  EXPECT_NEAR(p.area_gradient_m / w_turbulent - 1.0, 2.04e-4, 1e-6);
  const double edge = dp / 2, p_cr = 1e5;
  EXPECT_NEAR(cd * p.area_gradient_m * xv * std::sqrt(2.0 / rho) * edge /
                  std::pow(edge * edge + p_cr * p_cr, 0.25),
              q, 1e-15);
  // The second-order spool lags 90 deg at its natural frequency, whatever its damping.
  EXPECT_NEAR(p.valve_natural_frequency_rad_s, 628.3185307, 1e-6);
  const double wn = p.valve_natural_frequency_rad_s, zeta = p.valve_damping_ratio;
  const std::complex<double> at_f90 =
      wn * wn / std::complex<double>(wn * wn - wn * wn, 2 * zeta * wn * (2 * kPi * 100.0));
  EXPECT_NEAR(std::arg(at_f90) * 180 / kPi, -90.0, 1e-9);
  EXPECT_NEAR(p.cap_area_m2, 1.963495e-3, 1e-9);                     // pi 50^2 / 4 mm^2
  EXPECT_NEAR(p.rod_side_area_m2, 1.963495e-3 - 6.157522e-4, 1e-9);  // less pi 28^2 / 4
  EXPECT_EQ(p.half_stroke_m, 0.15);
}

TEST(CatalogKeys, PaperPlantValuesAreTheHandComputations) {
  const Scenario s = ParseScenario(R"([plant]
rated_flow_m3_per_s = 1e-4
bore_m = 0.02
rod_diameter_m = 0.01
stroke_m = 0.2
valve_bandwidth_hz = 16.354
)",
                                   "s.toml");
  const PlantParameters& p = *s.paper_plant();
  // Q_L = C_d w x_v sqrt((P_s - P_L) / rho) at P_L = 0, P_s the total drop: 70 bar by default.
  const double w_turbulent = 1e-4 / (0.61 * 2.38e-4 * std::sqrt(7e6 / 870.0));
  EXPECT_NEAR(w_turbulent, 7.67898e-3, 1e-8);
  // Regularized over the whole drop: (1 + (1 bar / 70 bar)^2)^(-1/4) = 1 - 5.1e-5.
  EXPECT_NEAR(p.area_gradient_m / w_turbulent - 1.0, 5.1e-5, 1e-6);
  EXPECT_NEAR(p.piston_area_m2, kPi * (0.02 * 0.02 - 0.01 * 0.01) / 4, 1e-18);
  EXPECT_NEAR(p.piston_area_m2, 2.356194e-4, 1e-10);
  EXPECT_EQ(p.half_stroke_m, 0.1);
  EXPECT_NEAR(p.valve_natural_frequency_rad_s, 102.7552, 1e-4);  // about the paper's
}

TEST(CatalogKeys, WriterKeepsTheFormTheFileUsed) {
  const Scenario s = ParseScenario(kTwoChamberCatalog, "s.toml");
  const std::string text = ScenarioToToml(s);
  for (const char* key : {"rated_flow_m3_per_s = ", "rated_pressure_drop_pa = ",
                          "valve_bandwidth_hz = ", "bore_m = ", "rod_diameter_m = ", "stroke_m = "})
    EXPECT_THAT(text, HasSubstr(key));
  for (const char* key : {"area_gradient_m", "valve_natural_frequency_rad_s", "cap_area_m2",
                          "rod_side_area_m2", "half_stroke_m"})
    EXPECT_THAT(text, Not(HasSubstr(key)));
  const Scenario back = ParseScenario(text, "back.toml");
  for (const auto& info : TwoChamberParameterTable())
    EXPECT_EQ(TwoChamber(back).*info.member, TwoChamber(s).*info.member) << info.key;

  // A parameter changed since (a sweep's draw) is written in the model's form, and only it.
  Scenario changed = s;
  std::get<TwoChamberOptions>(changed.plant).parameters.cap_area_m2 *= 1.01;
  const std::string changed_text = ScenarioToToml(changed);
  EXPECT_THAT(changed_text, HasSubstr("cap_area_m2 = "));
  EXPECT_THAT(changed_text, Not(HasSubstr("bore_m")));
  EXPECT_THAT(changed_text, HasSubstr("stroke_m = "));
  const Scenario changed_back = ParseScenario(changed_text, "back.toml");
  for (const auto& info : TwoChamberParameterTable())
    EXPECT_EQ(TwoChamber(changed_back).*info.member, TwoChamber(changed).*info.member) << info.key;
}

// A datasheet value in the wrong unit is warned of by the key the user wrote: a bore typed in mm
// warned only of the 3117 m^2 area it became; a rated flow in L/min likewise.
TEST(CatalogKeys, AUnitSlipIsWarnedOfByTheCatalogKey) {
  const auto warnings = [](const std::string& plant) {
    std::string all;
    for (const std::string& w :
         RunWarnings(ParseScenario("[plant]\nkind = \"two_chamber\"\n" + plant, "s.toml")))
      all += w + "\n";
    return all;
  };
  EXPECT_THAT(warnings("bore_m = 63.0\n"),
              ::testing::HasSubstr("bore_m = 63 m is above 1 m, beyond any real servo press: mm "
                                   "typed as m? (63 mm = 0.063 m)"));
  EXPECT_THAT(warnings("rated_flow_m3_per_s = 25.0\n"),
              ::testing::HasSubstr("L/min typed as m^3/s? (25 L/min = 0.000416667 m^3/s)"));
  EXPECT_EQ(warnings("bore_m = 0.063\nrated_flow_m3_per_s = 4.1667e-4\n"), "");
}

TEST(CatalogKeys, BothFormsAndBadValuesAreRefusedNamingTheKeys) {
  EXPECT_THAT(
      ErrorOf("[plant]\nkind = \"two_chamber\"\ncap_area_m2 = 2e-3\nbore_m = 0.05\n"),
      HasSubstr("s.toml:4:10: [plant] bore_m: is cap_area_m2 in a catalog's form: give bore_m or "
                "cap_area_m2, not both"));
  EXPECT_THAT(ErrorOf("[plant]\narea_gradient_m = 2e-3\nrated_flow_m3_per_s = 1e-4\n"),
              HasSubstr("rated_flow_m3_per_s: is area_gradient_m in a catalog's form"));
  EXPECT_THAT(
      ErrorOf("[plant]\nvalve_natural_frequency_rad_s = 100.0\nvalve_bandwidth_hz = 50\n"),
      HasSubstr("valve_bandwidth_hz: is valve_natural_frequency_rad_s in a catalog's form"));
  EXPECT_THAT(ErrorOf("[plant]\nrated_pressure_drop_pa = 7e6\n"),
              HasSubstr("rated_pressure_drop_pa: qualifies rated_flow_m3_per_s: give it too"));
  EXPECT_THAT(ErrorOf("[plant]\nrod_diameter_m = 0.01\n"),
              HasSubstr("rod_diameter_m: qualifies bore_m"));
  EXPECT_THAT(ErrorOf("[plant]\nbore_m = 0.02\nrod_diameter_m = 0.03\n"),
              HasSubstr("s.toml:2:10: [plant] bore_m: gives piston_area_m2 = -0.000392699 m^2"));
  EXPECT_THAT(ErrorOf("[plant]\nkind = \"two_chamber\"\nbore_m = 0.02\nrod_diameter_m = 0.03\n"),
              HasSubstr("[plant] rod_diameter_m: gives rod_side_area_m2"));
  EXPECT_THAT(ErrorOf("[plant]\nstroke_m = -0.2\n"), HasSubstr("[plant] stroke_m"));
}

}  // namespace
}  // namespace hydroservo
