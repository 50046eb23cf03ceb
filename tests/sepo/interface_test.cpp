// SepoInterface's bad input (issue 10): a hit point with no depth around it and an object of
// uniform colour matching the background end in tracking_lost, and the state machine returns to
// target selection; no exception.
#include "sepo/interface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace pointing::sepo {
namespace {

using dataset::Hand;
using dataset::Phase;

SelectionInput Body(bool raised, Phase phase) {
  SelectionInput in;
  in.parts.head = Eigen::Vector3d(0, -0.35, 2.5);
  in.parts.right_shoulder = Eigen::Vector3d(-0.19, -0.12, 2.58);
  in.parts.left_shoulder = Eigen::Vector3d(0.19, -0.12, 2.58);
  in.parts.right_hand = Eigen::Vector3d(-0.45, -0.15, 2.0);
  in.parts.left_hand =
      raised ? Eigen::Vector3d(0.45, -0.55, 2.5) : Eigen::Vector3d(0.22, 0.45, 2.55);
  in.phase = phase;
  in.pointing_hand = Hand::kRight;
  return in;
}

// A plain wall 4 m away filling the view, of one colour; depth everywhere or nowhere.
TrackerImages Wall(bool with_depth) {
  TrackerImages images;
  images.left_bgr = cv::Mat(240, 320, CV_8UC3, cv::Scalar(40, 40, 200));
  images.depth_m = cv::Mat(240, 320, CV_32F, cv::Scalar(with_depth ? 4.0 : std::nan("")));
  return images;
}

std::vector<SepoEvent> Protocol(bool with_depth, SepoInterface* sepo) {
  // Initialise (3 frames), point, raise (2 frames debounce), hold, lower (2 frames).
  const std::vector<std::pair<bool, Phase>> script = {
      {false, Phase::kNonGesture}, {false, Phase::kNonGesture}, {false, Phase::kNonGesture},
      {false, Phase::kPointTo},    {true, Phase::kPointTo},     {true, Phase::kPointTo},
      {true, Phase::kPointTo},     {false, Phase::kPointTo},    {false, Phase::kNonGesture},
      {false, Phase::kNonGesture}};
  std::vector<SepoEvent> events;
  std::int64_t k = 0;
  for (const auto& [raised, phase] : script) {
    SepoFrame f;
    f.frame = k;
    f.time_s = 0.1 * static_cast<double>(k++);
    f.body = Body(raised, phase);
    direction::Ray ray =
        direction::Ray::FromDirection(*f.body.parts.head, Eigen::Vector3d(0.1, 0.1, 1));
    ray.reach_m = 0.5;
    f.ray_camera = ray;
    f.images = Wall(with_depth);
    for (const auto& e : sepo->Step(f).events) events.push_back(e);
  }
  return events;
}

TEST(SepoInterface, HitPointWithoutDepthEndsInTrackingLost) {
  SepoInterface sepo(StereoGeometry{});
  const auto events = Protocol(false, &sepo);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_EQ(events[0].type, SepoEventType::kSelectionConfirmed);
  EXPECT_FALSE(events[0].p_camera);  // the ray met no depth
  EXPECT_EQ(events[1].type, SepoEventType::kTrackingLost);
  EXPECT_EQ(events[1].status, TrackStatus::kNoDepth);
  EXPECT_EQ(sepo.state(), SelectionState::kTargetSelection);
  EXPECT_EQ(ToJson(events[1])["reason"], "no_depth");
  EXPECT_TRUE(ToJson(events[0])["hit"].is_null());
}

TEST(SepoInterface, UniformColourMatchingTheBackgroundEndsInTrackingLost) {
  SepoInterface sepo(StereoGeometry{});
  const auto events = Protocol(true, &sepo);
  ASSERT_EQ(events.size(), 2u);
  ASSERT_EQ(events[0].type, SepoEventType::kSelectionConfirmed);
  ASSERT_TRUE(events[0].p_camera);  // the wall is hit ...
  EXPECT_NEAR(events[0].p_camera->z(), 4.0, 1e-3);
  EXPECT_EQ(events[1].type, SepoEventType::kTrackingLost);  // ... but has nothing to track
  EXPECT_EQ(events[1].status, TrackStatus::kNoContrast);
  EXPECT_EQ(sepo.state(), SelectionState::kTargetSelection);

  // The JSON follows docs/events.md: camera frame always, robot frame with a pose.
  const nlohmann::json plain = ToJson(events[0]);
  EXPECT_FALSE(plain["hit"].contains("robot"));
  ASSERT_TRUE(plain["ray"].contains("camera"));
  Eigen::Isometry3d X_robot_camera = Eigen::Isometry3d::Identity();
  X_robot_camera.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;  // REP-103 from OpenCV axes
  X_robot_camera.translation() = Eigen::Vector3d(0.1, 0.0, 1.3);
  const nlohmann::json posed = ToJson(events[0], X_robot_camera);
  const Eigen::Vector3d hit_robot = X_robot_camera * *events[0].p_camera;
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(posed["hit"]["camera"][k].get<double>(), (*events[0].p_camera)[k], 1e-4);
    EXPECT_NEAR(posed["hit"]["robot"][k].get<double>(), hit_robot[k], 1e-4);
  }
  const Eigen::Vector3d d_robot = X_robot_camera.linear() * events[0].ray_camera->direction;
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(posed["ray"]["robot"]["direction"][k].get<double>(), d_robot[k], 1e-4);
  EXPECT_EQ(ToJson(events[1], X_robot_camera)["reason"], "no_contrast");
}

}  // namespace
}  // namespace pointing::sepo
