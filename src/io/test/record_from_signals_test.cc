// A run's signals as a record: the columns ReadRecord takes from signals.csv, value for value.

#include <array>
#include <stdexcept>

#include <gtest/gtest.h>

#include "io/record_from_signals.h"

namespace hydroservo {
namespace {

TEST(RecordFromSignals, TakesTimeCommandAndPositionWhateverTheOtherColumns) {
  SignalLog log({"t_s", "reference_m", "position_m", "command_v"});
  log.Append(std::array{0.0, 0.039, 0.001, 2.5});
  log.Append(std::array{1e-3, 0.039, 0.002, -1.25});
  const IoRecord r = RecordFromSignals("run", log);
  EXPECT_EQ(r.name, "run");
  EXPECT_EQ(r.t_s, (std::vector<double>{0.0, 1e-3}));
  EXPECT_EQ(r.u, (std::vector<double>{2.5, -1.25}));
  EXPECT_EQ(r.y, (std::vector<double>{0.001, 0.002}));
}

TEST(RecordFromSignals, NamesAMissingColumn) {
  SignalLog log({"t_s", "position_m"});
  log.Append(std::array{0.0, 0.0});
  try {
    RecordFromSignals("run", log);
    FAIL() << "a log without command_v was taken";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("command_v"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hydroservo
