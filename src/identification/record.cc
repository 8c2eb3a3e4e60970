#include "identification/record.h"

#include <cmath>

#include <fmt/format.h>

#include "io/csv_table.h"

namespace hydroservo {

IoRecord ReadRecord(const std::string& path, const std::string& input, const std::string& output,
                    std::size_t min_samples) {
  const CsvTable table = ReadCsv(path);
  IoRecord r{path, table.Column("t_s"), table.Column(input), table.Column(output)};
  for (std::size_t i = 1; i < r.t_s.size(); ++i)
    if (!(r.t_s[i] > r.t_s[i - 1]))
      throw CsvError(fmt::format("{}:{}: column t_s: {} does not increase (previous {})", path,
                                 table.row_lines[i], r.t_s[i], r.t_s[i - 1]));
  if (r.t_s.size() < min_samples)
    throw CsvError(
        fmt::format("{}: {} samples; this fit needs at least {}", path, r.t_s.size(), min_samples));
  return r;
}

IoRecord RecordFromSignals(const std::string& name, const SignalLog& signals) {
  IoRecord r{name, {}, {}, {}};
  for (const SignalRow& row : signals) {
    r.t_s.push_back(row.t_s);
    r.u.push_back(row.command_v);
    r.y.push_back(row.position_m);
  }
  return r;
}

bool IsUniform(const IoRecord& r) {
  if (r.t_s.size() < 3) return true;
  const double dt = (r.t_s.back() - r.t_s.front()) / static_cast<double>(r.t_s.size() - 1);
  for (std::size_t i = 1; i < r.t_s.size(); ++i)
    if (std::abs(r.t_s[i] - r.t_s[i - 1] - dt) > 1e-6 * dt) return false;
  return true;
}

}  // namespace hydroservo
