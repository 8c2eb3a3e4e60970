#pragma once
// Numeric CSV tables with a header row, read strictly: every error names the file, the line and
// the column. The separator (comma, semicolon or tab) is found from the header line; a header may
// carry units ("time [ms]", "position (mm)").

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace hydroservo {

class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The fields are kept as text; a column is checked when it is asked for, so a column the caller
/// does not use (signals.csv's reference_m is NaN in open loop) cannot fail a read.
struct CsvTable {
  std::string file;
  std::vector<std::string> names;                ///< header, in file order, as written
  std::vector<std::vector<std::string>> fields;  ///< one vector of text per name
  std::vector<int> row_lines;                    ///< file line of each data row (header: 1)
  char separator = ',';
  /// Empty unless the header held more than one candidate separator: then which one was used.
  std::string separator_note;

  /// The index of a column asked for by its header text exactly, or by the name without its unit
  /// ("time" for "time [ms]").
  /// @throws CsvError listing the columns there are, or naming the columns a bare name matches.
  std::size_t Index(const std::string& name) const;

  /// The numbers of that column (see Index). With ';' or tab as separator, a decimal comma
  /// ("1,5") reads as a decimal point.
  /// @throws CsvError as Index, or naming the line of a field that is not a finite number
  ///         ("FILE:LINE: column NAME: ...").
  std::vector<double> Column(const std::string& name) const;
};

/// A header name's unit: the text inside a trailing "[...]" or "(...)", else empty.
std::string UnitOf(const std::string& header_name);

/// @throws CsvError for a missing file, an empty file or a row with the wrong number of fields.
CsvTable ReadCsv(const std::string& path);

/// The table in `text`, its errors naming `file`.
/// @throws CsvError as ReadCsv.
CsvTable ParseCsv(std::string_view text, const std::string& file);

}  // namespace hydroservo
