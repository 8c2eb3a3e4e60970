#pragma once
// What a row of sweep.csv must be, checked before a merge or a resume trusts it: a row cut short,
// glued to another or edited is refused, not joined into a study's table.

#include <string>
#include <string_view>
#include <vector>

namespace hydroservo {

/// The fields of a sweep.csv line (the header or a row), a quoted field (RFC 4180, quotes doubled)
/// unquoted.
/// @throws std::invalid_argument when a quoted field is not closed.
std::vector<std::string> SweepFields(std::string_view line);

/// Checks one row against the table's header: as many fields; the run a whole number >= 0; the
/// steps and rhs_evaluations whole numbers; every other column but the text ones (solver, verdict,
/// press_verdict, stop, error) empty or a finite number.
/// @return the run's index.
/// @throws std::invalid_argument saying which field breaks which rule.
long CheckSweepRow(const std::vector<std::string>& header, std::string_view line);

}  // namespace hydroservo
