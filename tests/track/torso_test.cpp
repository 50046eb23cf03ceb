// TorsoEstimator on painted RGB-D depth images: a wall, a chest (a vertical plane turned by a
// known yaw) and optionally an arm held in front of it, which the robust fit must drop.
#include "track/torso.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace pointing::track {
namespace {

constexpr double kDeg = M_PI / 180.0;
const Eigen::Vector3d kFace(0.1, -0.3, 3.0);
constexpr double kDropM = 0.24, kHalfWidthM = 0.18;

// Registered depth: baseline 0, no disparity noise model.
detect::StereoCamera RgbdCamera() { return {400.0, 159.5, 119.5, 0.0, 320, 240}; }

/// Millimetre depths: the wall at 4.5 m; a chest 0.5 m wide and 0.6 m tall from the shoulder
/// line down whose surface meets the face's vertical at chest_z_m and turns by yaw_deg
/// (z = chest_z + tan(yaw) (x - x_face)); optionally an arm 0.3 m in front of it across the band.
cv::Mat PaintChest(const detect::StereoCamera& camera, double chest_z_m, double yaw_deg, bool arm) {
  cv::Mat depth_mm(camera.height, camera.width, CV_16UC1, cv::Scalar(4500));
  const double slope = std::tan(yaw_deg * kDeg);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      // The chest plane along this pixel's ray: x = (u - cx) z / f, z = chest_z + slope (x - x0).
      const double k = (u + 0.5 - camera.cx) / camera.focal_px;
      const double z = (chest_z_m - slope * kFace.x()) / (1.0 - slope * k);
      const Eigen::Vector3d p = camera.Backproject(u + 0.5, v + 0.5, z);
      const double along = (p.x() - kFace.x()) * std::cos(yaw_deg * kDeg) +
                           (p.z() - chest_z_m) * std::sin(yaw_deg * kDeg);
      const double below = p.y() - (kFace.y() + kDropM);
      if (std::abs(along) < 0.25 && below > -0.02 && below < 0.6) {
        depth_mm.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(1000.0 * z));
      }
      // The arm: a 9 cm tall bar across the band's upper half, 0.3 m in front of the chest.
      if (arm && below > 0.03 && below < 0.12 && p.x() > kFace.x() - 0.05) {
        depth_mm.at<std::uint16_t>(v, u) =
            static_cast<std::uint16_t>(std::lround(1000.0 * (z - 0.3)));
      }
    }
  }
  return depth_mm;
}

TEST(TorsoEstimator, RecoversTheTurnAndSurfaceOfAPlaneChest) {
  const detect::StereoCamera camera = RgbdCamera();
  detect::DepthProvider depth(camera);
  TorsoEstimator torso;
  for (const double yaw_deg : {-35.0, -10.0, 0.0, 20.0, 30.0}) {
    for (const bool arm : {false, true}) {
      depth.SetDepthImage(PaintChest(camera, 3.1, yaw_deg, arm));
      const auto t = torso.Estimate(camera, &depth, kFace, kDropM, kHalfWidthM);
      ASSERT_TRUE(t.has_value()) << yaw_deg << " arm " << arm;
      // Millimetre quantisation of 3 m depths over a 0.29 m band: well under a degree.
      EXPECT_NEAR(t->yaw_rad / kDeg, yaw_deg, 1.0) << "arm " << arm;
      EXPECT_NEAR(t->surface_camera.z(), 3.1, 0.01) << yaw_deg << " arm " << arm;
      EXPECT_NEAR(t->surface_camera.x(), kFace.x(), 1e-12);
      EXPECT_NEAR(t->surface_camera.y(), kFace.y() + kDropM, 1e-12);
      EXPECT_LT(t->rms_m, 0.005);
      EXPECT_GE(t->samples, torso.options().min_samples);
    }
  }
}

TEST(TorsoEstimator, NoEstimateWithoutMeasuredChest) {
  const detect::StereoCamera camera = RgbdCamera();
  detect::DepthProvider depth(camera);
  TorsoEstimator torso;
  depth.SetDepthImage(cv::Mat(camera.height, camera.width, CV_16UC1, cv::Scalar(0)));
  EXPECT_FALSE(torso.Estimate(camera, &depth, kFace, kDropM, kHalfWidthM));
  // Only the wall 1.5 m behind the face: outside the searched depths.
  depth.SetDepthImage(cv::Mat(camera.height, camera.width, CV_16UC1, cv::Scalar(4500)));
  EXPECT_FALSE(torso.Estimate(camera, &depth, kFace, kDropM, kHalfWidthM));
  // A face out of the image: nothing to search.
  depth.SetDepthImage(PaintChest(camera, 3.1, 0.0, false));
  EXPECT_FALSE(torso.Estimate(camera, &depth, Eigen::Vector3d(9.0, 0.0, 3.0), kDropM, kHalfWidthM));
  // Update without a fit restarts its filter: the next fit is taken as it is.
  EXPECT_FALSE(
      torso.Update(camera, &depth, Eigen::Vector3d(9.0, 0.0, 3.0), kDropM, kHalfWidthM, 0.0));
  depth.SetDepthImage(PaintChest(camera, 3.1, 20.0, false));
  const auto t = torso.Update(camera, &depth, kFace, kDropM, kHalfWidthM, 0.1);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(t->yaw_rad / kDeg, 20.0, 1.0);
}

TEST(TorsoEstimator, UpdateLowPassFiltersTheTurn) {
  const detect::StereoCamera camera = RgbdCamera();
  detect::DepthProvider depth(camera);
  TorsoOptions options;
  options.time_constant_s = 0.3;
  TorsoEstimator torso(options);
  depth.SetDepthImage(PaintChest(camera, 3.1, 0.0, false));
  const double yaw0 = torso.Update(camera, &depth, kFace, kDropM, kHalfWidthM, 0.0)->yaw_rad;
  depth.SetDepthImage(PaintChest(camera, 3.1, 30.0, false));
  const double raw = torso.Estimate(camera, &depth, kFace, kDropM, kHalfWidthM)->yaw_rad;
  const double yaw1 = torso.Update(camera, &depth, kFace, kDropM, kHalfWidthM, 0.1)->yaw_rad;
  // One step of a first-order filter: yaw0 + (1 - exp(-dt / tau)) (raw - yaw0).
  EXPECT_NEAR(yaw1, yaw0 + (1.0 - std::exp(-0.1 / 0.3)) * (raw - yaw0), 1e-12);
  // Reset forgets the past.
  torso.Reset();
  EXPECT_NEAR(torso.Update(camera, &depth, kFace, kDropM, kHalfWidthM, 0.2)->yaw_rad, raw, 1e-12);
}

TEST(TorsoEstimator, HoldKeepsTheLastFitForMaxHoldSeconds) {
  const detect::StereoCamera camera = RgbdCamera();
  detect::DepthProvider depth(camera);
  TorsoOptions options;
  options.max_hold_s = 2.0;
  TorsoEstimator torso(options);
  EXPECT_FALSE(torso.Hold(0.0)) << "nothing fitted yet";
  depth.SetDepthImage(PaintChest(camera, 3.1, 25.0, false));
  const auto fit = torso.Update(camera, &depth, kFace, kDropM, kHalfWidthM, 1.0);
  ASSERT_TRUE(fit);
  // Held unchanged, however many frames ask, up to max_hold_s after the fit.
  for (const double t : {1.0, 1.5, 2.9, 3.0}) {
    const auto held = torso.Hold(t);
    ASSERT_TRUE(held) << t;
    EXPECT_EQ(held->yaw_rad, fit->yaw_rad);
    EXPECT_EQ(held->surface_camera, fit->surface_camera);
  }
  EXPECT_FALSE(torso.Hold(3.01));
  // A later fit restarts the clock; Reset and max_hold_s = 0 end every hold.
  ASSERT_TRUE(torso.Update(camera, &depth, kFace, kDropM, kHalfWidthM, 3.5));
  EXPECT_TRUE(torso.Hold(5.4));
  torso.Reset();
  EXPECT_FALSE(torso.Hold(3.5));
  options.max_hold_s = 0.0;
  TorsoEstimator never(options);
  ASSERT_TRUE(never.Update(camera, &depth, kFace, kDropM, kHalfWidthM, 0.0));
  EXPECT_FALSE(never.Hold(0.0));
}

TEST(TurnedShoulders, TurnThePairAboutItsCentreAlongTheChest) {
  const Eigen::Vector3d centre(0.1, -0.06, 3.1);
  for (const double yaw_deg : {-30.0, 0.0, 25.0}) {
    const double yaw = yaw_deg * kDeg;
    const auto [left, right] = TurnedShoulders(centre, yaw, kHalfWidthM, true);
    EXPECT_NEAR((left - right).norm(), 2.0 * kHalfWidthM, 1e-12);
    EXPECT_NEAR((0.5 * (left + right) - centre).norm(), 0.0, 1e-12);
    // The shoulder line runs along the chest (dz / dx = tan yaw), the person's left at +x,
    // level.
    EXPECT_NEAR((left - right).z() / (left - right).x(), std::tan(yaw), 1e-12);
    EXPECT_GT(left.x(), right.x());
    EXPECT_NEAR(left.y(), centre.y(), 1e-12);
    EXPECT_NEAR(right.y(), centre.y(), 1e-12);
    // Seen from behind the sides swap.
    const auto [left_b, right_b] = TurnedShoulders(centre, yaw, kHalfWidthM, false);
    EXPECT_NEAR((left_b - right).norm(), 0.0, 1e-12);
    EXPECT_NEAR((right_b - left).norm(), 0.0, 1e-12);
  }
}

TEST(TorsoOptions, InvalidOptionsThrow) {
  TorsoOptions options;
  options.max_yaw_deg = 95.0;
  EXPECT_THROW(TorsoEstimator{options}, std::invalid_argument);
  options = {};
  options.min_samples = 1;
  EXPECT_THROW(TorsoEstimator{options}, std::invalid_argument);
  options = {};
  options.max_hold_s = -1.0;
  EXPECT_THROW(TorsoEstimator{options}, std::invalid_argument);
  EXPECT_TRUE(TorsoOptions{}.IsValid());
}

}  // namespace
}  // namespace pointing::track
