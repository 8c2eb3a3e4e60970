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

struct CsvTable {
  std::string file;
  std::vector<std::string> names;            ///< header, in file order
  std::vector<std::vector<double>> columns;  ///< one vector per name
  /// The column of that name.  @throws CsvError listing the columns there are.
  const std::vector<double>& Column(const std::string& name) const;
  std::vector<int> row_lines;  ///< file line of each data row (the header is 1)
};

/// @throws CsvError for a missing file, an empty file, a row with the wrong number of fields or a
///         field that is not a finite number ("FILE:LINE: column NAME: ...").
CsvTable ReadCsv(const std::string& path);

}  // namespace hydroservo
