// libFuzzer target for calibration.yml (OpenCV FileStorage YAML). Only pointing::FileError may
// escape LoadCalibration on bad input.
#include <cstddef>
#include <cstdint>

#include "capture/calibration.h"
#include "common/check.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    pointing::capture::LoadCalibration(pointing::fuzz::WriteInput(data, size, "calib"));
  } catch (const pointing::FileError&) {
  }
  return 0;
}
