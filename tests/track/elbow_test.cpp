// EstimateElbow on painted RGB-D depth images: a wall, a torso and an arm (shoulder -> elbow ->
// hand, a 4 cm thick tube) whose elbow is placed off the hanging position, so that only the
// depths can tell where it is.
#include "track/elbow.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace pointing::track {
namespace {

constexpr double kHeightM = 1.75;

detect::StereoCamera RgbdCamera() {
  detect::StereoCamera camera;
  camera.focal_px = 400.0;
  camera.cx = 159.5;
  camera.cy = 119.5;
  camera.width = 320;
  camera.height = 240;
  return camera;  // baseline 0: registered depth, no disparity noise model
}

/// Millimetre depth image: a wall at 4 m, the torso (a 0.35 x 0.6 m plane at torso_z_m, left of
/// the shoulder), the arm's tube through shoulder -> elbow -> hand.
cv::Mat PaintArm(const detect::StereoCamera& camera, const Eigen::Vector3d& shoulder,
                 const Eigen::Vector3d& elbow, const Eigen::Vector3d& hand, double torso_z_m) {
  cv::Mat depth_mm(camera.height, camera.width, CV_16UC1, cv::Scalar(4000));
  const Eigen::Vector2d t0 =
      camera.Project(Eigen::Vector3d(shoulder.x() - 0.4, shoulder.y(), torso_z_m));
  const Eigen::Vector2d t1 =
      camera.Project(Eigen::Vector3d(shoulder.x() - 0.05, shoulder.y() + 0.6, torso_z_m));
  cv::rectangle(depth_mm, cv::Point(static_cast<int>(t0.x()), static_cast<int>(t0.y())),
                cv::Point(static_cast<int>(t1.x()), static_cast<int>(t1.y())),
                cv::Scalar(1000.0 * torso_z_m), cv::FILLED);
  const double radius_m = 0.04;
  for (const auto& [a, b] : {std::pair{shoulder, elbow}, std::pair{elbow, hand}}) {
    for (double t = 0.0; t <= 1.0; t += 0.01) {
      const Eigen::Vector3d p = a + t * (b - a);
      const Eigen::Vector2d uv = camera.Project(p);
      const int r = static_cast<int>(std::lround(camera.Pixels(radius_m, p.z())));
      const auto mm = static_cast<std::uint16_t>(1000.0 * (p.z() - radius_m));
      for (int v = -r; v <= r; ++v) {
        for (int u = -r; u <= r; ++u) {
          const int x = static_cast<int>(std::lround(uv.x())) + u;
          const int y = static_cast<int>(std::lround(uv.y())) + v;
          if (u * u + v * v > r * r || x < 0 || y < 0 || x >= camera.width || y >= camera.height)
            continue;
          auto& d = depth_mm.at<std::uint16_t>(y, x);
          d = std::min(d, mm);
        }
      }
    }
  }
  return depth_mm;
}

/// An arm whose upper arm leaves the shoulder along `upper_dir` and whose forearm goes along
/// `fore_dir` (camera frame, y down), with the default ratios' lengths.
struct Arm {
  Eigen::Vector3d shoulder, elbow, hand;
};
Arm MakeArm(const Eigen::Vector3d& upper_dir, const Eigen::Vector3d& fore_dir) {
  const ElbowOptions o;
  Arm arm;
  arm.shoulder = Eigen::Vector3d(0.2, -0.05, 3.0);
  arm.elbow = arm.shoulder + o.upper_arm_ratio * kHeightM * upper_dir.normalized();
  arm.hand = arm.elbow + o.forearm_ratio * kHeightM * fore_dir.normalized();
  return arm;
}

TEST(EstimateElbow, FindsARaisedOrForwardElbowFromTheDepths) {
  const detect::StereoCamera camera = RgbdCamera();
  detect::DepthProvider depth(camera);
  const Eigen::Vector3d down(0.0, 1.0, 0.0);
  // Elbows out to the side, forward toward the camera, and down-and-out; forearms forward or
  // across. None is the circle's lowest point, where the hanging prior alone would put it.
  const Arm arms[] = {
      MakeArm({1.0, 0.3, 0.0}, {0.0, 0.2, -1.0}),    // chicken wing, forearm to the camera
      MakeArm({0.3, 0.6, -1.0}, {1.0, -0.2, -0.3}),  // elbow forward, forearm outward
      MakeArm({1.0, 1.0, 0.0}, {-0.5, 0.3, -1.0}),   // elbow out and down, forearm across
      MakeArm({0.2, 1.0, -0.5}, {0.6, 0.0, -1.0}),   // a small gesture: elbow near the body
  };
  for (const Arm& arm : arms) {
    depth.SetDepthImage(PaintArm(camera, arm.shoulder, arm.elbow, arm.hand, 3.1));
    const auto e = EstimateElbow(camera, &depth, arm.shoulder, arm.hand, kHeightM, down);
    ASSERT_TRUE(e.has_value());
    EXPECT_FALSE(e->straight);
    // 36 candidates: neighbours are 10 deg apart on a circle of radius <= 0.33 m (<= 5.7 cm).
    EXPECT_LT((e->p_camera - arm.elbow).norm(), 0.05)
        << "true elbow " << arm.elbow.transpose() << ", estimate " << e->p_camera.transpose();
    EXPECT_GT(e->samples, 0);
  }
}

TEST(EstimateElbow, WithoutDepthTheHangingPriorDecides) {
  const detect::StereoCamera camera = RgbdCamera();
  detect::DepthProvider depth(camera);
  const Arm arm = MakeArm({1.0, 0.3, 0.0}, {0.0, 0.2, -1.0});
  // Nothing measured: no estimate.
  depth.SetDepthImage(cv::Mat(camera.height, camera.width, CV_16UC1, cv::Scalar(0)));
  EXPECT_FALSE(EstimateElbow(camera, &depth, arm.shoulder, arm.hand, kHeightM, {0, 1, 0}));
  // Only the wall far behind: every candidate misses alike, the lowest one wins.
  depth.SetDepthImage(cv::Mat(camera.height, camera.width, CV_16UC1, cv::Scalar(4000)));
  const auto e = EstimateElbow(camera, &depth, arm.shoulder, arm.hand, kHeightM, {0, 1, 0});
  ASSERT_TRUE(e.has_value());
  const Eigen::Vector3d axis = (arm.hand - arm.shoulder).normalized();
  const Eigen::Vector3d centre_to_elbow = e->p_camera - arm.shoulder;
  const Eigen::Vector3d across = centre_to_elbow - centre_to_elbow.dot(axis) * axis;
  const Eigen::Vector3d down_across = (Eigen::Vector3d(0, 1, 0) - axis.y() * axis).normalized();
  EXPECT_GT(across.normalized().dot(down_across), std::cos(M_PI / 36.0 + 1e-9));
}

TEST(EstimateElbow, AStretchedArmHasItsElbowOnTheLine) {
  const detect::StereoCamera camera = RgbdCamera();
  detect::DepthProvider depth(camera);
  const ElbowOptions o;
  const Eigen::Vector3d shoulder(0.2, -0.05, 3.0),
      dir = Eigen::Vector3d(0.5, 0.2, -1.0).normalized();
  const Eigen::Vector3d hand =
      shoulder + 1.05 * (o.upper_arm_ratio + o.forearm_ratio) * kHeightM * dir;
  const Eigen::Vector3d elbow = shoulder + o.upper_arm_ratio * kHeightM * dir;
  depth.SetDepthImage(PaintArm(camera, shoulder, elbow, hand, 3.1));
  const auto e = EstimateElbow(camera, &depth, shoulder, hand, kHeightM, {0, 1, 0});
  ASSERT_TRUE(e.has_value());
  EXPECT_TRUE(e->straight);
  EXPECT_LT((e->p_camera - elbow).norm(), 1e-9);
}

TEST(EstimateElbow, AHangingArmIsAtRest) {
  const detect::StereoCamera camera = RgbdCamera();
  detect::DepthProvider depth(camera);
  // Upper arm and forearm 10 and 20 deg from straight down: the hand 15 deg off its shoulder.
  const double up = 10.0 * M_PI / 180.0, fore = 20.0 * M_PI / 180.0;
  const Arm arm = MakeArm({std::sin(up), std::cos(up), 0.0}, {std::sin(fore), std::cos(fore), 0.0});
  depth.SetDepthImage(PaintArm(camera, arm.shoulder, arm.elbow, arm.hand, 3.1));
  EXPECT_FALSE(EstimateElbow(camera, &depth, arm.shoulder, arm.hand, kHeightM, {0, 1, 0}));
  ElbowOptions every_arm;
  every_arm.min_elevation_deg = 0.0;
  const auto e =
      EstimateElbow(camera, &depth, arm.shoulder, arm.hand, kHeightM, {0, 1, 0}, every_arm);
  ASSERT_TRUE(e.has_value());
  EXPECT_LT((e->p_camera - arm.elbow).norm(), 0.05);
}

TEST(EstimateElbow, OutOfViewAndBadOptions) {
  const detect::StereoCamera camera = RgbdCamera();
  detect::DepthProvider depth(camera);
  depth.SetDepthImage(cv::Mat(camera.height, camera.width, CV_16UC1, cv::Scalar(3000)));
  // An arm far to the side of the view.
  EXPECT_FALSE(
      EstimateElbow(camera, &depth, {8.0, 0.0, 2.0}, {8.3, 0.3, 1.8}, kHeightM, {0, 1, 0}));
  ElbowOptions bad;
  bad.candidates = 2;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("candidates"), std::string::npos);
  EXPECT_THROW(
      EstimateElbow(camera, &depth, {0.2, 0.0, 3.0}, {0.4, 0.3, 2.8}, kHeightM, {0, 1, 0}, bad),
      std::invalid_argument);
}

}  // namespace
}  // namespace pointing::track
