#include "common/check.h"

#include <filesystem>

namespace pointing {

namespace {
std::string Compose(const std::string& file, const std::string& where, const std::string& what) {
  std::string out = file;
  if (!where.empty()) out += ": " + where;
  out += ": " + what;
  return out;
}
}  // namespace

FileError::FileError(const std::string& file, const std::string& where, const std::string& what)
    : std::runtime_error(Compose(file, where, what)), file_(file), where_(where) {}

namespace internal {
void ThrowContract(const char* condition, const char* source_file, int line,
                   const std::string& message) {
  throw std::invalid_argument(message + " (failed: " + condition + " at " +
                              std::filesystem::path(source_file).filename().string() + ":" +
                              std::to_string(line) + ")");
}
}  // namespace internal

}  // namespace pointing
