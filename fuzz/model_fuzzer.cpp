// libFuzzer target for the model files (src/hmm/model_io.h; yaml-cpp): one binary per loader,
// chosen at compile time. Only pointing::FileError may escape a loader on bad input.
#include <cstddef>
#include <cstdint>

#include "common/check.h"
#include "fuzz_input.h"
#include "hmm/model_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto& path = pointing::fuzz::WriteInput(data, size, "model");
  try {
#if defined(POINTING_FUZZ_HEMISPHERE)
    pointing::hmm::LoadHemisphereModel(path);
#elif defined(POINTING_FUZZ_SPOTTING)
    pointing::hmm::LoadSpottingModel(path);
#else
    pointing::hmm::LoadHmm(path);
#endif
  } catch (const pointing::FileError&) {
  }
  return 0;
}
