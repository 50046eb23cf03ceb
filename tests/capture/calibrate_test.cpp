// Stereo calibration acceptance on OpenCV's 13 real chessboard pairs (data/stereo-chessboard),
// and rectification properties.
#include "capture/stereo_calibrate.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>

#include "capture/depth.h"
#include "common/check.h"
#include "support/scratch_dir.h"
#include "test_util.h"

namespace pointing::capture {
namespace {

namespace fs = std::filesystem;
using testing::DataDir;

const StereoCalibrateSummary& ChessboardSummary() {
  static const StereoCalibrateSummary summary = [] {
    StereoCalibrateOptions options;
    options.board.inner_corners = {9, 6};
    options.board.square_m = 0.025;
    return CalibrateStereo(FindImagePairs(DataDir() / "stereo-chessboard"), options);
  }();
  return summary;
}

TEST(FindImagePairs, PairsByNameAndByImageList) {
  const auto by_name = FindImagePairs(DataDir() / "stereo-chessboard");
  const auto by_list = FindImagePairs(DataDir() / "stereo-chessboard" / "stereo_calib.xml");
  ASSERT_EQ(by_name.size(), 13u);
  ASSERT_EQ(by_list.size(), 13u);
  for (std::size_t i = 0; i < 13; ++i) {
    EXPECT_EQ(fs::canonical(by_name[i].left), fs::canonical(by_list[i].left));
    EXPECT_EQ(fs::canonical(by_name[i].right), fs::canonical(by_list[i].right));
  }
  EXPECT_EQ(by_name[0].name, "01");
}

TEST(FindImagePairs, AnImageWithoutPartnerNamesIt) {
  const pointing::testing::ScratchDir dir_scratch("pairs");
  const fs::path dir = dir_scratch.path();
  fs::copy_file(DataDir() / "stereo-chessboard/left01.jpg", dir / "left01.jpg");
  try {
    FindImagePairs(dir);
    FAIL() << "expected a FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("left01.jpg"), std::string::npos) << e.what();
  }
}

TEST(CalibrateStereo, ChessboardPairsMeetTheAcceptanceFigures) {
  const auto& s = ChessboardSummary();
  // Issue 2: an independent OpenCV run on the same 13 pairs gives 0.63 px; we must be <= 0.70.
  EXPECT_LE(s.rms_px, 0.70);
  EXPECT_EQ(s.pairs_used, 13);
  EXPECT_EQ(s.pairs_total, 13);
  // Baseline along x: the right camera is to the right (T.x < 0 in OpenCV's convention).
  const cv::Vec3d T = s.calibration.T;
  EXPECT_LT(T[0], 0);
  EXPECT_GT(std::abs(T[0]) / cv::norm(T), 0.99);
  EXPECT_GT(s.baseline_m, 0);
  // After rectification the matched corners lie on one row.
  EXPECT_LE(s.rectified_row_error_mean_px, 0.5);
  RecordProperty("rms_px", std::to_string(s.rms_px));
  RecordProperty("baseline_m", std::to_string(s.baseline_m));
  RecordProperty("rectified_row_error_mean_px", std::to_string(s.rectified_row_error_mean_px));
  std::printf("chessboard: %s\n", s.BriefReport().c_str());
  for (const auto& v : s.views) {
    EXPECT_TRUE(v.used) << v.name;
    EXPECT_GT(v.error_left_px, 0) << v.name;
  }
}

TEST(CalibrateStereo, TooFewBoardsIsAnErrorNamingTheCount) {
  auto pairs = FindImagePairs(DataDir() / "stereo-chessboard");
  pairs.resize(2);
  EXPECT_THROW(CalibrateStereo(pairs), std::runtime_error);
  StereoCalibrateOptions wrong;
  wrong.board.inner_corners = {7, 7};  // not this board
  pairs = FindImagePairs(DataDir() / "stereo-chessboard");
  pairs.resize(4);
  try {
    CalibrateStereo(pairs, wrong);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("0 of 4"), std::string::npos) << e.what();
  }
}

TEST(Rectification, ProjectionsOfAPointShareARowAndTriangulateBack) {
  // Property over random 3D points seen by the calibrated pair: raw projections, rectified by
  // the maps' own undistortPoints, lie on one row and triangulate to R1 * p_left.
  const StereoCalibration& c = ChessboardSummary().calibration;
  const Rectification r = ComputeRectification(c);
  EXPECT_FALSE(r.identity);
  EXPECT_NEAR(r.baseline_m, c.baseline_m(), 1e-3 * c.baseline_m());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-0.15, 0.15), z(0.3, 2.0);
  for (int i = 0; i < 500; ++i) {
    const cv::Point3d p_left(xy(rng), xy(rng), z(rng));
    std::vector<cv::Point2d> l, rr;
    cv::projectPoints(std::vector<cv::Point3d>{p_left}, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0),
                      cv::Mat(c.K1), c.D1, l);
    cv::Vec3d rvec;
    cv::Rodrigues(cv::Mat(c.R), rvec);
    cv::projectPoints(std::vector<cv::Point3d>{p_left}, rvec, c.T, cv::Mat(c.K2), c.D2, rr);
    if (l[0].x < 0 || l[0].y < 0 || l[0].x > 640 || l[0].y > 480) continue;
    std::vector<cv::Point2d> lr, rrr;
    cv::undistortPoints(l, lr, cv::Mat(c.K1), c.D1, cv::Mat(r.R1), cv::Mat(r.P1));
    cv::undistortPoints(rr, rrr, cv::Mat(c.K2), c.D2, cv::Mat(r.R2), cv::Mat(r.P2));
    EXPECT_NEAR(lr[0].y, rrr[0].y, 0.05) << "point " << i;
    const auto p_rect = Triangulate(r, lr[0].x, lr[0].y, lr[0].x - rrr[0].x);
    ASSERT_TRUE(p_rect.has_value());
    const cv::Vec3d expected = r.R1 * cv::Vec3d(p_left);
    EXPECT_NEAR(p_rect->x(), expected[0], 2e-3 * expected[2]);
    EXPECT_NEAR(p_rect->y(), expected[1], 2e-3 * expected[2]);
    EXPECT_NEAR(p_rect->z(), expected[2], 2e-3 * expected[2]);
  }
}

TEST(Rectification, RectifiedCalibrationIsTheIdentity) {
  StereoCalibration c;
  c.image_width = 320;
  c.image_height = 240;
  c.K1 = c.K2 = cv::Matx33d(300, 0, 160, 0, 300, 120, 0, 0, 1);
  c.T = cv::Vec3d(-0.12, 0, 0);
  c.rectified = true;
  const Rectification r = ComputeRectification(c);
  EXPECT_TRUE(r.identity);
  EXPECT_DOUBLE_EQ(r.focal_px, 300);
  EXPECT_DOUBLE_EQ(r.baseline_m, 0.12);
  cv::Mat left(240, 320, CV_8UC1, cv::Scalar(7)), right(240, 320, CV_8UC1, cv::Scalar(9)), a, b;
  Rectify(r, left, right, &a, &b);
  EXPECT_EQ(cv::norm(a, left, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(b, right, cv::NORM_INF), 0);
  // Q agrees with Triangulate (OpenCV's reprojectImageTo3D convention).
  const auto p = Triangulate(r, 200, 100, 30);
  ASSERT_TRUE(p.has_value());
  const cv::Vec4d h = r.Q * cv::Vec4d(200, 100, 30, 1);
  EXPECT_NEAR(p->x(), h[0] / h[3], 1e-12);
  EXPECT_NEAR(p->y(), h[1] / h[3], 1e-12);
  EXPECT_NEAR(p->z(), h[2] / h[3], 1e-12);
  EXPECT_NEAR(p->z(), 300 * 0.12 / 30, 1e-12);
}

TEST(PointingCalibrate, JsonReportOnTheChessboardPairs) {
  const pointing::testing::ScratchDir dir_scratch("cli");
  const fs::path dir = dir_scratch.path();
  const auto r = testing::RunCommand(std::string(POINTING_CALIBRATE_EXE) + " --pairs " +
                                         (DataDir() / "stereo-chessboard").string() +
                                         " --board 9x6 --square 0.025 --json --out " +
                                         (dir / "calibration.yml").string(),
                                     dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_LE(j["rms_px"].get<double>(), 0.70);
  EXPECT_EQ(j["pairs_used"], 13);
  EXPECT_GT(j["baseline_m"].get<double>(), 0);
  EXPECT_EQ(j["views"].size(), 13u);
  const StereoCalibration c = LoadCalibration(dir / "calibration.yml");
  EXPECT_NEAR(c.baseline_m(), j["baseline_m"].get<double>(), 1e-9);
  EXPECT_EQ(c.image_width, 640);

  const auto bad = testing::RunCommand(std::string(POINTING_CALIBRATE_EXE) + " --pairs " +
                                           (DataDir() / "stereo-chessboard").string() +
                                           " --board 9by6 --out " + (dir / "x.yml").string(),
                                       dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--board"), std::string::npos) << bad.err;

  // An --out that cannot be written fails before the pairs are read (here: none exist).
  std::ofstream(dir / "a_file") << "x";
  const auto unwritable = testing::RunCommand(std::string(POINTING_CALIBRATE_EXE) + " --pairs " +
                                                  (dir / "no_pairs").string() + " --out " +
                                                  (dir / "a_file" / "c.yml").string(),
                                              dir);
  EXPECT_EQ(unwritable.exit_code, 2);
  EXPECT_NE(unwritable.err.find("a_file/c.yml: cannot write: Not a directory"), std::string::npos)
      << unwritable.err;
}

}  // namespace
}  // namespace pointing::capture
