// Depth: accuracy on the real Middlebury Aloe pair with ground truth, triangulation properties,
// region of interest.
#include "capture/depth.h"

#include <gtest/gtest.h>

#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "test_util.h"

namespace pointing::capture {
namespace {

using testing::DataDir;

struct Aloe {
  cv::Mat left, right, gt;  // gt: disparity in pixels at this resolution, 0 = unknown
};

const Aloe& LoadAloe() {
  static const Aloe aloe = [] {
    Aloe a;
    a.left = cv::imread((DataDir() / "stereo-aloe/aloeL.jpg").string());
    a.right = cv::imread((DataDir() / "stereo-aloe/aloeR.jpg").string());
    a.gt = cv::imread((DataDir() / "stereo-aloe/aloeGT.png").string(), cv::IMREAD_UNCHANGED);
    return a;
  }();
  return aloe;
}

/// Rate of matched pixels (estimate and ground truth both known) with |d - d_gt| > 2 px.
double BadRate(const cv::Mat& disparity, const cv::Mat& gt, int* matched) {
  int n = 0, bad = 0;
  for (int y = 0; y < gt.rows; ++y) {
    for (int x = 0; x < gt.cols; ++x) {
      const float d = disparity.at<float>(y, x);
      const int g = gt.at<std::uint8_t>(y, x);
      if (g == 0 || !std::isfinite(d)) continue;
      ++n;
      if (std::abs(d - g) > 2.0f) ++bad;
    }
  }
  *matched = n;
  return n ? static_cast<double>(bad) / n : 1.0;
}

TEST(DisparityEstimator, AloeErrorRateWithinFivePercent) {
  const Aloe& aloe = LoadAloe();
  ASSERT_FALSE(aloe.left.empty());
  // Scaling check: images and ground truth are both 1282x1110 (Middlebury full size) and the GT
  // grey level is the disparity in pixels at that size (median d / gt measured 1.002).
  ASSERT_EQ(aloe.left.size(), aloe.gt.size());
  ASSERT_EQ(aloe.gt.type(), CV_8UC1);
  DisparityOptions options;
  options.algorithm = DisparityAlgorithm::kSemiGlobal;
  options.num_disparities = 256;  // Aloe's largest disparity at full size is 211 px
  options.block_size = 5;
  DisparityEstimator estimator(options);
  cv::Mat disparity;
  const DisparitySummary s = estimator.Compute(aloe.left, aloe.right, &disparity);
  int matched = 0;
  const double bad = BadRate(disparity, aloe.gt, &matched);
  std::printf("aloe SGBM: bad(>2px) %.4f of %d matched pixels, density %.4f, %.0f ms\n", bad,
              matched, s.density, s.time_ms);
  RecordProperty("bad_rate", std::to_string(bad));
  RecordProperty("density", std::to_string(s.density));
  EXPECT_LE(bad, 0.05);
  EXPECT_GT(s.density, 0.5);
  EXPECT_NEAR(s.density, FiniteDensity(disparity), 1e-12);
}

TEST(DisparityEstimator, RoiMatchesTheWholeImageInsideAndIsUnknownOutside) {
  const Aloe& aloe = LoadAloe();
  DisparityOptions options;
  options.algorithm = DisparityAlgorithm::kBlockMatching;
  options.num_disparities = 256;
  options.block_size = 11;
  options.speckle_window_size = 0;  // speckle removal looks beyond a window; keep BM local
  DisparityEstimator estimator(options);
  cv::Mat full, part;
  estimator.Compute(aloe.left, aloe.right, &full);
  const cv::Rect roi(600, 400, 200, 150);
  const DisparitySummary s = estimator.Compute(aloe.left, aloe.right, &part, roi);
  EXPECT_EQ(s.roi, roi);
  EXPECT_EQ(s.roi_pixels, roi.area());
  int same = 0, both = 0;
  for (int y = 0; y < part.rows; ++y) {
    for (int x = 0; x < part.cols; ++x) {
      const float p = part.at<float>(y, x), f = full.at<float>(y, x);
      if (!roi.contains({x, y})) {
        ASSERT_TRUE(std::isnan(p)) << x << "," << y;
        continue;
      }
      if (std::isfinite(p) && std::isfinite(f)) {
        ++both;
        same += std::abs(p - f) <= 1e-6f;
      }
    }
  }
  ASSERT_GT(both, roi.area() / 4);
  EXPECT_EQ(same, both);  // block matching is local: same answer with the context it needs
}

TEST(DisparityEstimator, RejectsBadOptionsAndImages) {
  DisparityOptions bad;
  bad.num_disparities = 50;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("multiple of 16"), std::string::npos);
  EXPECT_THROW(DisparityEstimator{bad}, std::invalid_argument);
  DisparityEstimator ok;
  cv::Mat a(48, 64, CV_8UC1, cv::Scalar(0)), b(48, 32, CV_8UC1, cv::Scalar(0)), d;
  EXPECT_THROW(ok.Compute(a, b, &d), std::invalid_argument);
}

Rectification SyntheticRectification(bool identity) {
  StereoCalibration c;
  c.image_width = 640;
  c.image_height = 480;
  c.K1 = cv::Matx33d(520, 0, 318, 0, 522, 242, 0, 0, 1);
  c.K2 = cv::Matx33d(525, 0, 325, 0, 524, 236, 0, 0, 1);
  if (identity) {
    c.K2 = cv::Matx33d(520, 0, 311, 0, 522, 242, 0, 0, 1);  // rectified: same fx, fy, cy
    c.T = cv::Vec3d(-0.1, 0, 0);
    c.rectified = true;
  } else {
    c.D1 = (cv::Mat_<double>(1, 5) << -0.2, 0.05, 0.001, 0.0, 0.0);
    c.D2 = (cv::Mat_<double>(1, 5) << -0.21, 0.06, 0.0, 0.001, 0.0);
    cv::Rodrigues(cv::Vec3d(0.01, 0.02, -0.005), c.R);
    c.T = cv::Vec3d(-0.12, 0.002, 0.001);
  }
  return ComputeRectification(c);
}

TEST(Triangulate, InvertsProjection) {
  // triangulate(project(p)) == p over random points in front of both cameras (GTSAM-style).
  for (const bool identity : {true, false}) {
    const Rectification r = SyntheticRectification(identity);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> xy(-1.5, 1.5), z(0.4, 8.0);
    for (int i = 0; i < 1000; ++i) {
      const Eigen::Vector3d p(xy(rng), xy(rng), z(rng));
      const RectifiedPixel px = ProjectRectified(r, p);
      EXPECT_GT(px.disparity_px, 0);
      const auto back = Triangulate(r, px.u_px, px.v_px, px.disparity_px);
      ASSERT_TRUE(back.has_value());
      EXPECT_LT((*back - p).norm(), 1e-9 * p.norm()) << "identity=" << identity << " i=" << i;
    }
  }
}

TEST(Triangulate, DepthImageAgreesAndUnknownStaysUnknown) {
  const Rectification r = SyntheticRectification(false);
  cv::Mat disparity(4, 4, CV_32FC1, cv::Scalar(20.0f)), depth;
  disparity.at<float>(1, 2) = std::numeric_limits<float>::quiet_NaN();
  disparity.at<float>(3, 3) = -5.0f;  // beyond infinity
  DisparityToDepth(r, disparity, &depth);
  const auto p = Triangulate(r, 0, 0, 20.0);
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(depth.at<float>(0, 0), p->z(), 1e-5 * p->z());
  EXPECT_TRUE(std::isnan(depth.at<float>(1, 2)));
  EXPECT_TRUE(std::isnan(depth.at<float>(3, 3)));
  EXPECT_FALSE(Triangulate(r, 0, 0, std::nan("")).has_value());
  EXPECT_FALSE(Triangulate(r, 0, 0, -5.0).has_value());
  EXPECT_NEAR(FiniteDensity(depth), 14.0 / 16.0, 1e-12);
}

TEST(BackprojectDepth, InvertsThePinholeProjection) {
  const cv::Matx33d K(610, 0, 321, 0, 612, 238, 0, 0, 1);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> xy(-1, 1), z(0.3, 6);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(xy(rng), xy(rng), z(rng));
    const double u = K(0, 0) * p.x() / p.z() + K(0, 2), v = K(1, 1) * p.y() / p.z() + K(1, 2);
    const auto back = BackprojectDepth(K, u, v, p.z());
    ASSERT_TRUE(back.has_value());
    EXPECT_LT((*back - p).norm(), 1e-12 * p.norm());
  }
  EXPECT_FALSE(BackprojectDepth(K, 1, 1, 0).has_value());
}

}  // namespace
}  // namespace pointing::capture
