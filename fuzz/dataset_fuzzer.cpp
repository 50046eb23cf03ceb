// libFuzzer target for the recording-format parsers. The only exception a parser may throw on
// bad input is pointing::FileError; anything else (another exception, a crash, a sanitizer
// report) is a bug.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/check.h"
#include "dataset/io.h"

namespace {
const std::filesystem::path& Scratch() {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("pointing_fuzz_" + std::to_string(::getpid()));
  return path;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(Scratch(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    using namespace pointing::dataset;
#if defined(POINTING_FUZZ_TRACKS)
    ReadTracks(Scratch());
#elif defined(POINTING_FUZZ_LABELS)
    ReadLabels(Scratch());
#elif defined(POINTING_FUZZ_FRAMES)
    ReadFrames(Scratch());
#elif defined(POINTING_FUZZ_SCENE)
    ReadScene(Scratch());
#elif defined(POINTING_FUZZ_META)
    ReadMeta(Scratch());
#endif
  } catch (const pointing::FileError&) {
  }
  return 0;
}
