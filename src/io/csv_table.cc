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

const std::vector<double>& CsvTable::Column(const std::string& name) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return columns[i];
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
  t.columns.resize(t.names.size());
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::vector<std::string> fields = Split(line);
    if (fields.size() != t.names.size())
      throw CsvError(fmt::format("{}:{}: {} fields, the header has {}", path, line_number,
                                 fields.size(), t.names.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      std::size_t used = 0;
      double v = std::nan("");
      try {
        v = std::stod(fields[c], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != fields[c].size() || fields[c].empty() || !std::isfinite(v))
        throw CsvError(fmt::format("{}:{}: column {}: \"{}\" is not a finite number", path,
                                   line_number, t.names[c], fields[c]));
      t.columns[c].push_back(v);
    }
    t.row_lines.push_back(line_number);
  }
  return t;
}

}  // namespace hydroservo
