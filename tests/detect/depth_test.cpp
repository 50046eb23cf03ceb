#include "detect/depth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/check.h"

namespace pointing::detect {
namespace {

StereoCamera Camera640() { return {800.0, 319.5, 239.5, 0.09, 640, 480}; }

// A textured wall with disparity d_wall and a textured square with disparity d_square: the right
// image is the left image shifted by each surface's disparity (rectified geometry, x_r = x_l - d).
void MakePair(int d_wall, int d_square, const cv::Rect& square, cv::Mat* left, cv::Mat* right) {
  cv::RNG rng(7);
  cv::Mat wall(480, 640 + 128, CV_8UC1), tex(square.height, square.width + 128, CV_8UC1);
  rng.fill(wall, cv::RNG::UNIFORM, 0, 255);
  rng.fill(tex, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(wall, wall, cv::Size(3, 3), 0);
  cv::GaussianBlur(tex, tex, cv::Size(3, 3), 0);
  // Texture coordinate of a left pixel is x; the right pixel x_r shows texture x_r + d.
  *left = wall(cv::Rect(0, 0, 640, 480)).clone();
  *right = wall(cv::Rect(d_wall, 0, 640, 480)).clone();
  tex(cv::Rect(0, 0, square.width, square.height)).copyTo((*left)(square));
  const cv::Rect square_right(square.x - d_square, square.y, square.width, square.height);
  tex(cv::Rect(0, 0, square.width, square.height)).copyTo((*right)(square_right));
}

TEST(DepthProvider, RoiRecoversKnownDisparity) {
  const StereoCamera camera = Camera640();
  cv::Mat left, right;
  const cv::Rect square(300, 200, 80, 80);
  MakePair(18, 30, square, &left, &right);  // wall 4.0 m, square 2.4 m (z = f b / d)
  DepthProvider depth(camera);
  depth.SetStereo(left, right);
  cv::Mat z;
  const cv::Rect inner(square.x + 10, square.y + 10, 60, 60);
  const cv::Rect got = depth.Roi(inner, 2.0, 3.0, &z);
  ASSERT_EQ(got, inner);
  int valid = 0;
  for (int r = 0; r < z.rows; ++r) {
    for (int c = 0; c < z.cols; ++c) {
      if (!std::isfinite(z.at<float>(r, c))) continue;
      ++valid;
      EXPECT_NEAR(z.at<float>(r, c), 2.4, 0.03);
    }
  }
  EXPECT_GT(valid, 0.9 * z.total());
  // The wall, searched over its own depth interval.
  const cv::Rect wall_roi(100, 100, 50, 50);
  depth.Roi(wall_roi, 3.5, 4.5, &z);
  int wall_valid = 0;
  for (int r = 0; r < z.rows; ++r) {
    for (int c = 0; c < z.cols; ++c) {
      if (std::isfinite(z.at<float>(r, c))) {
        ++wall_valid;
        EXPECT_NEAR(z.at<float>(r, c), 4.0, 0.06);
      }
    }
  }
  EXPECT_GT(wall_valid, 0.9 * z.total());
}

TEST(DepthProvider, CoarseSeesBothSurfaces) {
  const StereoCamera camera = Camera640();
  cv::Mat left, right;
  const cv::Rect square(300, 200, 120, 120);
  MakePair(18, 30, square, &left, &right);
  DepthProvider depth(camera);
  depth.SetStereo(left, right);
  cv::Mat z;
  StereoCamera coarse;
  depth.Coarse(&z, &coarse);
  ASSERT_EQ(z.cols, 320);
  ASSERT_EQ(z.rows, 240);
  EXPECT_NEAR(z.at<float>(130, 180), 2.4, 0.1);
  EXPECT_NEAR(z.at<float>(50, 250), 4.0, 0.2);
}

TEST(DepthProvider, DepthImageZeroIsUnknown) {
  const StereoCamera camera = Camera640();
  cv::Mat depth_mm(480, 640, CV_16UC1, cv::Scalar(2500));
  depth_mm(cv::Rect(0, 0, 10, 10)).setTo(0);
  DepthProvider depth(camera);
  depth.SetDepthImage(depth_mm);
  cv::Mat z;
  const cv::Rect got = depth.Roi(cv::Rect(-5, -5, 20, 20), 1.0, 3.0, &z);
  EXPECT_EQ(got, cv::Rect(0, 0, 15, 15));
  EXPECT_TRUE(std::isnan(z.at<float>(0, 0)));
  EXPECT_FLOAT_EQ(z.at<float>(12, 12), 2.5f);
}

TEST(DepthProvider, RoiOffImageIsEmptyAndSizesAreChecked) {
  const StereoCamera camera = Camera640();
  DepthProvider depth(camera);
  cv::Mat left(480, 640, CV_8UC3, cv::Scalar::all(0)), small(240, 320, CV_8UC3);
  EXPECT_THROW(depth.SetStereo(small, small), std::invalid_argument);
  depth.SetStereo(left, left);
  cv::Mat z;
  EXPECT_TRUE(depth.Roi(cv::Rect(700, 10, 20, 20), 1.0, 3.0, &z).empty());
  // A textureless pair: nothing is measured, nothing crashes.
  const cv::Rect got = depth.Roi(cv::Rect(0, 0, 640, 480), 1.0, 3.0, &z);
  EXPECT_EQ(got.area(), 640 * 480);
  EXPECT_EQ(cv::countNonZero(z == z), 0);  // all NaN
}

}  // namespace
}  // namespace pointing::detect
