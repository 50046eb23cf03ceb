// calibration.yml: round trip through OpenCV FileStorage, and every malformed case names the key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/persistence.hpp>

#include "capture/calibration.h"
#include "common/check.h"
#include "support/scratch_dir.h"

namespace fs = std::filesystem;

namespace pointing::capture {
namespace {

StereoCalibration Example() {
  StereoCalibration c;
  c.image_width = 640;
  c.image_height = 480;
  c.K1 = cv::Matx33d(532.8, 0, 342.5, 0, 532.9, 233.9, 0, 0, 1);
  c.K2 = cv::Matx33d(537.4, 0, 327.7, 0, 536.7, 250.5, 0, 0, 1);
  c.D1 = (cv::Mat_<double>(1, 5) << -0.28, 0.09, 0.001, -0.0002, 0.0);
  c.D2 = (cv::Mat_<double>(1, 5) << -0.29, 0.11, -0.0005, 0.0003, 0.0);
  cv::Rodrigues(cv::Vec3d(0.01, -0.005, 0.002), c.R);
  c.T = cv::Vec3d(-0.0333, 0.0002, 0.0001);
  c.rectified = false;
  return c;
}

// Writes a calibration then replaces one key's text (keys are written one per line).
void WriteWithKey(const fs::path& path, const std::string& key, const std::string& replacement) {
  SaveCalibration(path, Example());
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  in.close();
  const auto begin = text.find(key + ":");
  ASSERT_NE(begin, std::string::npos);
  auto end = text.find('\n', begin);
  // opencv-matrix entries span several lines: cut up to the next top-level key.
  while (end != std::string::npos && end + 1 < text.size() && (text[end + 1] == ' ')) {
    end = text.find('\n', end + 1);
  }
  text.replace(begin, end - begin, replacement);
  std::ofstream(path) << text;
}

template <typename F>
void ExpectFileError(F&& f, const std::string& file, const std::string& key) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const FileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(key), std::string::npos) << what;
  }
}

// The error's key (FileError::where) is exactly `key`.
template <typename F>
void ExpectKeyError(F&& f, const std::string& file, const std::string& key) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const FileError& e) {
    EXPECT_NE(e.file().find(file), std::string::npos) << e.what();
    EXPECT_EQ(e.where(), key) << e.what();
  }
}

TEST(CalibrationFile, RoundTripsExactly) {
  const pointing::testing::ScratchDir dir;
  const fs::path f = dir / "round.yml";
  const StereoCalibration a = Example();
  SaveCalibration(f, a);
  const StereoCalibration b = LoadCalibration(f);
  EXPECT_EQ(b.image_width, 640);
  EXPECT_EQ(b.image_height, 480);
  EXPECT_LT(cv::norm(a.K1 - b.K1), 1e-12);
  EXPECT_LT(cv::norm(a.K2 - b.K2), 1e-12);
  EXPECT_LT(cv::norm(a.D1 - b.D1), 1e-12);
  EXPECT_LT(cv::norm(a.R - b.R), 1e-12);
  EXPECT_LT(cv::norm(a.T - b.T), 1e-12);
  EXPECT_FALSE(b.rectified);
  EXPECT_NEAR(b.baseline_m(), cv::norm(a.T), 1e-15);
}

TEST(CalibrationFile, IsReadableByPlainOpenCvFileStorage) {
  const pointing::testing::ScratchDir dir;
  const fs::path f = dir / "plain.yml";
  SaveCalibration(f, Example());
  cv::FileStorage fs(f.string(), cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat K1;
  fs["K1"] >> K1;
  EXPECT_EQ(K1.rows, 3);
  EXPECT_DOUBLE_EQ(K1.at<double>(0, 0), 532.8);
  EXPECT_EQ(static_cast<int>(fs["rectified"]), 0);
}

TEST(CalibrationFile, MissingKeyIsNamed) {
  const pointing::testing::ScratchDir dir;
  const fs::path f = dir / "missing.yml";
  WriteWithKey(f, "T", "");
  ExpectKeyError([&] { LoadCalibration(f); }, "missing.yml", "T");
  WriteWithKey(f, "rectified", "");
  ExpectKeyError([&] { LoadCalibration(f); }, "missing.yml", "rectified");
}

TEST(CalibrationFile, WrongMatrixSizeIsNamed) {
  const pointing::testing::ScratchDir dir;
  const fs::path f = dir / "size.yml";
  WriteWithKey(
      f, "K2",
      "K2: !!opencv-matrix\n   rows: 2\n   cols: 2\n   dt: d\n   data: [ 1., 0., 0., 1. ]");
  ExpectKeyError([&] { LoadCalibration(f); }, "size.yml", "K2");
}

TEST(CalibrationFile, NonFiniteValuesAreNamed) {
  const pointing::testing::ScratchDir dir;
  const fs::path f = dir / "nan.yml";
  WriteWithKey(
      f, "D1",
      "D1: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ .nan, 0., 0., 0., 0. ]");
  ExpectKeyError([&] { LoadCalibration(f); }, "nan.yml", "D1.data[0]");
  WriteWithKey(
      f, "D1",
      "D1: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ 0., x, 0., 0., 0. ]");
  ExpectKeyError([&] { LoadCalibration(f); }, "nan.yml", "D1.data[1]");
}

TEST(CalibrationFile, RectifiedRequiresNoDistortion) {
  const pointing::testing::ScratchDir dir;
  const fs::path f = dir / "rect.yml";
  WriteWithKey(f, "rectified", "rectified: 1");
  ExpectKeyError([&] { LoadCalibration(f); }, "rect.yml", "rectified");
}

TEST(CalibrationFile, NotARotationIsNamed) {
  const pointing::testing::ScratchDir dir;
  const fs::path f = dir / "rot.yml";
  WriteWithKey(f, "R",
               "R: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 2., 0., 0., 0., "
               "1., 0., 0., 0., 1. ]");
  ExpectKeyError([&] { LoadCalibration(f); }, "rot.yml", "R");
}

TEST(CalibrationFile, MissingOrGarbageFileIsNamed) {
  const pointing::testing::ScratchDir dir;
  ExpectFileError([&] { LoadCalibration(dir / "does_not_exist.yml"); }, "does_not_exist.yml",
                  "not found");
  const fs::path f = dir / "garbage.yml";
  std::ofstream(f) << "%YAML:1.0\n[[[ not yaml";
  ExpectFileError([&] { LoadCalibration(f); }, "garbage.yml", "");
}

// Found by fuzz/calibration_fuzzer.cpp: a document whose root is not a mapping made OpenCV assert.
TEST(CalibrationFile, RootThatIsNotAMappingIsAFileError) {
  const pointing::testing::ScratchDir dir;
  const fs::path f = dir / "notmap.yml";
  std::ofstream(f) << "%YAML:1.0\n--%YAM-L:1.";
  ExpectFileError([&] { LoadCalibration(f); }, "notmap.yml", "");
  std::ofstream(f) << "%YAML:1.0\n---\n- 1\n- 2\n";
  ExpectFileError([&] { LoadCalibration(f); }, "notmap.yml", "");
}

// Found by fuzzing: an empty key inside a matrix made OpenCV's parser throw std::length_error.
TEST(CalibrationFile, EmptyKeyIsAFileError) {
  const pointing::testing::ScratchDir dir;
  const fs::path f = dir / "emptykey.yml";
  std::ofstream(f)
      << "%YAML:1.0\n---\nimage_width: 640\nK1: !!opencv-matrix\n   rows: 3\n   cols: 3\n"
         "   dt: d\n   : d\n   data: [ 1., 0., 0. ]\n";
  ExpectFileError([&] { LoadCalibration(f); }, "emptykey.yml", "");
}

// Found by fuzzing: rows: 3000000 made OpenCV try to allocate 48 GB.
TEST(CalibrationFile, AbsurdMatrixSizeIsRejectedBeforeAllocation) {
  const pointing::testing::ScratchDir dir;
  const fs::path f = dir / "huge.yml";
  WriteWithKey(f, "K1",
               "K1: !!opencv-matrix\n   rows: 3000000000\n   cols: 3\n   dt: d\n   data: [ 1. ]");
  ExpectKeyError([&] { LoadCalibration(f); }, "huge.yml", "K1.rows");  // beyond an int
  WriteWithKey(f, "K1",
               "K1: !!opencv-matrix\n   rows: 3000\n   cols: 3\n   dt: d\n   data: [ 1. ]");
  ExpectKeyError([&] { LoadCalibration(f); }, "huge.yml", "K1");  // beyond 16
  WriteWithKey(f, "K1", "K1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 1. ]");
  ExpectKeyError([&] { LoadCalibration(f); }, "huge.yml", "K1.data");
}

// Found by fuzzing: a NUL byte made OpenCV's YAML parser loop forever.
TEST(CalibrationFile, NulByteIsAFileErrorNotAHang) {
  const pointing::testing::ScratchDir dir;
  const fs::path f = dir / "nul.yml";
  const std::string text(
      "%YAML:1.0\n --\xff-\xd1hYAML:1.0\n- --\xff\xd1h ---\xff:-0:1\xff)\0\0\0\0\n-\n", 49);
  std::ofstream(f, std::ios::binary) << text;
  ExpectFileError([&] { LoadCalibration(f); }, "nul.yml", "NUL");
}

TEST(CalibrationFile, StructureThatHangsOpenCvIsAFileErrorNotAHang) {
  const pointing::testing::ScratchDir dir;
  // Found by fuzz_calibration (fuzz/corpus/calibration/hang-b20409ac.yml, minimised): OpenCV
  // 4.6's YAML parser never returns on it.
  const fs::path f = dir / "hang.yml";
  std::ofstream(f, std::ios::binary) << "%YAML:1.\n---L:0\n- -- \n";
  ExpectFileError([&] { LoadCalibration(f); }, "hang.yml", "YAML");
  // A second one (CI's fuzz run), a valid YAML map for yaml-cpp: OpenCV no longer reads the file.
  std::ofstream(f, std::ios::binary | std::ios::trunc)
      << "%YAML:1.0\n NL: ---\xff:\xff-\xff\n0\xff.-\xff\n-";
  EXPECT_THROW(LoadCalibration(f), FileError);
}

}  // namespace
}  // namespace pointing::capture
