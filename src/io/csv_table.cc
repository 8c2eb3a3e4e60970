#include "io/csv_table.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "io/echo.h"
#include "io/number_text.h"
#include "io/whole_file.h"

namespace hydroservo {
namespace {

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  const auto last = s.find_last_not_of(" \t\r");
  return first == std::string::npos ? "" : s.substr(first, last - first + 1);
}

std::string_view TrimView(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  const auto last = s.find_last_not_of(" \t\r");
  return first == std::string_view::npos ? std::string_view() : s.substr(first, last - first + 1);
}

bool Blank(std::string_view line) {
  return line.find_first_not_of(" \t\r") == std::string_view::npos;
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

std::size_t ColumnIndex(const std::string& file, const std::vector<std::string>& names,
                        const std::string& name) {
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

std::size_t CsvTable::Index(const std::string& name) const {
  return ColumnIndex(file, names, name);
}

// A decimal comma ("1,5") where the separator is not a comma; then as every number is read.
bool ParseCsvNumber(std::string_view field, char separator, std::string& scratch, double& value) {
  if (separator != ',' && std::count(field.begin(), field.end(), ',') == 1 &&
      field.find('.') == std::string_view::npos) {
    std::string decimal(field);
    std::replace(decimal.begin(), decimal.end(), ',', '.');
    return ParseFiniteNumber(decimal, scratch, value);
  }
  return ParseFiniteNumber(field, scratch, value);
}

std::string NotANumberMessage(const std::string& file, int line, const std::string& column,
                              std::string_view field) {
  return fmt::format("{}:{}: column {}: \"{}\" is not a finite number", file, line, CutEcho(column),
                     CutEcho(field));
}

std::vector<double> CsvTable::Column(const std::string& name) const {
  const std::size_t c = Index(name);
  std::vector<double> values;
  values.reserve(fields[c].size());
  std::string scratch;
  for (std::size_t row = 0; row < fields[c].size(); ++row) {
    double v = 0.0;
    if (!ParseCsvNumber(fields[c][row], separator, scratch, v))
      throw CsvError(NotANumberMessage(file, row_lines[row], names[c], fields[c][row]));
    values.push_back(v);
  }
  return values;
}

namespace {
constexpr std::size_t kBlockBytes = 1 << 20;
// Excel's "CSV UTF-8" starts with a byte order mark, which would glue onto the first name.
constexpr std::string_view kUtf8ByteOrderMark = "\xEF\xBB\xBF";
}  // namespace

CsvRowReader::CsvRowReader(const std::string& path) : file_(path), check_(path) {
  if (std::filesystem::is_directory(path))
    throw CsvError(fmt::format("{}: a folder, not a data file", path));
  in_ = std::fopen(path.c_str(), "rb");
  if (!in_) throw CsvError(fmt::format("{}: cannot open the data file (does it exist?)", path));
  block_.resize(kBlockBytes);
  // A regular file's newlines bound its rows: the caller reserves its columns once, rather than
  // growing them to up to twice their size. A pipe is read once, as it comes.
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    std::size_t newlines = 0;
    for (std::size_t n; (n = std::fread(block_.data(), 1, block_.size(), in_)) > 0;)
      newlines += static_cast<std::size_t>(std::count(block_.data(), block_.data() + n, '\n'));
    rows_at_most_ = newlines;
    std::rewind(in_);
  }
  const bool read = ReadLine();
  if (read && line_.starts_with(kUtf8ByteOrderMark)) line_.erase(0, kUtf8ByteOrderMark.size());
  if (!read || Trim(line_).empty())
    throw CsvError(fmt::format("{}:1: empty file; expected a header row of column names", path));
  const std::string header = line_;
  while (ReadLine())
    if (!Blank(line_)) {
      pending_row_ = true;
      break;
    }
  // Blank lines before the first row are skipped as Next skips them; its number is line_number_.
  separator_ = DetectSeparator(header, pending_row_ ? line_ : "", separator_note_);
  names_ = Split(header, separator_);
}

CsvRowReader::~CsvRowReader() {
  if (in_) std::fclose(in_);
}

bool CsvRowReader::ReadLine() {
  line_.clear();
  bool any = false;
  for (;;) {
    if (block_at_ == block_end_) {
      block_at_ = 0;
      block_end_ = std::fread(block_.data(), 1, block_.size(), in_);
      check_.Update({block_.data(), block_end_});
      if (block_end_ == 0) {
        if (std::ferror(in_))
          throw CsvError(fmt::format("{}:{}: cannot read the data file", file_, line_number_ + 1));
        check_.Finish();
        if (!any) return false;
        ++line_number_;
        return true;  // the last line, without a newline
      }
    }
    const char* begin = block_.data() + block_at_;
    const char* end = block_.data() + block_end_;
    const char* newline = static_cast<const char*>(std::memchr(begin, '\n', end - begin));
    line_.append(begin, newline ? newline : end);
    any = true;
    block_at_ = static_cast<std::size_t>((newline ? newline + 1 : end) - block_.data());
    if (newline) {
      ++line_number_;
      return true;
    }
  }
}

void CsvRowReader::CheckRest() {
  for (std::size_t n; (n = std::fread(block_.data(), 1, block_.size(), in_)) > 0;)
    check_.Update({block_.data(), n});
  if (!std::ferror(in_)) check_.Finish();
}

bool CsvRowReader::Next(std::vector<std::string_view>& fields, int& line) {
  for (;;) {
    if (pending_row_) {
      pending_row_ = false;
    } else if (!ReadLine()) {
      return false;
    }
    if (Blank(line_)) continue;
    fields.clear();
    const std::string_view text(line_);
    for (std::size_t at = 0;;) {
      const std::size_t end = text.find(separator_, at);
      fields.push_back(
          TrimView(text.substr(at, end == std::string_view::npos ? text.npos : end - at)));
      if (end == std::string_view::npos) break;
      at = end + 1;
    }
    if (fields.size() != names_.size())
      throw CsvError(fmt::format("{}:{}: {} fields, the header has {}", file_, line_number_,
                                 fields.size(), names_.size()));
    line = line_number_;
    return true;
  }
}

CsvTable ReadCsv(const std::string& path) {
  if (std::filesystem::is_directory(path))
    throw CsvError(fmt::format("{}: a folder, not a data file", path));
  std::string text;
  try {
    text = ReadWholeFile(path);
  } catch (const std::invalid_argument&) {
    throw CsvError(fmt::format("{}: cannot open the data file (does it exist?)", path));
  }
  CheckRunBytes(path, text);
  return ParseCsv(text, path);
}

CsvTable ParseCsv(std::string_view text, const std::string& file) {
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
