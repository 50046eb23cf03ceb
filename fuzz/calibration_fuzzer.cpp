// libFuzzer target for calibration.yml (OpenCV FileStorage YAML). Only pointing::FileError may
// escape LoadCalibration on bad input.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "capture/calibration.h"
#include "common/check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() /
      ("pointing_fuzz_calib_" + std::to_string(::getpid()) + ".yml");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    pointing::capture::LoadCalibration(path);
  } catch (const pointing::FileError&) {
  }
  return 0;
}
