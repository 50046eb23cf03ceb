#include "detect/person.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace pointing::detect {
namespace {

StereoCamera Camera320() { return {400.0, 159.5, 119.5, 0.09, 320, 240}; }
StereoCamera Camera640() { return {800.0, 319.5, 239.5, 0.09, 640, 480}; }

struct Box3 {
  double x0, x1, y0, y1, z;  // a frontal rectangle at depth z, metres
};

// Ray casting of a room: a level floor 1.3 m below the camera, a wall at 5 m, and frontal boxes.
cv::Mat RenderDepth(const StereoCamera& camera, const std::vector<Box3>& boxes) {
  cv::Mat depth(camera.height, camera.width, CV_32FC1);
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const double dx = (u - camera.cx) / camera.focal_px, dy = (v - camera.cy) / camera.focal_px;
      double z = 5.0;
      if (dy > 0) z = std::min(z, 1.3 / dy);
      for (const auto& b : boxes) {
        const double x = dx * b.z, y = dy * b.z;
        if (x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1) z = std::min(z, b.z);
      }
      depth.at<float>(v, u) = static_cast<float>(z);
    }
  }
  return depth;
}

TEST(SegmentPersons, FindsStandingPersonAndRejectsRoom) {
  const StereoCamera camera = Camera320();
  // 0.5 m wide, 1.7 m tall (head 0.4 m above the camera), feet on the floor, 2.5 m away.
  const cv::Mat depth = RenderDepth(camera, {{-0.25, 0.25, -0.4, 1.3, 2.5}});
  PersonSegmentationSummary summary;
  const auto people = SegmentPersons(depth, camera, Camera640(), {}, &summary);
  ASSERT_EQ(people.size(), 1u) << summary.BriefReport();
  const PersonRegion& p = people[0];
  EXPECT_NEAR(p.depth_m, 2.5, 1e-3);
  EXPECT_NEAR(p.width_m, 0.5, 0.03);
  // At 2.5 m the image (+-120 px at f = 400) ends 0.75 m below the camera: the legs are cut.
  EXPECT_NEAR(p.height_m, 0.4 + 120.0 / 400.0 * 2.5, 0.03);
  EXPECT_TRUE(p.touches_border);
  // Box in full-resolution pixels: x = 319.5 + 800 * (-0.25) / 2.5 = 239.5.
  EXPECT_NEAR(p.box.x, 240, 3);
  EXPECT_NEAR(p.box.y, 239.5 - 800 * 0.4 / 2.5, 3);
  EXPECT_EQ(p.mask.size(), p.box.size());
}

TEST(SegmentPersons, FloorIsCutAtTheFeet) {
  const StereoCamera camera = Camera320();
  // 4.5 m away the whole person is in view, standing on the floor 0.5 m before the wall.
  const cv::Mat depth = RenderDepth(camera, {{-0.25, 0.25, -0.4, 1.3, 4.5}});
  const auto people = SegmentPersons(depth, camera, Camera640());
  ASSERT_EQ(people.size(), 1u);
  // The floor margin (0.1 m) takes the lowest part of the legs.
  EXPECT_NEAR(people[0].height_m, 1.6, 0.04);
  EXPECT_FALSE(people[0].touches_border);
  PersonSegmenterOptions keep_floor;
  keep_floor.remove_floor = false;
  // Joined to the floor the component is the size of the room.
  EXPECT_TRUE(SegmentPersons(depth, camera, Camera640(), keep_floor).empty());
}

TEST(SegmentPersons, TwoPeopleNearestFirst) {
  const StereoCamera camera = Camera320();
  const cv::Mat depth =
      RenderDepth(camera, {{-1.0, -0.5, -0.3, 1.3, 3.2}, {0.4, 0.9, -0.45, 1.3, 2.2}});
  const auto people = SegmentPersons(depth, camera, Camera640());
  ASSERT_EQ(people.size(), 2u);
  EXPECT_NEAR(people[0].depth_m, 2.2, 1e-3);
  EXPECT_NEAR(people[1].depth_m, 3.2, 1e-3);
}

TEST(SegmentPersons, RejectsObjectsThatAreNotPersonSized) {
  const StereoCamera camera = Camera320();
  // A 1.5 m x 0.4 m table top, a 0.2 m box on the floor, a 0.05 m pole.
  const cv::Mat depth = RenderDepth(
      camera,
      {{-0.75, 0.75, 0.5, 0.9, 2.5}, {0.5, 0.7, 1.1, 1.3, 2.0}, {-0.8, -0.75, -0.5, 1.3, 3.0}});
  PersonSegmentationSummary summary;
  EXPECT_TRUE(SegmentPersons(depth, camera, Camera640(), {}, &summary).empty())
      << summary.BriefReport();
  EXPECT_GE(summary.rejected_size + summary.rejected_shape, 2);
}

TEST(SegmentPersons, MissingDepthGivesNothing) {
  const StereoCamera camera = Camera320();
  cv::Mat nan(240, 320, CV_32FC1, cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_TRUE(SegmentPersons(nan, camera, Camera640()).empty());
  cv::Mat zeros(240, 320, CV_32FC1, cv::Scalar(0));
  EXPECT_TRUE(SegmentPersons(zeros, camera, Camera640()).empty());
}

TEST(SegmentPersons, TooCloseAndCutByTheBorder) {
  const StereoCamera camera = Camera320();
  // A person 0.9 m away fills the frame top to bottom: kept, flagged at the border.
  const cv::Mat depth = RenderDepth(camera, {{-0.25, 0.25, -0.4, 1.3, 0.9}});
  const auto people = SegmentPersons(depth, camera, Camera640());
  ASSERT_EQ(people.size(), 1u);
  EXPECT_TRUE(people[0].touches_border);
}

TEST(PersonSegmenter, ReusedBuffersGiveTheResultOfAFreshCall) {
  // One segmenter over scenes with two, one and no people: each call equals a one-off call
  // (nothing of an earlier call's candidates, labels or masks leaks into a later one).
  const StereoCamera camera = Camera320();
  const std::vector<cv::Mat> scenes = {
      RenderDepth(camera, {{-1.0, -0.5, -0.3, 1.3, 3.2}, {0.4, 0.9, -0.45, 1.3, 2.2}}),
      RenderDepth(camera, {{-0.25, 0.25, -0.4, 1.3, 2.5}}), RenderDepth(camera, {}),
      RenderDepth(camera, {{0.4, 0.9, -0.45, 1.3, 2.2}, {-1.0, -0.5, -0.3, 1.3, 3.2}})};
  PersonSegmenter segmenter;
  for (std::size_t k = 0; k < scenes.size(); ++k) {
    const auto fresh = SegmentPersons(scenes[k], camera, Camera640());
    const auto reused = segmenter.Segment(scenes[k], camera, Camera640());
    ASSERT_EQ(reused.size(), fresh.size()) << "scene " << k;
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      EXPECT_EQ(reused[i].box, fresh[i].box) << "scene " << k;
      EXPECT_EQ(reused[i].depth_m, fresh[i].depth_m) << "scene " << k;
      EXPECT_EQ(reused[i].pixels, fresh[i].pixels) << "scene " << k;
      ASSERT_EQ(reused[i].mask.size(), fresh[i].mask.size()) << "scene " << k;
      EXPECT_EQ(cv::countNonZero(reused[i].mask != fresh[i].mask), 0) << "scene " << k;
    }
  }
}

}  // namespace
}  // namespace pointing::detect
