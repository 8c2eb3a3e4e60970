#include "study/sweep_resume.h"

#include <stdexcept>

#include <fmt/format.h>

#include "study/sweep.h"
#include "study/sweep_row_check.h"

namespace hydroservo {

ResumedTable ResumeSweepTable(std::string_view text, const std::vector<std::string>& keys,
                              long first, long stride) {
  const std::string header = SweepHeader(keys);
  ResumedTable t;
  t.header = SweepFields(std::string_view(header).substr(0, header.size() - 1));
  // Interrupted before its first flush: nothing to keep, the header to write.
  if (text.size() < header.size() && std::string_view(header).substr(0, text.size()) == text)
    return t;
  if (text.substr(0, header.size()) != header)
    throw std::invalid_argument(
        "the interrupted table's columns are not this study's (other varied keys)");
  t.bytes = static_cast<long long>(header.size());
  for (;;) {
    const std::size_t start = static_cast<std::size_t>(t.bytes);
    const std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) break;  // a row cut by the interrupt, or none
    const std::string_view line = text.substr(start, end - start);
    try {
      if (CheckSweepRow(t.header, line) != first + static_cast<long>(t.rows.size()) * stride) break;
    } catch (const std::invalid_argument&) {
      break;
    }
    t.rows.push_back(SweepFields(line));
    t.bytes = static_cast<long long>(end + 1);
  }
  return t;
}

}  // namespace hydroservo
