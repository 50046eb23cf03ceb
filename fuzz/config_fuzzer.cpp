// libFuzzer target for the configuration (src/pipeline/config.h, src/track/config.h; yaml-cpp).
// Only pointing::FileError may escape LoadRecognizerOptions or LoadBodyTrackerOptions on bad input.
#include <cstddef>
#include <cstdint>

#include "common/check.h"
#include "fuzz_input.h"
#include "pipeline/config.h"
#include "track/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = pointing::fuzz::WriteInput(data, size, "config");
  try {
    pointing::pipeline::LoadRecognizerOptions(path);
  } catch (const pointing::FileError&) {
  }
  try {
    pointing::track::LoadBodyTrackerOptions(path);
  } catch (const pointing::FileError&) {
  }
  return 0;
}
