#include "pipeline/config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

#include "common/check.h"
#include "common/yaml_reader.h"
#include "support/scratch_dir.h"

namespace pointing::pipeline {
namespace {

class ConfigFile : public ::testing::Test {
 protected:
  std::filesystem::path Write(const std::string& text) { return dir_.Write("config.yml", text); }
  testing::ScratchDir dir_;
};

TEST_F(ConfigFile, PrintedDefaultsReadBackUnchanged) {
  RecognizerOptions o;
  o.estimator = "projection";
  o.task.angular_tolerance_deg = 7.5;
  o.events.stable_frames = 4;
  o.estimators.shoulder_offset_m = {0.2, 0.25, 0.1};
  const RecognizerOptions back = LoadRecognizerOptions(Write(ToYaml(o)));
  EXPECT_EQ(back.estimator, "projection");
  EXPECT_EQ(back.fallback_estimator, "head_hand");
  EXPECT_DOUBLE_EQ(back.task.angular_tolerance_deg, 7.5);
  EXPECT_EQ(back.events.stable_frames, 4);
  EXPECT_TRUE(back.estimators.shoulder_offset_m.isApprox(Eigen::Vector3d(0.2, 0.25, 0.1)));
  EXPECT_EQ(ToYaml(back), ToYaml(o));
}

TEST_F(ConfigFile, PartialFileKeepsOtherDefaults) {
  const auto o = LoadRecognizerOptions(Write("task: {angular_tolerance_deg: 3}\n"));
  EXPECT_DOUBLE_EQ(o.task.angular_tolerance_deg, 3.0);
  EXPECT_EQ(o.estimator, RecognizerOptions{}.estimator);
  EXPECT_DOUBLE_EQ(o.events.stable_s, EventGeneratorOptions{}.stable_s);
  EXPECT_EQ(LoadRecognizerOptions(Write("")).estimator, "hmm_posterior");
}

// The tools' --config FILE then --estimator NAME.
TEST_F(ConfigFile, ToolOptionsTakeTheFileThenTheEstimator) {
  EXPECT_EQ(ToYaml(ToolRecognizerOptions("", "")), ToYaml(RecognizerOptions{}));
  EXPECT_EQ(ToolRecognizerOptions("", "head_hand").estimator, "head_hand");
  const std::string file =
      Write("estimator: projection\ntask: {angular_tolerance_deg: 3}\n").string();
  const RecognizerOptions from_file = ToolRecognizerOptions(file, "");
  EXPECT_EQ(from_file.estimator, "projection");
  EXPECT_DOUBLE_EQ(from_file.task.angular_tolerance_deg, 3.0);
  const RecognizerOptions both = ToolRecognizerOptions(file, "head_hand");
  EXPECT_EQ(both.estimator, "head_hand");
  EXPECT_DOUBLE_EQ(both.task.angular_tolerance_deg, 3.0);
  EXPECT_THROW(ToolRecognizerOptions("", "no_such_estimator"), std::invalid_argument);
  EXPECT_THROW(ToolRecognizerOptions("/nonexistent/config.yml", ""), FileError);
}

// pointing-robot's defaults: a config file without `estimator` keeps the onboard one.
TEST_F(ConfigFile, OnboardDefaultsUnderTheFileAndTheEstimator) {
  const RecognizerOptions onboard = OnboardRecognizerOptions();
  EXPECT_EQ(onboard.estimator, "forearm_projection");
  EXPECT_TRUE(onboard.IsValid());
  EXPECT_EQ(ToYaml(ToolRecognizerOptions("", "", onboard)), ToYaml(onboard));
  const std::string file = Write("task: {angular_tolerance_deg: 3}\n").string();
  const RecognizerOptions from_file = ToolRecognizerOptions(file, "", onboard);
  EXPECT_EQ(from_file.estimator, "forearm_projection");
  EXPECT_DOUBLE_EQ(from_file.task.angular_tolerance_deg, 3.0);
  EXPECT_EQ(ToolRecognizerOptions(file, "hmm", onboard).estimator, "hmm");
  EXPECT_EQ(ToolRecognizerOptions(Write("estimator: head_hand\n").string(), "", onboard).estimator,
            "head_hand");
}

void ExpectKeyError(const std::filesystem::path& path, const std::string& key,
                    const ConfigReadOptions& read = {}) {
  try {
    LoadRecognizerOptions(path, {}, read);
    FAIL() << "no exception for " << key;
  } catch (const FileError& e) {
    EXPECT_EQ(e.file(), path.string());
    EXPECT_EQ(e.where(), key) << e.what();
  }
}

TEST_F(ConfigFile, BadKeysAndValuesNameTheKey) {
  ExpectKeyError(Write("task: {angular_tolerance: 3}\n"), "task.angular_tolerance");
  ExpectKeyError(Write("events: {stable_frames: three}\n"), "events.stable_frames");
  ExpectKeyError(Write("estimators: {shoulder_offset_m: [1, 2]}\n"),
                 "estimators.shoulder_offset_m");
  ExpectKeyError(Write("trackers: {seed: 2}\n"), "trackers");  // `tracker` is known, this not
  ExpectKeyError(Write("estimator: finger\n"), "");            // IsValid: unknown estimator
  ExpectKeyError(Write("estimator:\n"), "");                   // reads as "", then the same
  ExpectKeyError(Write("estimator: [hmm]\n"), "estimator");
  ExpectKeyError(Write("events: {stable_frames: 0}\n"), "");
  ExpectKeyError(Write("task: [1, 2\n"), "line 2, column 1");
  ExpectKeyError("/nonexistent/config.yml", "");
}

// The shared reader (common/yaml_reader.h) says what it found instead of the expected value.
TEST_F(ConfigFile, ValueErrorsSayWhatTheyGot) {
  const auto message = [&](const std::string& text) {
    try {
      LoadRecognizerOptions(Write(text));
    } catch (const FileError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("events: {stable_frames: [1]}\n").find("expected an integer, got a list"),
            std::string::npos);
  EXPECT_NE(message("task: {angular_tolerance_deg: wide}\n").find("expected a number, got 'wide'"),
            std::string::npos);
  EXPECT_NE(message("estimators: 3\n").find("estimators: expected a mapping, got '3'"),
            std::string::npos);
}

// pointing-robot parses --config once and hands the parse to both loaders.
TEST_F(ConfigFile, AParsedFileReadsLikeItsPath) {
  const auto path = Write("estimator: head_hand\ntask: {angular_tolerance_deg: 4}\ntracker: {}\n");
  EXPECT_EQ(ToYaml(LoadRecognizerOptions(LoadYamlFile(path))), ToYaml(LoadRecognizerOptions(path)));
  const YamlFile parsed = LoadYamlFile(path);
  EXPECT_EQ(ToYaml(ToolRecognizerOptions(&parsed, "projection")),
            ToYaml(ToolRecognizerOptions(path.string(), "projection")));
  EXPECT_EQ(ToolRecognizerOptions(nullptr, "").estimator, RecognizerOptions{}.estimator);
}

TEST_F(ConfigFile, OtherSectionsCanBeAllowed) {
  const auto o = LoadRecognizerOptions(Write("camera: {fps: 30}\nestimator: head_hand\n"), {},
                                       {.allow_other_sections = true});
  EXPECT_EQ(o.estimator, "head_hand");
}

// One file configures the recognizer and the tracker (pointing-robot --config): the `tracker`
// section is track::LoadBodyTrackerOptions', not read (nor checked) here.
TEST_F(ConfigFile, TrackerSectionIsLeftToTheTrackerLoader) {
  const auto path = Write(
      "estimator: head_hand\n"
      "tracker:\n"
      "  seed: 3\n"
      "  torso: {enabled: true, no_such_key: 1}\n"
      "events: {stable_frames: 5}\n");
  const RecognizerOptions o = LoadRecognizerOptions(path);
  EXPECT_EQ(o.estimator, "head_hand");
  EXPECT_EQ(o.events.stable_frames, 5);
  RecognizerOptions expected;
  expected.estimator = "head_hand";
  expected.events.stable_frames = 5;
  EXPECT_EQ(ToYaml(o), ToYaml(expected));
  EXPECT_EQ(ToolRecognizerOptions(path.string(), "", OnboardRecognizerOptions()).estimator,
            "head_hand");
}

}  // namespace
}  // namespace pointing::pipeline
