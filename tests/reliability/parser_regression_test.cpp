// Inputs the fuzzers (fuzz/, scripts/fuzz.sh) found crashing a parser, kept as regressions: each
// must give pointing::FileError naming the file, never another exception or a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "capture/calibration.h"
#include "common/check.h"
#include "dataset/io.h"
#include "hmm/model_io.h"
#include "pipeline/config.h"
#include "support/scratch_dir.h"

namespace pointing {
namespace {

namespace fs = std::filesystem;

template <class F>
std::string FileErrorOf(F f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigFile, AComplexKeyIsAFileErrorNotABadConversion) {
  // fuzz_config, 2026-12-13: `{{}}` (a mapping used as a key) threw
  // YAML::TypedBadConversion<std::string> out of LoadRecognizerOptions.
  const testing::ScratchDir dir;
  for (const char* text : {"{{}}", "? [a, b]\n: 1\n", "events: {{x: 1}: 2}\n"}) {
    const fs::path path = dir.Write("config.yml", text);
    const std::string m = FileErrorOf([&] { pipeline::LoadRecognizerOptions(path); });
    EXPECT_NE(m.find(path.string()), std::string::npos) << text << " -> '" << m << "'";
    EXPECT_NE(m.find("complex key"), std::string::npos) << text << " -> '" << m << "'";
  }
}

TEST(RosCameraInfo, NodesOfTheWrongKindAreFileErrors) {
  // Found reviewing capture/ros_camera_info.cpp (2026-12-21), before fuzz_calibration read
  // camera_info: yaml-cpp's BadSubscript, TypedBadConversion and InvalidNode escaped the loader.
  const testing::ScratchDir dir;
  const std::string head = "image_width: 320\nimage_height: 240\n";
  for (const std::string& text :
       {head + "camera_matrix: 3\n", head + "camera_matrix: {rows: x, cols: 3, data: [1]}\n",
        head + "camera_matrix: {rows: 3, cols: 3, data: [1, 2, 3, 4, 5, 6, 7, 8, {a: 1}]}\n",
        head + "distortion_model: {a: 1}\n", std::string("image_width: [1]\n"),
        std::string("[1, 2]\n")}) {
    const fs::path path = dir.Write("right.yaml", text);
    const std::string m = FileErrorOf([&] { capture::LoadRosCameraInfoPair(path, path); });
    EXPECT_NE(m.find(path.string()), std::string::npos) << text << " -> '" << m << "'";
  }
}

// A folder where a file belongs (`--config somedir/`): a stream opens on it and fails on the first
// read, which in yaml-cpp is a std::ios_base::failure, not YAML::BadFile (found 2026-12-21).
TEST(FileLoaders, AFolderIsAFileError) {
  const testing::ScratchDir dir;
  const fs::path folder = dir.path();
  const std::vector<std::pair<const char*, std::function<void()>>> loaders = {
      {"LoadRecognizerOptions", [&] { pipeline::LoadRecognizerOptions(folder); }},
      {"LoadRosCameraInfoPair", [&] { capture::LoadRosCameraInfoPair(folder, folder); }},
      {"LoadCalibration", [&] { capture::LoadCalibration(folder); }},
      {"LoadHmm", [&] { hmm::LoadHmm(folder); }},
      {"ReadScene", [&] { dataset::ReadScene(folder); }},
      {"ReadMeta", [&] { dataset::ReadMeta(folder); }},
      {"ReadTracks", [&] { dataset::ReadTracks(folder); }}};
  for (const auto& [name, load] : loaders) {
    std::string m;
    try {
      load();
    } catch (const FileError& e) {
      m = e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << name << ": not a FileError: " << e.what();
      continue;
    }
    EXPECT_NE(m.find(folder.string()), std::string::npos) << name << " -> '" << m << "'";
  }
}

TEST(ModelFiles, SeedsOfTheFuzzersStillLoad) {
  // The committed seed corpora are valid files: a loader change that rejects them would leave the
  // fuzzers exploring error paths only.
  const fs::path corpus = fs::path(POINTING_SOURCE_DIR) / "fuzz/corpus";
  EXPECT_NO_THROW(hmm::LoadHmm(corpus / "hmm/two_state.yml"));
  EXPECT_NO_THROW(hmm::LoadHmm(corpus / "hmm/diagonal.yml"));
  EXPECT_NO_THROW(hmm::LoadHemisphereModel(corpus / "hemisphere/shipped.yml"));
  EXPECT_NO_THROW(hmm::LoadSpottingModel(corpus / "spotting/shipped.yml"));
  EXPECT_NO_THROW(pipeline::LoadRecognizerOptions(corpus / "config/example.yml"));
  EXPECT_NO_THROW(pipeline::LoadRecognizerOptions(corpus / "config/flow.yml"));
  EXPECT_NO_THROW(pipeline::LoadRecognizerOptions(corpus / "config/tracker.yml"));  // + tracker:
  EXPECT_NO_THROW(capture::LoadRosCameraInfoPair(corpus / "calibration/camera_info.yml",
                                                 corpus / "calibration/camera_info.yml"));
}

}  // namespace
}  // namespace pointing
