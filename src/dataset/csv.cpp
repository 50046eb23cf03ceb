#include "dataset/csv.h"

#include <charconv>
#include <cmath>
#include <sstream>

#include "common/atomic_file.h"
#include "common/check.h"

namespace pointing::dataset::internal {

namespace {
std::vector<std::string> SplitLine(const std::string& line, bool* ok) {
  std::vector<std::string> fields;
  std::string field;
  bool quoted = false;
  *ok = true;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < line.size() && line[i + 1] == '"') {
          field.push_back('"');
          ++i;
        } else {
          quoted = false;
        }
      } else {
        field.push_back(c);
      }
    } else if (c == '"' && field.empty()) {
      quoted = true;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
    } else {
      field.push_back(c);
    }
  }
  if (quoted) *ok = false;
  fields.push_back(std::move(field));
  return fields;
}

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}
}  // namespace

int CsvTable::Column(std::string_view name) const {
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (header[i] == name) return static_cast<int>(i);
  }
  return -1;
}

int CsvTable::RequireColumn(std::string_view name) const {
  const int c = Column(name);
  if (c < 0) throw FileError(file, "line 1", "missing required column '" + std::string(name) + "'");
  return c;
}

void CsvTable::Fail(std::size_t row, int column, const std::string& what) const {
  const std::string col = column >= 0 && static_cast<std::size_t>(column) < header.size()
                              ? std::to_string(column + 1) + " (" + header[column] + ")"
                              : std::to_string(column + 1);
  throw FileError(file, "line " + std::to_string(line_numbers.at(row)) + ", column " + col, what);
}

std::string_view CsvTable::Field(std::size_t row, int column) const {
  return Trim(rows.at(row).at(static_cast<std::size_t>(column)));
}

std::int64_t CsvTable::Int(std::size_t row, int column) const {
  const std::string_view s = Field(row, column);
  std::int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size()) {
    Fail(row, column, "expected an integer, got '" + std::string(s) + "'");
  }
  return value;
}

std::optional<double> CsvTable::OptionalDouble(std::size_t row, int column) const {
  const std::string_view s = Field(row, column);
  if (s.empty()) return std::nullopt;
  double value = 0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
  if (ec != std::errc() || ptr != s.data() + s.size()) {
    Fail(row, column, "expected a number, got '" + std::string(s) + "'");
  }
  if (!std::isfinite(value))
    Fail(row, column, "expected a finite number, got '" + std::string(s) + "'");
  return value;
}

double CsvTable::Double(std::size_t row, int column) const {
  const auto v = OptionalDouble(row, column);
  if (!v) Fail(row, column, "expected a number, got an empty field");
  return *v;
}

CsvTable ReadCsv(const std::filesystem::path& path) {
  CsvTable table;
  table.file = path.string();
  std::istringstream in(ReadTextFile(path));
  std::string line;
  int line_number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty()) continue;
    bool ok = true;
    auto fields = SplitLine(line, &ok);
    if (!ok)
      throw FileError(table.file, "line " + std::to_string(line_number), "unterminated quote");
    if (!have_header) {
      for (auto& f : fields) f = std::string(Trim(f));
      table.header = std::move(fields);
      have_header = true;
      continue;
    }
    if (fields.size() != table.header.size()) {
      throw FileError(table.file, "line " + std::to_string(line_number),
                      "expected " + std::to_string(table.header.size()) +
                          " fields as in the header, got " + std::to_string(fields.size()));
    }
    table.rows.push_back(std::move(fields));
    table.line_numbers.push_back(line_number);
  }
  if (!have_header) throw FileError(table.file, "line 1", "empty file, expected a header row");
  return table;
}

std::string FormatDouble(double value) {
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof(buffer), value);
  (void)ec;
  return std::string(buffer, ptr);
}

}  // namespace pointing::dataset::internal
