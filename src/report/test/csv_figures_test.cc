// Figures read from CSV files a row at a time (issue 32 item 10): the columns drawn, as numbers,
// with gaps where a field is not one.

#include "report/csv_figures.h"

#include <cmath>
#include <fstream>

#include <gtest/gtest.h>

#include "io/csv_table.h"
#include "io/test/scratch_folder.h"

namespace hydroservo {
namespace {

class CsvFigures : public ScratchFolderTest {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
};

TEST_F(CsvFigures, SignalsGiveTheirColumnsScaledWithGapsWhereAFieldIsNoNumber) {
  const std::string path = Write("signals.csv",
                                 "t_s,reference_m,position_m,unused,command_v\n"
                                 "0,NaN,0.001,x,1.5\n"
                                 "0.5,0.002,abc,y,-2\n"
                                 "1, 0.003,0.004,z,0.25\n");
  const std::optional<Figure> f = FigureForCsvFile(path, "signals");
  ASSERT_TRUE(f);
  EXPECT_EQ(f->name, "signals");
  ASSERT_EQ(f->plots.size(), 2u);  // position (with the reference), valve command
  const Plot& position = f->plots[0];
  ASSERT_EQ(position.series.size(), 2u);
  EXPECT_EQ(position.series[0].label, "reference");
  EXPECT_EQ(position.series[0].x, (std::vector<double>{0, 0.5, 1}));
  EXPECT_TRUE(std::isnan(position.series[0].y[0]));
  EXPECT_DOUBLE_EQ(position.series[0].y[1], 2.0);  // in mm
  EXPECT_DOUBLE_EQ(position.series[0].y[2], 3.0);  // a leading space read as the reader trims
  EXPECT_DOUBLE_EQ(position.series[1].y[0], 1.0);
  EXPECT_TRUE(std::isnan(position.series[1].y[1]));
  EXPECT_DOUBLE_EQ(position.series[1].y[2], 4.0);
  EXPECT_EQ(f->plots[1].title, "valve command");
  EXPECT_EQ(f->plots[1].series[0].y, (std::vector<double>{1.5, -2, 0.25}));
}

// The two-chamber plant's load_pressure_pa is P1 - P2, which its panel says; the paper plant's
// is P_L. Both from the same column, in MPa.
TEST_F(CsvFigures, TheLoadPressurePanelSaysP1MinusP2WhereThereAreChambers) {
  const auto load_panel = [&](const std::string& header, const std::string& row) {
    const std::optional<Figure> f =
        FigureForCsvFile(Write("signals.csv", header + "\n" + row + "\n"), "signals");
    for (const Plot& p : f->plots)
      if (p.y_label.find("(MPa)") != std::string::npos && p.series.size() == 1 &&
          p.title.rfind("load pressure", 0) == 0)
        return p;
    ADD_FAILURE() << "no load pressure panel";
    return Plot{};
  };
  const Plot paper = load_panel("t_s,position_m,load_pressure_pa", "0,0.01,2e6");
  EXPECT_EQ(paper.title, "load pressure");
  EXPECT_EQ(paper.y_label, "P_{L} (MPa)");
  const Plot press = load_panel("t_s,position_m,cap_pressure_pa,rod_pressure_pa,load_pressure_pa",
                                "0,0.01,5e6,3e6,2e6");
  EXPECT_EQ(press.title, "load pressure, P_{1} - P_{2}");
  EXPECT_EQ(press.y_label, "P_{1} - P_{2} (MPa)");
  EXPECT_DOUBLE_EQ(press.series[0].y[0], 2.0);
}

TEST_F(CsvFigures, ABodeTableGivesMagnitudeAndPhaseAndAnotherTableNone) {
  const std::optional<Figure> bode =
      FigureForCsvFile(Write("bode.csv",
                             "frequency_rad_s,magnitude_db,phase_deg\n"
                             "1,-3,-45\n10,-20,-90\n"),
                       "bode");
  ASSERT_TRUE(bode);
  ASSERT_EQ(bode->plots.size(), 2u);
  EXPECT_EQ(bode->plots[0].series[0].y, (std::vector<double>{-3, -20}));
  EXPECT_EQ(bode->plots[1].series[0].y, (std::vector<double>{-45, -90}));
  EXPECT_EQ(bode->plots[1].series[0].x, (std::vector<double>{1, 10}));
  EXPECT_FALSE(FigureForCsvFile(Write("other.csv", "a,b\n1,2\n"), "other"));
  // identify's Bode file of a time-domain fit: no lines measured, nothing for gnuplot to draw.
  EXPECT_FALSE(FigureForCsvFile(Write("identify_bode.csv",
                                      "frequency_rad_s,measured_magnitude_db,measured_phase_deg,"
                                      "model_magnitude_db,model_phase_deg,distortion_percent\n"),
                                "identify_bode"));
  EXPECT_THROW(FigureForCsvFile(Write("cut.csv", "t_s,position_m\n0,1\n0.5\n"), "cut"), CsvError);
}

}  // namespace
}  // namespace hydroservo
