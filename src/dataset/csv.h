// Minimal RFC 4180 CSV reading for the recording format (internal to pointing::dataset).
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pointing::dataset::internal {

struct CsvTable {
  std::string file;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> line_numbers;  ///< 1-based line of each row

  /// Column index by name, or -1.
  int Column(std::string_view name) const;
  /// Column index; @throws FileError naming the file and the missing column.
  int RequireColumn(std::string_view name) const;

  /// Field accessors: @throws FileError naming file, line and column on a malformed value.
  std::string_view Field(std::size_t row, int column) const;
  std::int64_t Int(std::size_t row, int column) const;
  /// Empty field -> nullopt; otherwise a finite double.
  std::optional<double> OptionalDouble(std::size_t row, int column) const;
  double Double(std::size_t row, int column) const;
  [[noreturn]] void Fail(std::size_t row, int column, const std::string& what) const;
};

/// @throws FileError if the file is missing, empty, or a row has the wrong number of fields.
CsvTable ReadCsv(const std::filesystem::path& path);

/// Shortest round-trip text of a double ("" for nullopt).
std::string FormatDouble(double value);

}  // namespace pointing::dataset::internal
