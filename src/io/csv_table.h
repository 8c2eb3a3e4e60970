#pragma once
// Numeric CSV tables with a header row, read strictly: every error names the file, the line and
// the column.

#include <stdexcept>
#include <string>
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
  std::vector<std::string> names;                ///< header, in file order
  std::vector<std::vector<std::string>> fields;  ///< one vector of text per name
  std::vector<int> row_lines;                    ///< file line of each data row (header: 1)

  /// The numbers of that column.
  /// @throws CsvError listing the columns there are, or naming the line of a field that is not a
  ///         finite number ("FILE:LINE: column NAME: ...").
  std::vector<double> Column(const std::string& name) const;
};

/// @throws CsvError for a missing file, an empty file or a row with the wrong number of fields.
CsvTable ReadCsv(const std::string& path);

}  // namespace hydroservo
