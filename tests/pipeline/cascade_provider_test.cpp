#include "pipeline/cascade_provider.h"

#include <gtest/gtest.h>

#include <cmath>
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

TEST(CascadeOptionsFor, TakesTheScenesFloorWithAUnitNormal) {
  dataset::Scene scene = ExampleScene();
  scene.floor_point = {0.0, 1.2, 0.0};
  scene.floor_normal = {0.0, -2.0, 0.0};  // not unit in the file: normalised
  hmm::CascadeOptions base;
  base.reset_after_s = 2.5;
  const hmm::CascadeOptions o = CascadeOptionsFor(scene, base);
  ASSERT_TRUE(o.body.floor_point_camera && o.body.floor_normal_camera);
  EXPECT_TRUE(o.body.floor_point_camera->isApprox(Eigen::Vector3d(0.0, 1.2, 0.0)));
  EXPECT_TRUE(o.body.floor_normal_camera->isApprox(Eigen::Vector3d(0.0, -1.0, 0.0)));
  EXPECT_DOUBLE_EQ(o.reset_after_s, 2.5);  // the rest of `base` is kept
}

TEST(BodyOptionsFor, KeepsTheRestOfBase) {
  dataset::Scene scene = ExampleScene();
  scene.floor_normal = {0.0, -3.0, 0.0};
  hmm::BodyOptions base;
  base.height_m = 1.55;
  const hmm::BodyOptions o = BodyOptionsFor(scene, base);
  ASSERT_TRUE(o.floor_normal_camera);
  EXPECT_TRUE(o.floor_normal_camera->isApprox(Eigen::Vector3d(0.0, -1.0, 0.0)));
  ASSERT_TRUE(o.height_m);
  EXPECT_DOUBLE_EQ(*o.height_m, 1.55);
}

TEST(ToBodyFrame, CopiesThePartsAndDropsPointsThatAreNotFinite) {
  dataset::TrackRow row;
  row.time_s = 1.25;
  row.head = Eigen::Vector3d(0.1, -0.3, 2.0);
  row.left_hand = Eigen::Vector3d(std::nan(""), 0.0, 1.5);
  row.right_elbow = Eigen::Vector3d(0.2, 0.1, 1.8);
  const hmm::BodyFrame f = ToBodyFrame(row);
  EXPECT_DOUBLE_EQ(f.time_s, 1.25);
  ASSERT_TRUE(f.head_camera && f.right_elbow_camera);
  EXPECT_EQ(*f.head_camera, *row.head);
  EXPECT_EQ(*f.right_elbow_camera, *row.right_elbow);
  EXPECT_FALSE(f.left_hand_camera);
  EXPECT_FALSE(f.right_hand_camera || f.left_shoulder_camera || f.right_shoulder_camera ||
               f.left_elbow_camera);
}

// With the scene, the body height (hence the arm length, the hemisphere's radius) comes from
// the head's height above the floor, as in training (training::BodyOptionsFor calls
// BodyOptionsFor); without it the default 1.70 m person is assumed.
TEST(CascadePhaseProvider, SceneFloorSetsTheArmLength) {
  if (!std::filesystem::exists(kModels / "hemisphere.yml")) GTEST_SKIP() << "no models/ yet";
  const dataset::Scene scene = ExampleScene();  // floor y = 1.3 m; the head is at y = -0.35 m
  const auto take = Take({-2.2, -0.5, 2.0}, Task::kTargetSelection, "picture_frame");
  const hmm::BodyOptions body;
  auto last_arm = [&](CascadePhaseProvider& provider) {
    std::optional<double> arm;
    for (const auto& row : take.tracks) {
      const PhaseEstimate e = provider.Step(row);
      if (e.arm_length_m) arm = e.arm_length_m;
    }
    return arm;
  };
  CascadePhaseProvider with_floor(kModels, scene);
  const auto arm = last_arm(with_floor);
  ASSERT_TRUE(arm);
  const double height_m = (1.3 - -0.35) / body.face_height_ratio;  // the head does not move
  EXPECT_NEAR(*arm, body.arm_length_ratio * height_m, 1e-6);
  CascadePhaseProvider without(kModels);
  const auto arm_default = last_arm(without);
  ASSERT_TRUE(arm_default);
  EXPECT_NEAR(*arm_default, body.arm_length_ratio * body.default_height_m, 1e-6);
}

}  // namespace
}  // namespace pointing::pipeline
