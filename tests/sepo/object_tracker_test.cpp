// SEPO's object tracker (seed 000, II.C) on synthetic stereo scenes with known geometry: a
// coloured box face at a known depth in front of a textured grey wall.
#include "sepo/object_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace pointing::sepo {
namespace {

constexpr int kW = 320, kH = 240;
const StereoGeometry kCamera{};  // 400 px, (159.5, 119.5), 9 cm

struct Scene {
  cv::Rect object{150, 100, 30, 24};  // left-image footprint, pixels
  double object_z_m = 2.0;
  double wall_z_m = 3.0;
  cv::Scalar object_bgr{40, 40, 200};  // red
  cv::Scalar wall_bgr{128, 128, 128};  // grey
  bool show_object = true;
};

// Texture that moves with the surface: value noise indexed by the surface's own pixel column.
cv::Mat Texture(int rows, int cols, int seed) {
  cv::Mat small(rows / 4 + 2, cols / 4 + 2, CV_32F), big;
  cv::RNG rng(seed);
  rng.fill(small, cv::RNG::UNIFORM, 0.75, 1.0);
  cv::resize(small, big, cv::Size(cols + 8, rows + 8), 0, 0, cv::INTER_CUBIC);
  return big;
}

struct Images {
  TrackerImages images;
  cv::Mat truth_depth;
};

Images Render(const Scene& s) {
  const int d_obj =
      static_cast<int>(std::lround(kCamera.focal_px * kCamera.baseline_m / s.object_z_m));
  const int d_wall =
      static_cast<int>(std::lround(kCamera.focal_px * kCamera.baseline_m / s.wall_z_m));
  static const cv::Mat wall_tex = Texture(kH, kW + 64, 7);
  static const cv::Mat obj_tex = Texture(kH, kW + 64, 11);
  Images out;
  cv::Mat left(kH, kW, CV_8UC3), right(kH, kW, CV_8UC3), depth(kH, kW, CV_32F);
  auto shade = [](const cv::Scalar& c, float t) {
    return cv::Vec3b(cv::saturate_cast<uchar>(c[0] * t), cv::saturate_cast<uchar>(c[1] * t),
                     cv::saturate_cast<uchar>(c[2] * t));
  };
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      // Left: pixel u sees surface column u.
      const bool on_obj = s.show_object && s.object.contains(cv::Point(u, v));
      left.at<cv::Vec3b>(v, u) = on_obj ? shade(s.object_bgr, obj_tex.at<float>(v, u - s.object.x))
                                        : shade(s.wall_bgr, wall_tex.at<float>(v, u));
      depth.at<float>(v, u) = static_cast<float>(on_obj ? s.object_z_m : s.wall_z_m);
      // Right: pixel u sees left column u + d.
      const bool on_obj_r = s.show_object && s.object.contains(cv::Point(u + d_obj, v));
      right.at<cv::Vec3b>(v, u) =
          on_obj_r ? shade(s.object_bgr, obj_tex.at<float>(v, u + d_obj - s.object.x))
                   : shade(s.wall_bgr, wall_tex.at<float>(v, std::min(u + d_wall, kW + 63)));
    }
  }
  out.images.left_bgr = left;
  out.images.depth_m = depth;
  out.images.right_bgr = right;
  out.truth_depth = depth;
  return out;
}

// Centre of the object's visible surface (the footprint's centroid at its depth).
Eigen::Vector3d SurfaceCentre(const Scene& s) {
  const double u = s.object.x + 0.5 * (s.object.width - 1),
               v = s.object.y + 0.5 * (s.object.height - 1);
  return kCamera.Backproject(u, v, s.object_z_m);
}

TEST(ObjectTracker, PullsAHitPointNearTheObjectToItsCentre) {
  Scene s;
  Images f = Render(s);
  ObjectTracker tracker(kCamera);
  // SEPO's hit point misses the centre by ~5 cm (10 px at 2 m): inside the object, off-centre.
  const Eigen::Vector3d hit = kCamera.Backproject(156, 106, 2.0);
  TrackResult r = tracker.Start(f.images, hit);
  ASSERT_TRUE(r.ok()) << ToString(r.status);
  for (int k = 0; k < 3; ++k) r = tracker.Update(f.images);
  ASSERT_TRUE(r.ok()) << ToString(r.status);
  const Eigen::Vector3d truth = SurfaceCentre(s);
  EXPECT_NEAR(r.centre_px.x(), 164.5, 1.5);
  EXPECT_NEAR(r.centre_px.y(), 111.5, 1.5);
  ASSERT_TRUE(r.p_camera);
  EXPECT_LT((*r.p_camera - truth).norm(), 0.01) << r.p_camera->transpose();
}

TEST(ObjectTracker, FollowsAMovingObjectAndReportsLossWhenItLeavesTheView) {
  Scene s;
  Images f = Render(s);
  ObjectTracker tracker(kCamera);
  ASSERT_TRUE(tracker.Start(f.images, SurfaceCentre(s)).ok());
  int lost_at = -1;
  TrackStatus lost_status = TrackStatus::kTracking;
  for (int k = 1; k < 80 && lost_at < 0; ++k) {
    s.object.x += 3;  // 3 px per frame to the right (1.5 cm at 2 m)
    f = Render(s);
    const TrackResult r = tracker.Update(f.images);
    if (!r.ok()) {
      lost_at = k;
      lost_status = r.status;
      break;
    }
    // Visible part of the object (clipped by the image border).
    const cv::Rect visible = s.object & cv::Rect(0, 0, kW, kH);
    ASSERT_TRUE(r.p_camera);
    const Eigen::Vector3d truth =
        kCamera.Backproject(visible.x + 0.5 * (visible.width - 1),
                            visible.y + 0.5 * (visible.height - 1), s.object_z_m);
    EXPECT_LT((*r.p_camera - truth).norm(), 0.02) << "frame " << k;
  }
  // The object's left edge passes the border (x = 320) at frame 57.
  ASSERT_GT(lost_at, 0);
  EXPECT_GE(lost_at, 50);
  EXPECT_LE(lost_at, 58);
  EXPECT_NE(lost_status, TrackStatus::kNotStarted);
  EXPECT_FALSE(tracker.tracking());
  EXPECT_EQ(tracker.Update(f.images).status, TrackStatus::kNotStarted);
}

TEST(ObjectTracker, CollapsesWhenTheObjectDisappears) {
  Scene s;
  ObjectTracker tracker(kCamera);
  ASSERT_TRUE(tracker.Start(Render(s).images, SurfaceCentre(s)).ok());
  s.show_object = false;
  const TrackResult r = tracker.Update(Render(s).images);
  EXPECT_EQ(r.status, TrackStatus::kCollapsed);
  EXPECT_FALSE(r.p_camera);
}

TEST(ObjectTracker, UniformColourMatchingTheBackgroundIsNoContrast) {
  Scene s;
  s.wall_bgr = s.object_bgr;  // red box on a red wall
  ObjectTracker tracker(kCamera);
  const TrackResult r = tracker.Start(Render(s).images, SurfaceCentre(s));
  EXPECT_EQ(r.status, TrackStatus::kNoContrast);
  EXPECT_FALSE(tracker.tracking());
}

TEST(ObjectTracker, GreyObjectHasNoColourToTrack) {
  Scene s;
  s.object_bgr = cv::Scalar(90, 90, 90);
  ObjectTracker tracker(kCamera);
  EXPECT_EQ(tracker.Start(Render(s).images, SurfaceCentre(s)).status, TrackStatus::kNoContrast);
}

TEST(ObjectTracker, HitPointWithoutDepthIsLost) {
  Scene s;
  Images f = Render(s);
  f.images.depth_m.setTo(cv::Scalar(std::nan("")));
  ObjectTracker tracker(kCamera);
  EXPECT_EQ(tracker.Start(f.images, SurfaceCentre(s)).status, TrackStatus::kNoDepth);
  // Neither depth nor a right image: no depth either.
  f.images.depth_m.release();
  f.images.right_bgr.release();
  EXPECT_EQ(tracker.Start(f.images, SurfaceCentre(s)).status, TrackStatus::kNoDepth);
}

TEST(ObjectTracker, HitPointOutsideTheImageOrBehindTheCamera) {
  Scene s;
  const Images f = Render(s);
  ObjectTracker tracker(kCamera);
  EXPECT_EQ(tracker.Start(f.images, Eigen::Vector3d(5.0, 0, 2.0)).status, TrackStatus::kLeftImage);
  EXPECT_EQ(tracker.Start(f.images, Eigen::Vector3d(0, 0, -1.0)).status, TrackStatus::kLeftImage);
  EXPECT_EQ(tracker.Start(f.images, Eigen::Vector3d(NAN, 0, 2.0)).status, TrackStatus::kLeftImage);
}

TEST(ObjectTracker, MatchesTheStereoPairOnABandWithoutADepthImage) {
  Scene s;
  Images f = Render(s);
  f.images.depth_m.release();  // the tracker runs SGBM on a band around its window
  ObjectTracker tracker(kCamera);
  const TrackResult r = tracker.Start(f.images, SurfaceCentre(s));
  ASSERT_TRUE(r.ok()) << ToString(r.status);
  ASSERT_TRUE(r.p_camera);
  // Integer disparity 18 px at 2 m: depth exact up to SGBM's sub-pixel error (0.1 px ~ 1 cm).
  EXPECT_NEAR(r.p_camera->z(), s.object_z_m, 0.05);
  EXPECT_LT((*r.p_camera - SurfaceCentre(s)).norm(), 0.06);
}

TEST(ObjectTracker, RejectsBadImagesAndOptions) {
  ObjectTracker tracker(kCamera);
  TrackerImages empty;
  EXPECT_THROW(tracker.Start(empty, Eigen::Vector3d(0, 0, 2)), std::invalid_argument);
  Scene s;
  Images f = Render(s);
  f.images.depth_m = cv::Mat(10, 10, CV_32F, cv::Scalar(2.0));
  EXPECT_THROW(tracker.Start(f.images, SurfaceCentre(s)), std::invalid_argument);
  ObjectTrackerOptions bad;
  bad.num_disparities = 40;
  EXPECT_FALSE(bad.IsValid());
  EXPECT_THROW(ObjectTracker(kCamera, bad), std::invalid_argument);
}

}  // namespace
}  // namespace pointing::sepo
