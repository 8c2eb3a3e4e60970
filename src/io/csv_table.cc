#include "io/csv_table.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace hydroservo {
namespace {

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) {
    const auto first = field.find_first_not_of(" \t\r");
    const auto last = field.find_last_not_of(" \t\r");
    fields.push_back(first == std::string::npos ? "" : field.substr(first, last - first + 1));
  }
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace

std::vector<double> CsvTable::Column(const std::string& name) const {
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (names[c] != name) continue;
    std::vector<double> values;
    values.reserve(fields[c].size());
    for (std::size_t row = 0; row < fields[c].size(); ++row) {
      const std::string& text = fields[c][row];
      std::size_t used = 0;
      double v = std::nan("");
      try {
        v = std::stod(text, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != text.size() || text.empty() || !std::isfinite(v))
        throw CsvError(fmt::format("{}:{}: column {}: \"{}\" is not a finite number", file,
                                   row_lines[row], name, text));
      values.push_back(v);
    }
    return values;
  }
  std::string have;
  for (const auto& n : names) have += (have.empty() ? "" : ", ") + n;
  throw CsvError(fmt::format("{}:1: no column \"{}\"; the columns are: {}", file, name, have));
}

CsvTable ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CsvError(fmt::format("{}: cannot open the data file (does it exist?)", path));
  CsvTable t;
  t.file = path;
  std::string line;
  if (!std::getline(in, line) || Split(line).empty())
    throw CsvError(fmt::format("{}:1: empty file; expected a header row of column names", path));
  t.names = Split(line);
  t.fields.resize(t.names.size());
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = Split(line);
    if (fields.size() != t.names.size())
      throw CsvError(fmt::format("{}:{}: {} fields, the header has {}", path, line_number,
                                 fields.size(), t.names.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) t.fields[c].push_back(fields[c]);
    t.row_lines.push_back(line_number);
  }
  return t;
}

}  // namespace hydroservo
