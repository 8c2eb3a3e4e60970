#pragma once
// Strict reading of one TOML table: every key must be known, every value of the right type, and
// every error names the file, the line and the key.

#include <cstdint>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace hydroservo {

/// A scenario file that cannot be used; the message starts with "FILE:LINE:COLUMN:".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A key that takes whole numbers got a fraction (a sweep tells this from other rules).
class WholeNumberError : public ScenarioError {
 public:
  using ScenarioError::ScenarioError;
};

/// A key the table does not have (a sweep tells a misspelt key from one the run does not read).
class UnknownKeyError : public ScenarioError {
 public:
  using ScenarioError::ScenarioError;
};

class TomlTableReader {
 public:
  /// `file` names the file in messages; `path` is the table's name ("plant", "solver").
  TomlTableReader(const toml::table& table, std::string file, std::string path);

  bool Has(std::string_view key) const;
  /// A number (integer or float, finite); `fallback` when absent.
  double Number(std::string_view key, double fallback);
  /// A number that must be > 0 (`Positive`) or >= 0 (`NonNegative`).
  double Positive(std::string_view key, double fallback);
  double NonNegative(std::string_view key, double fallback);
  /// A whole number within [min, max].
  std::int64_t Integer(std::string_view key, std::int64_t fallback, std::int64_t min,
                       std::int64_t max);
  /// An array of finite numbers; `fallback` when absent.
  std::vector<double> Numbers(std::string_view key, const std::vector<double>& fallback);
  std::string String(std::string_view key, const std::string& fallback);
  bool Boolean(std::string_view key, bool fallback);
  /// A sub-table, or nullopt when absent.
  std::optional<TomlTableReader> Table(std::string_view key);
  /// A sub-table as one reader, or an array of tables (`[[key]]`) as one reader each, paths
  /// "key[1]", "key[2]", ...; nullopt when absent.
  /// @throws ScenarioError for an empty array, an element that is no table or holds no key.
  std::optional<std::vector<TomlTableReader>> Tables(std::string_view key);

  /// Marks a key as known without reading it (read elsewhere).
  void Accept(std::string_view key) { known_.insert(std::string(key)); }
  /// @throws UnknownKeyError for the first key that was not read, listing the keys allowed here.
  void RejectUnknownKeys() const;

  /// "FILE:LINE:COLUMN: [path] key" for messages about a value.
  std::string Where(std::string_view key) const;
  /// `message` placed at `key`: "FILE:LINE:COLUMN: [path] key = ... message".
  std::string Message(std::string_view key, const std::string& message) const;
  /// @throws ScenarioError with Message(key, message).
  [[noreturn]] void Fail(std::string_view key, const std::string& message) const;

 private:
  const toml::node* Node(std::string_view key);
  std::string Location(const toml::source_region& region) const;

  const toml::table& table_;
  std::string file_;
  std::string path_;
  std::set<std::string> known_;
};

/// Parses a TOML document, turning toml++'s parse error into a ScenarioError with file and line.
toml::table ParseToml(std::string_view text, const std::string& file);

}  // namespace hydroservo
