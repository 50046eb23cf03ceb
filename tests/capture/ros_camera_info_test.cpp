// LoadRosCameraInfoPair on camera_info YAML files with known numbers.
#include <gtest/gtest.h>

#include <fstream>

#include <opencv2/calib3d.hpp>

#include "capture/calibration.h"
#include "common/check.h"
#include "support/scratch_dir.h"
#include "test_util.h"

namespace pointing::capture {
namespace {

namespace fs = std::filesystem;

std::string List(const double* v, int n) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (int i = 0; i < n; ++i) s << (i ? ", " : "") << v[i];
  return s.str() + "]";
}

/// The layout camera_calibration (ROS) writes.
void WriteCameraInfo(const fs::path& file, const std::string& name, int w, int h,
                     const cv::Matx33d& K, const cv::Mat& D, const cv::Matx33d& R,
                     const cv::Matx34d& P) {
  std::ofstream out(file);
  out << "image_width: " << w << "\nimage_height: " << h << "\ncamera_name: " << name
      << "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: " << List(K.val, 9)
      << "\ndistortion_model: plumb_bob\ndistortion_coefficients:\n  rows: 1\n  cols: " << D.total()
      << "\n  data: " << List(D.ptr<double>(), static_cast<int>(D.total()))
      << "\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: " << List(R.val, 9)
      << "\nprojection_matrix:\n  rows: 3\n  cols: 4\n  data: " << List(P.val, 12) << "\n";
}

TEST(LoadRosCameraInfoPair, HandWrittenRectifiedPair) {
  // Known answer by hand: fx = 500, P2[0][3] = -fx * B = -60 -> B = 0.12 m, T = (-0.12, 0, 0).
  const pointing::testing::ScratchDir dir_scratch("ros");
  const fs::path dir = dir_scratch.path();
  const cv::Matx33d K(500, 0, 320, 0, 500, 240, 0, 0, 1);
  const cv::Mat D = cv::Mat::zeros(1, 5, CV_64F);
  WriteCameraInfo(dir / "left.yaml", "left", 640, 480, K, D, cv::Matx33d::eye(),
                  cv::Matx34d(500, 0, 320, 0, 0, 500, 240, 0, 0, 0, 1, 0));
  WriteCameraInfo(dir / "right.yaml", "right", 640, 480, K, D, cv::Matx33d::eye(),
                  cv::Matx34d(500, 0, 320, -60, 0, 500, 240, 0, 0, 0, 1, 0));
  const StereoCalibration c = LoadRosCameraInfoPair(dir / "left.yaml", dir / "right.yaml");
  EXPECT_EQ(c.image_width, 640);
  EXPECT_EQ(c.image_height, 480);
  EXPECT_NEAR(c.T[0], -0.12, 1e-15);
  EXPECT_NEAR(c.T[1], 0, 1e-15);
  EXPECT_NEAR(c.T[2], 0, 1e-15);
  EXPECT_NEAR(c.baseline_m(), 0.12, 1e-15);
  EXPECT_NEAR(cv::norm(cv::Mat(c.R), cv::Mat(cv::Matx33d::eye())), 0, 1e-15);
  EXPECT_TRUE(c.rectified);
  EXPECT_DOUBLE_EQ(c.K1(0, 0), 500);
}

TEST(LoadRosCameraInfoPair, RecoversTheStereoExtrinsicsOfARectifiedPair) {
  // A pair with known R, T: cv::stereoRectify (independent of the reader) gives the rectification
  // and projection matrices a ROS driver would publish; the reader must return R and T.
  const cv::Matx33d K1(532.8, 0, 342.5, 0, 532.9, 233.9, 0, 0, 1);
  const cv::Matx33d K2(537.4, 0, 327.7, 0, 536.7, 250.5, 0, 0, 1);
  const cv::Mat D1 = (cv::Mat_<double>(1, 5) << -0.28, 0.09, 0.001, -0.0002, 0.0);
  const cv::Mat D2 = (cv::Mat_<double>(1, 5) << -0.29, 0.11, -0.0005, 0.0003, 0.0);
  cv::Matx33d R;
  cv::Rodrigues(cv::Vec3d(0.01, -0.02, 0.005), R);
  const cv::Vec3d T(-0.0998, 0.0012, -0.0021);
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(cv::Mat(K1), D1, cv::Mat(K2), D2, {640, 480}, cv::Mat(R), cv::Mat(T), R1, R2,
                    P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0);
  const pointing::testing::ScratchDir dir_scratch("ros");
  const fs::path dir = dir_scratch.path();
  WriteCameraInfo(dir / "left.yaml", "left", 640, 480, K1, D1, cv::Matx33d(R1), cv::Matx34d(P1));
  WriteCameraInfo(dir / "right.yaml", "right", 640, 480, K2, D2, cv::Matx33d(R2), cv::Matx34d(P2));
  const StereoCalibration c = LoadRosCameraInfoPair(dir / "left.yaml", dir / "right.yaml");
  EXPECT_FALSE(c.rectified);
  EXPECT_LT(cv::norm(cv::Mat(c.R), cv::Mat(R), cv::NORM_INF), 1e-9);
  EXPECT_LT(cv::norm(c.T - T, cv::NORM_INF), 1e-9);
  EXPECT_LT(cv::norm(cv::Mat(c.K2), cv::Mat(K2), cv::NORM_INF), 1e-12);
  EXPECT_LT(cv::norm(c.D1, D1, cv::NORM_INF), 1e-15);
  EXPECT_LT(cv::norm(c.D2, D2, cv::NORM_INF), 1e-15);
}

TEST(LoadRosCameraInfoPair, MalformedFilesNameTheFileAndKey) {
  const pointing::testing::ScratchDir dir_scratch("ros");
  const fs::path dir = dir_scratch.path();
  const cv::Matx33d K(500, 0, 320, 0, 500, 240, 0, 0, 1);
  const cv::Mat D = cv::Mat::zeros(1, 5, CV_64F);
  WriteCameraInfo(dir / "left.yaml", "left", 640, 480, K, D, cv::Matx33d::eye(),
                  cv::Matx34d(500, 0, 320, 0, 0, 500, 240, 0, 0, 0, 1, 0));
  std::ofstream(dir / "right.yaml") << "image_width: 640\nimage_height: 480\ncamera_matrix:\n"
                                       "  rows: 3\n  cols: 3\n  data: [1, 2, 3]\n";
  try {
    LoadRosCameraInfoPair(dir / "left.yaml", dir / "right.yaml");
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("right.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("camera_matrix"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "right2.yaml") << "image_height: 480\n";
  try {
    LoadRosCameraInfoPair(dir / "left.yaml", dir / "right2.yaml");
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("image_width"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadRosCameraInfoPair(dir / "left.yaml", dir / "none.yaml"), FileError);
}

}  // namespace
}  // namespace pointing::capture
