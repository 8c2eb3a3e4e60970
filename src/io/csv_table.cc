#include "io/csv_table.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "io/echo.h"

namespace hydroservo {
namespace {

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  const auto last = s.find_last_not_of(" \t\r");
  return first == std::string::npos ? "" : s.substr(first, last - first + 1);
}

std::vector<std::string> Split(const std::string& line, char separator) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, separator)) fields.push_back(Trim(field));
  if (!line.empty() && line.back() == separator) fields.emplace_back();
  return fields;
}

// A header name without its trailing unit: "time [ms]" -> "time".
std::string Bare(const std::string& name) {
  const std::string unit = UnitOf(name);
  if (unit.empty()) return name;
  return Trim(name.substr(0, name.size() - unit.size() - 2));
}

// The separator of the header line: the only candidate it holds or, when it holds several (a
// unit "(mm, abs)" holds a comma), the one that splits the first data row into as many fields as
// the header, then the most frequent.
char DetectSeparator(const std::string& header, const std::string& first_row, std::string& note) {
  constexpr std::array<char, 3> kCandidates{',', ';', '\t'};
  std::vector<char> present;
  for (char c : kCandidates)
    if (header.find(c) != std::string::npos) present.push_back(c);
  if (present.empty()) return ',';
  if (present.size() == 1) return present.front();
  const auto score = [&](char c) {
    const std::size_t columns = Split(header, c).size();
    const bool rows_agree = first_row.empty() || Split(first_row, c).size() == columns;
    return std::pair{rows_agree, std::count(header.begin(), header.end(), c)};
  };
  const char best = *std::max_element(present.begin(), present.end(),
                                      [&](char a, char b) { return score(a) < score(b); });
  const auto show = [](char c) { return c == '\t' ? std::string("tab") : fmt::format("'{}'", c); };
  std::string others;
  for (char c : present)
    if (c != best) others += (others.empty() ? "" : " and ") + show(c);
  note = fmt::format("the header holds {} and {}: read as {}-separated", show(best), others,
                     show(best));
  return best;
}

}  // namespace

std::string UnitOf(const std::string& header_name) {
  if (header_name.size() < 3) return "";
  const char close = header_name.back();
  const char open = close == ']' ? '[' : close == ')' ? '(' : '\0';
  if (open == '\0') return "";
  const auto at = header_name.rfind(open);
  if (at == std::string::npos || at == 0) return "";
  return header_name.substr(at + 1, header_name.size() - at - 2);
}

std::size_t CsvTable::Index(const std::string& name) const {
  for (std::size_t c = 0; c < names.size(); ++c)
    if (names[c] == name) return c;
  std::vector<std::size_t> bare;
  for (std::size_t c = 0; c < names.size(); ++c)
    if (Bare(names[c]) == name) bare.push_back(c);
  if (bare.size() == 1) return bare.front();
  // A line's worth: a file whose lines end in CR alone reads as one header of thousands of names.
  constexpr std::size_t kNamesShown = 12;
  std::string have;
  for (std::size_t c = 0; c < std::min(names.size(), kNamesShown); ++c)
    have += (have.empty() ? "" : ", ") + CutEcho(names[c]);
  if (names.size() > kNamesShown) have += fmt::format(" and {} more", names.size() - kNamesShown);
  if (bare.size() > 1)
    throw CsvError(
        fmt::format("{}:1: \"{}\" names more than one column; give the whole header "
                    "text; the columns are: {}",
                    file, CutEcho(name), have));
  throw CsvError(
      fmt::format("{}:1: no column \"{}\"; the columns are: {}", file, CutEcho(name), have));
}

std::vector<double> CsvTable::Column(const std::string& name) const {
  const std::size_t c = Index(name);
  std::vector<double> values;
  values.reserve(fields[c].size());
  for (std::size_t row = 0; row < fields[c].size(); ++row) {
    std::string text = fields[c][row];
    if (separator != ',' && std::count(text.begin(), text.end(), ',') == 1 &&
        text.find('.') == std::string::npos)
      std::replace(text.begin(), text.end(), ',', '.');
    // strtod, not stod: stod throws on ERANGE, which a subnormal (5.6e-309, finite) raises too.
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (end != text.c_str() + text.size() || text.empty() || !std::isfinite(v))
      throw CsvError(fmt::format("{}:{}: column {}: \"{}\" is not a finite number", file,
                                 row_lines[row], CutEcho(names[c]), CutEcho(fields[c][row])));
    values.push_back(v);
  }
  return values;
}

CsvTable ReadCsv(const std::string& path) {
  if (std::filesystem::is_directory(path))
    throw CsvError(fmt::format("{}: a folder, not a data file", path));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CsvError(fmt::format("{}: cannot open the data file (does it exist?)", path));
  std::ostringstream text;
  text << in.rdbuf();
  return ParseCsv(text.str(), path);
}

CsvTable ParseCsv(std::string_view text, const std::string& file) {
  // Excel's "CSV UTF-8" starts with a byte order mark, which would glue onto the first name.
  constexpr std::string_view kUtf8ByteOrderMark = "\xEF\xBB\xBF";
  if (text.starts_with(kUtf8ByteOrderMark)) text.remove_prefix(kUtf8ByteOrderMark.size());
  std::vector<std::string> lines;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    lines.emplace_back(text.substr(at, end - at));
    at = end + 1;
  }
  CsvTable t;
  t.file = file;
  if (lines.empty() || Trim(lines.front()).empty())
    throw CsvError(fmt::format("{}:1: empty file; expected a header row of column names", file));
  const std::string header = lines.front();
  const auto first_row = std::find_if(lines.begin() + 1, lines.end(), [](const std::string& l) {
    return l.find_first_not_of(" \t\r") != std::string::npos;
  });
  t.separator =
      DetectSeparator(header, first_row == lines.end() ? "" : *first_row, t.separator_note);
  t.names = Split(header, t.separator);
  t.fields.resize(t.names.size());
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::string& line = lines[i];
    const int line_number = static_cast<int>(i) + 1;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = Split(line, t.separator);
    if (fields.size() != t.names.size())
      throw CsvError(fmt::format("{}:{}: {} fields, the header has {}", file, line_number,
                                 fields.size(), t.names.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) t.fields[c].push_back(fields[c]);
    t.row_lines.push_back(line_number);
  }
  return t;
}

}  // namespace hydroservo
