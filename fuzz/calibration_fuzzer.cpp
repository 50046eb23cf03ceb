// libFuzzer target for calibration.yml (OpenCV FileStorage YAML) and ROS camera_info YAML. Only
// pointing::FileError may escape LoadCalibration or LoadRosCameraInfoPair on bad input.
#include <cstddef>
#include <cstdint>

#include "capture/calibration.h"
#include "common/check.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = pointing::fuzz::WriteInput(data, size, "calib");
  try {
    pointing::capture::LoadCalibration(path);
  } catch (const pointing::FileError&) {
  }
  try {
    pointing::capture::LoadRosCameraInfoPair(path, path);  // the same file as both cameras
  } catch (const pointing::FileError&) {
  }
  return 0;
}
