#pragma once
// What an interrupted sweep left that a resumed one keeps: the complete rows of its table.

#include <string>
#include <string_view>
#include <vector>

namespace hydroservo {

struct ResumedTable {
  long long bytes = 0;  ///< of the header and the complete rows: the rest is cut
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  ///< each complete row's fields
};

/// The complete rows of an interrupted sweep's table: after the header SweepHeader(keys) writes,
/// the rows in this shard's order (runs first + k stride, k = 0, 1, ...), each ending in an end of
/// line and passing CheckSweepRow (study/sweep_row_check.h). The first row that does not (cut by
/// the interrupt) and all after it are dropped, to be run again. A table cut inside its header
/// (interrupted before its first write) keeps nothing: bytes = 0.
/// @throws std::invalid_argument when the table does not start with the study's header.
ResumedTable ResumeSweepTable(std::string_view text, const std::vector<std::string>& keys,
                              long first, long stride);

}  // namespace hydroservo
