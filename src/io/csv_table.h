#pragma once
// Numeric CSV tables with a header row, read strictly: every error names the file, the line and
// the column. The separator (comma, semicolon or tab) is found from the header line; a header may
// carry units ("time [ms]", "position (mm)").

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "io/run_manifest.h"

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

/// The index of `name` among a header's `names` of `file`, as CsvTable::Index.
/// @throws CsvError as CsvTable::Index.
std::size_t ColumnIndex(const std::string& file, const std::vector<std::string>& names,
                        const std::string& name);

/// A field of a column as CsvTable::Column reads it: false when it is not a finite number.
/// `scratch` holds the text for strtod, kept by the caller so that a long column allocates once.
bool ParseCsvNumber(std::string_view field, char separator, std::string& scratch, double& value);

/// The message CsvTable::Column gives for a field that is not a finite number.
std::string NotANumberMessage(const std::string& file, int line, const std::string& column,
                              std::string_view field);

/// A CSV file read a line at a time, in blocks: only the line being read is held, never the file,
/// so that a caller keeps the numbers alone (a record's columns, a figure's). The header and the
/// separator as ParseCsv finds them; each data row's fields, trimmed, checked for their count.
/// The blocks parsed are checked against the folder's run manifest at the end (io/run_manifest.h).
class CsvRowReader {
 public:
  /// Opens the file and reads its header.
  /// @throws CsvError as ReadCsv for a folder, a missing or an empty file.
  explicit CsvRowReader(const std::string& path);
  CsvRowReader(const CsvRowReader&) = delete;
  CsvRowReader& operator=(const CsvRowReader&) = delete;
  ~CsvRowReader();

  const std::string& file() const { return file_; }
  const std::vector<std::string>& names() const { return names_; }
  char separator() const { return separator_; }
  const std::string& separator_note() const { return separator_note_; }
  /// The data rows there are at most (the file's newlines): to reserve, on a regular file.
  std::size_t rows_at_most() const { return rows_at_most_; }

  /// The next data row's fields (views into the reader, valid until the next call) and its
  /// line; false at the end of the file. Blank lines are skipped, as ParseCsv skips them.
  /// @throws CsvError as ParseCsv for a row with the wrong number of fields;
  /// std::invalid_argument at the end when the file's bytes are not the ones its run wrote.
  bool Next(std::vector<std::string_view>& fields, int& line);
  /// After an error in the file: reads the rest, so that a file edited since its run is refused
  /// as that, not by its first bad line alone.
  /// @throws std::invalid_argument when the file's bytes are not the ones its run wrote.
  void CheckRest();

 private:
  bool ReadLine();  // the next line into line_, without its '\n'; false at the end

  std::string file_;
  std::FILE* in_ = nullptr;
  RunFileCheck check_;
  std::vector<char> block_;
  std::size_t block_at_ = 0, block_end_ = 0;
  std::string line_;
  int line_number_ = 0;
  bool pending_row_ = false;  // line_ holds the first data row, read to find the separator
  std::vector<std::string> names_;
  char separator_ = ',';
  std::string separator_note_;
  std::size_t rows_at_most_ = 0;
};

/// A header name's unit: the text inside a trailing "[...]" or "(...)", else empty.
std::string UnitOf(const std::string& header_name);

/// @throws CsvError for a missing file, an empty file or a row with the wrong number of fields;
/// std::invalid_argument when the bytes are not the ones its run wrote (io/run_manifest.h).
CsvTable ReadCsv(const std::string& path);

/// The table in `text`, its errors naming `file`.
/// @throws CsvError as ReadCsv.
CsvTable ParseCsv(std::string_view text, const std::string& file);

}  // namespace hydroservo
