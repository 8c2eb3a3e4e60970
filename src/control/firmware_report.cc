#include "control/firmware_report.h"

#include <cmath>

#include <fmt/format.h>

namespace hydroservo {
namespace {

std::string Percent(double relative_error) {
  return std::isfinite(relative_error) ? fmt::format("{:+.3g} %", 100.0 * relative_error)
                                       : std::string("inf");
}

}  // namespace

std::string FirmwareReportTable(const FirmwareGains& g, const std::string& indent) {
  std::string out = fmt::format("{}{:<42} {:>12} {:>17} {:>14} {:>9}\n", indent, "key (unit)",
                                "requested", "firmware", "stands for", "error");
  for (const GainQuantization& q : g.report)
    out += fmt::format("{}{:<42} {:>12.6g} {:>17} {:>14.6g} {:>9}{}\n", indent,
                       fmt::format("{} ({})", q.key, q.unit), q.requested,
                       fmt::format("{} = {}", q.field, q.stored), q.quantized,
                       Percent(q.relative_error), q.lossy() ? "  (!)" : "");
  return out;
}

std::vector<std::string> FirmwareWarnings(const FirmwareGains& g) {
  std::vector<std::string> out;
  for (const GainQuantization& q : g.report) {
    if (!q.lossy()) continue;
    if (q.stored == 0)
      out.push_back(fmt::format("{} = {:g} {} quantizes to 0 in {}: the firmware runs without it",
                                q.key, q.requested, q.unit, q.field));
    else
      out.push_back(fmt::format("{} = {:g} {} is stored as {} = {}, which stands for {:g} {} ({})",
                                q.key, q.requested, q.unit, q.field, q.stored, q.quantized, q.unit,
                                Percent(q.relative_error)));
  }
  return out;
}

}  // namespace hydroservo
