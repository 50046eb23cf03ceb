#include "detect/person.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "detect/depth.h"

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

// The first `columns` of every row unknown, as stereo leaves them at the left border.
cv::Mat WithUnknownBand(cv::Mat depth, int columns) {
  depth.colRange(0, columns).setTo(std::numeric_limits<float>::quiet_NaN());
  return depth;
}

TEST(SegmentPersons, PersonCutByTheUnknownBandAtTheBorderIsKept) {
  const StereoCamera camera = Camera320();
  // 1.7 m away, 1.72 m tall, only 10 cm of the body right of a 40 px band without depth (the
  // rest is left of the image): too narrow for min_width_m, but cut by the border, head high.
  const double x1 = (40 - camera.cx) / camera.focal_px * 1.7 + 0.10;
  const cv::Mat depth = WithUnknownBand(RenderDepth(camera, {{-1.5, x1, -0.42, 1.3, 1.7}}), 40);
  EXPECT_TRUE(SegmentPersons(depth, camera, Camera640()).empty());  // off by default
  PersonSegmenterOptions keep;
  keep.keep_cut_by_band = true;
  PersonSegmentationSummary summary;
  const auto people = SegmentPersons(depth, camera, Camera640(), keep, &summary);
  ASSERT_EQ(people.size(), 1u) << summary.BriefReport();
  EXPECT_EQ(summary.accepted_cut, 1);
  EXPECT_NEAR(people[0].depth_m, 1.7, 1e-3);
  EXPECT_NEAR(people[0].width_m, 0.10, 0.02);
  EXPECT_TRUE(people[0].touches_border);
  // The same strip with a known background left of it is not cut: too narrow.
  EXPECT_TRUE(SegmentPersons(RenderDepth(camera, {{-0.07, 0.03, -0.42, 1.3, 1.7}}), camera,
                             Camera640(), keep)
                  .empty());
  // Nor is the strip at the image border itself (the head may be out of the view).
  const double x0 = (0 - camera.cx) / camera.focal_px * 1.7;
  EXPECT_TRUE(SegmentPersons(RenderDepth(camera, {{x0 - 1.0, x0 + 0.1, -0.42, 1.3, 1.7}}), camera,
                             Camera640(), keep)
                  .empty());
}

TEST(SegmentPersons, FurnitureCutByTheBorderIsNotAPerson) {
  const StereoCamera camera = Camera320();
  // A narrow cupboard side 1.0 m high (top 1.0 m above the floor, under min_cut_top_height_m)
  // at the band: rejected as too narrow.
  const double x1 = (40 - camera.cx) / camera.focal_px * 1.7 + 0.10;
  const cv::Mat depth = WithUnknownBand(RenderDepth(camera, {{-1.5, x1, 0.3, 1.3, 1.7}}), 40);
  PersonSegmenterOptions keep;
  keep.keep_cut_by_band = true;
  PersonSegmentationSummary summary;
  EXPECT_TRUE(SegmentPersons(depth, camera, Camera640(), keep, &summary).empty())
      << summary.BriefReport();
  EXPECT_EQ(summary.accepted_cut, 0);
  EXPECT_GE(summary.rejected_size, 1);
}

// A textured stereo pair of frontal rectangles (pattern fixed to each surface) in front of a
// textured wall at 4 m, as the left and right rectified cameras see it.
std::pair<cv::Mat, cv::Mat> RenderStereo(const StereoCamera& camera,
                                         const std::vector<Box3>& boxes) {
  const auto texture = [](double x, double y, int surface) {
    const auto cell = [](double t) { return static_cast<long>(std::floor(t / 0.012)); };
    unsigned h =
        static_cast<unsigned>(cell(x) * 73856093L ^ cell(y) * 19349663L ^ surface * 83492791L);
    h = (h ^ (h >> 13)) * 1274126177u;
    return static_cast<std::uint8_t>(40 + (h >> 24) % 180);
  };
  std::pair<cv::Mat, cv::Mat> pair{cv::Mat(camera.height, camera.width, CV_8UC1),
                                   cv::Mat(camera.height, camera.width, CV_8UC1)};
  for (int eye = 0; eye < 2; ++eye) {
    const double x_eye = eye == 0 ? 0.0 : camera.baseline_m;  // the right camera is at +x
    cv::Mat& image = eye == 0 ? pair.first : pair.second;
    for (int v = 0; v < camera.height; ++v) {
      for (int u = 0; u < camera.width; ++u) {
        const double dx = (u - camera.cx) / camera.focal_px, dy = (v - camera.cy) / camera.focal_px;
        double z = 4.0;
        int surface = 0;
        for (std::size_t k = 0; k < boxes.size(); ++k) {
          const Box3& b = boxes[k];
          const double x = x_eye + dx * b.z, y = dy * b.z;
          if (b.z < z && x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1) {
            z = b.z;
            surface = static_cast<int>(k) + 1;
          }
        }
        image.at<std::uint8_t>(v, u) = texture(x_eye + dx * z, dy * z, surface);
      }
    }
  }
  return pair;
}

TEST(SegmentPersons, PersonAtTheLeftBorderOfAStereoPairIsFound) {
  // SEPO's moved-object take: a person 1.7 m away at the left border, the left half of the
  // body out of the view. Without depth along the border (stereo search band) or with the
  // width test alone, no candidate.
  const StereoCamera camera = Camera320();
  const double x1 = (50 - camera.cx) / camera.focal_px * 1.7;  // the body ends at u = 50 px
  const auto [left, right] = RenderStereo(camera, {{x1 - 0.5, x1, -0.42, 0.6, 1.7}});
  const auto segment = [&](bool match_left_border, bool keep_cut_by_band,
                           PersonSegmentationSummary* summary) {
    DepthOptions depth_options;
    depth_options.match_left_border = match_left_border;
    DepthProvider depth(camera, depth_options);
    depth.SetStereo(left, right);
    cv::Mat coarse;
    StereoCamera coarse_camera;
    depth.Coarse(&coarse, &coarse_camera);
    PersonSegmenterOptions options;
    options.keep_cut_by_band = keep_cut_by_band;
    return SegmentPersons(coarse, coarse_camera, camera, options, summary);
  };
  EXPECT_TRUE(segment(false, true, nullptr).empty());  // no depth left of u = 72 px
  EXPECT_TRUE(segment(true, false, nullptr).empty());  // 21 px unmatched: 12 cm wide
  PersonSegmentationSummary summary;
  const auto people = segment(true, true, &summary);
  ASSERT_EQ(people.size(), 1u) << summary.BriefReport();
  EXPECT_NEAR(people[0].depth_m, 1.7, 0.1);
  // From the band (21 px at 1.7 m) to the body's edge; block matching fattens the edge by up
  // to its half window and a coarse pixel (8 px).
  EXPECT_LE(people[0].box.x, 30);
  EXPECT_GE(people[0].box.br().x, 46);
  EXPECT_LE(people[0].box.br().x, 62);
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
