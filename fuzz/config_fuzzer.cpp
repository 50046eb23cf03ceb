// libFuzzer target for the recognizer configuration (src/pipeline/config.h; yaml-cpp). Only
// pointing::FileError may escape LoadRecognizerOptions on bad input.
#include <cstddef>
#include <cstdint>

#include "common/check.h"
#include "fuzz_input.h"
#include "pipeline/config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    pointing::pipeline::LoadRecognizerOptions(pointing::fuzz::WriteInput(data, size, "config"));
  } catch (const pointing::FileError&) {
  }
  return 0;
}
