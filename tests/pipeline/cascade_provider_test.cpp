#include "pipeline/cascade_provider.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "common/check.h"
#include "synthetic.h"

namespace pointing::pipeline {
namespace {

// The shipped models, or POINTING_TEST_MODELS (e.g. models just trained by pointing-train).
const std::filesystem::path kModels =
    std::getenv("POINTING_TEST_MODELS") ? std::filesystem::path(std::getenv("POINTING_TEST_MODELS"))
                                        : std::filesystem::path(POINTING_SOURCE_DIR) / "models";

TEST(CascadePhaseProvider, MissingModelsAreAFileError) {
  EXPECT_THROW(CascadePhaseProvider("/nonexistent/models"), FileError);
}

// With the shipped models: the adapter hands over a mapped hand on the hemisphere around the
// shoulder it reports (radius = the arm length it reports), and the recognizer runs on it.
TEST(CascadePhaseProvider, ShippedModelsGiveMappedHandOnTheHemisphere) {
  if (!std::filesystem::exists(kModels / "hemisphere.yml")) GTEST_SKIP() << "no models/ yet";
  CascadePhaseProvider provider(kModels);
  EXPECT_EQ(provider.name(), "cascade");
  const auto take = Take({-2.2, -0.5, 2.0}, Task::kTargetSelection, "picture_frame");
  int mapped = 0;
  for (const auto& row : take.tracks) {
    const PhaseEstimate e = provider.Step(row);
    if (!e.mapped_hand_camera) continue;
    ++mapped;
    ASSERT_TRUE(e.shoulder_camera && e.arm_length_m);
    EXPECT_NEAR((*e.mapped_hand_camera - *e.shoulder_camera).norm(), *e.arm_length_m, 0.01);
    EXPECT_NE(e.pointing_hand, Hand::kNone);
  }
  EXPECT_GT(mapped, 0);
  Recognizer r(ExampleScene(), std::make_unique<CascadePhaseProvider>(kModels));
  for (const auto& row : take.tracks) r.Process(row);
  EXPECT_EQ(r.summary().frames, 30);
}

}  // namespace
}  // namespace pointing::pipeline
