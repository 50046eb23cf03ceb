// Contracts that cannot be compiled out (in the manner of Drake's DRAKE_THROW_UNLESS).
//
// A broken caller contract or a bad input file is an exception; a per-frame outcome (no face, lost
// track, camera timeout) is a return value and never goes through here.
#pragma once

#include <stdexcept>
#include <string>

namespace pointing {

/// A file that cannot be used: names the file, the key or line/column, and what was expected.
/// CLIs turn it into one line on stderr and exit code 2.
class FileError : public std::runtime_error {
 public:
  FileError(const std::string& file, const std::string& where, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }

 private:
  std::string file_;
  std::string where_;
};

namespace internal {
[[noreturn]] void ThrowContract(const char* condition, const char* source_file, int line,
                                const std::string& message);
}  // namespace internal

}  // namespace pointing

/// Throws std::invalid_argument naming the failed condition when `condition` is false.
#define POINTING_CHECK(condition, message)                                            \
  do {                                                                                \
    if (!(condition)) {                                                               \
      ::pointing::internal::ThrowContract(#condition, __FILE__, __LINE__, (message)); \
    }                                                                                 \
  } while (false)
