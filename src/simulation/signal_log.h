#pragma once
// The signals of one run on the uniform output grid, one column per named signal: t_s,
// reference_m, the plant's states, command_v, then the plant's outputs.

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace hydroservo {

class SignalLog {
 public:
  SignalLog() = default;
  explicit SignalLog(std::vector<std::string> names);

  const std::vector<std::string>& names() const { return names_; }
  std::size_t size() const { return columns_.empty() ? 0 : columns_.front().size(); }
  bool empty() const { return size() == 0; }
  void reserve(std::size_t rows);
  /// @pre one value per column.
  void Append(std::span<const double> row);

  bool Has(std::string_view name) const { return Index(name) >= 0; }
  /// Column index by name, -1 when absent.
  int Index(std::string_view name) const;
  /// @throws std::out_of_range naming the signal and the ones the log holds.
  std::span<const double> Column(std::string_view name) const;
  std::span<const double> Column(int index) const {
    return columns_[static_cast<std::size_t>(index)];
  }

 private:
  std::vector<std::string> names_;
  std::vector<std::vector<double>> columns_;
};

}  // namespace hydroservo
