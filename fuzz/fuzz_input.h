// The fuzz input as a file (the parsers read paths): one temporary file per process, rewritten
// for every input and removed when the fuzzer exits.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace pointing::fuzz {

struct InputFile {
  std::filesystem::path path;
  ~InputFile() {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
  }
};

inline const std::filesystem::path& WriteInput(const std::uint8_t* data, std::size_t size,
                                               const char* tag) {
  static const InputFile file{
      std::filesystem::temp_directory_path() /
      ("pointing_fuzz_" + std::string(tag) + "_" + std::to_string(::getpid()) + ".yml")};
  {
    std::ofstream out(file.path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  return file.path;
}

}  // namespace pointing::fuzz
