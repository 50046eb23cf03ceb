// libFuzzer target for the recording-format parsers. The only exception a parser may throw on
// bad input is pointing::FileError; anything else (another exception, a crash, a sanitizer
// report) is a bug.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "common/check.h"
#include "dataset/io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path& input = pointing::fuzz::WriteInput(data, size, "dataset");
  try {
    using namespace pointing::dataset;
#if defined(POINTING_FUZZ_TRACKS)
    ReadTracks(input);
#elif defined(POINTING_FUZZ_LABELS)
    ReadLabels(input);
#elif defined(POINTING_FUZZ_FRAMES)
    ReadFrames(input);
#elif defined(POINTING_FUZZ_SCENE)
    ReadScene(input);
#elif defined(POINTING_FUZZ_META)
    ReadMeta(input);
#endif
  } catch (const pointing::FileError&) {
  }
  return 0;
}
