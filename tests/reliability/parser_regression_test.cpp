// Inputs the fuzzers (fuzz/, scripts/fuzz.sh) found crashing a parser, kept as regressions: each
// must give pointing::FileError naming the file, never another exception or a crash.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/check.h"
#include "hmm/model_io.h"
#include "pipeline/config.h"

namespace pointing {
namespace {

namespace fs = std::filesystem;

fs::path WriteFile(const std::string& name, const std::string& content) {
  const fs::path path = fs::temp_directory_path() / ("pointing_parser_regression_" + name);
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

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
  for (const char* text : {"{{}}", "? [a, b]\n: 1\n", "events: {{x: 1}: 2}\n"}) {
    const fs::path path = WriteFile("config.yml", text);
    const std::string m = FileErrorOf([&] { pipeline::LoadRecognizerOptions(path); });
    EXPECT_NE(m.find(path.string()), std::string::npos) << text << " -> '" << m << "'";
    EXPECT_NE(m.find("complex key"), std::string::npos) << text << " -> '" << m << "'";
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
}

}  // namespace
}  // namespace pointing
