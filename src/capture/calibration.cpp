#include "capture/calibration.h"

#include <yaml-cpp/yaml.h>
#include <cmath>
#include <filesystem>
#include <opencv2/core/persistence.hpp>
#include <span>
#include <stdexcept>
#include <string>

#include "common/atomic_file.h"
#include "common/check.h"
#include "common/yaml_reader.h"

namespace pointing::capture {

namespace {

// Reads with yaml-cpp, not OpenCV's FileStorage: OpenCV 4.6's YAML parser hangs on a NUL byte and
// on several malformed structures (found by fuzzing; e.g. "%YAML:1.\n---L:0\n- -- \n"). The files
// are still written by OpenCV (SaveCalibration); its "%YAML:1.0" header line is not YAML 1.2 and
// is skipped, its !!opencv-matrix maps are read as plain maps.
YAML::Node OpenForRead(const std::filesystem::path& yml) {
  std::string text = ReadTextFile(yml);
  if (text.find('\0') != std::string::npos) {
    throw FileError(yml.string(), "", "binary data (a NUL byte) in a YAML file");
  }
  int header_lines = 0;
  if (text.rfind("%YAML", 0) == 0) {
    const std::size_t nl = text.find('\n');
    text = nl == std::string::npos ? std::string() : text.substr(nl + 1);
    header_lines = 1;
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw FileError(yml.string(),
                    "line " + std::to_string(e.mark.line + 1 + header_lines) + ", column " +
                        std::to_string(e.mark.column + 1),
                    "invalid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw FileError(yml.string(), "", "expected a YAML map of calibration keys");
  return root;
}

YAML::Node Key(const YamlReader& r, const YAML::Node& root, const std::string& key) {
  const YAML::Node node = root[key];
  if (!node || node.IsNull()) r.Fail(key, "missing");
  return node;
}

// An opencv-matrix map (rows, cols, dt, data) through YamlReader, so every bad node names its key
// ("K1.rows", "D1.data[0]") like the other YAML files.
cv::Mat ReadMat(const YamlReader& r, const YAML::Node& root, const std::string& key) {
  const YAML::Node node = Key(r, root, key);
  if (!node.IsMap()) r.Fail(key, "expected an opencv-matrix, got " + YamlReader::Describe(node));
  int rows = 0, cols = 0;
  r.Read(node["rows"], key + ".rows", &rows);
  r.Read(node["cols"], key + ".cols", &cols);
  // Checked before the allocation: rows: 3000000 made OpenCV try to allocate 48 GB (fuzzing).
  if (rows < 1 || rows > 16 || cols < 1 || cols > 16)
    r.Fail(key, "expected an opencv-matrix with 1..16 rows and cols");
  const YAML::Node data = node["data"];
  const std::size_t n = static_cast<std::size_t>(rows * cols);
  if (!data.IsDefined() || !data.IsSequence() || data.size() != n) {
    r.Fail(key + ".data",
           "expected rows x cols = " + std::to_string(n) + " numbers, got " +
               (data.IsDefined() && data.IsSequence() ? std::to_string(data.size()) + " numbers"
                                                      : YamlReader::Describe(data)));
  }
  cv::Mat m(rows, cols, CV_64F);  // continuous, row-major: the order of `data`
  r.Finite(data, key + ".data", std::span<double>(m.ptr<double>(), n));
  return m;
}

cv::Matx33d ReadMatx33(const YamlReader& r, const YAML::Node& fs, const std::string& key) {
  const cv::Mat m = ReadMat(r, fs, key);
  if (m.rows != 3 || m.cols != 3) {
    r.Fail(key,
           "expected a 3x3 matrix, got " + std::to_string(m.rows) + "x" + std::to_string(m.cols));
  }
  return cv::Matx33d(m);
}

cv::Mat ReadDistortion(const YamlReader& r, const YAML::Node& fs, const std::string& key) {
  cv::Mat m = ReadMat(r, fs, key);
  const int n = static_cast<int>(m.total());
  if ((m.rows != 1 && m.cols != 1) || !(n == 4 || n == 5 || n == 8 || n == 12 || n == 14)) {
    r.Fail(key, "expected 4, 5, 8, 12 or 14 distortion coefficients");
  }
  return m.reshape(1, 1).clone();
}

int ReadPositiveInt(const YamlReader& r, const YAML::Node& fs, const std::string& key) {
  int v = 0;
  r.Read(Key(r, fs, key), key, &v);
  if (v <= 0 || v > 100000) r.Fail(key, "expected a positive image size");
  return v;
}

void CheckIntrinsics(const YamlReader& r, const cv::Matx33d& K, const std::string& key) {
  if (!(K(0, 0) > 0 && K(1, 1) > 0) || K(2, 2) != 1.0 || K(1, 0) != 0 || K(2, 0) != 0 ||
      K(2, 1) != 0) {
    r.Fail(key, "expected a camera matrix [fx 0 cx; 0 fy cy; 0 0 1] with fx, fy > 0");
  }
}

StereoCalibration LoadCalibrationUnchecked(const std::filesystem::path& yml) {
  const YAML::Node fs = OpenForRead(yml);
  const YamlReader r(yml.string());
  StereoCalibration c;
  c.image_width = ReadPositiveInt(r, fs, "image_width");
  c.image_height = ReadPositiveInt(r, fs, "image_height");
  c.K1 = ReadMatx33(r, fs, "K1");
  CheckIntrinsics(r, c.K1, "K1");
  c.D1 = ReadDistortion(r, fs, "D1");
  c.K2 = ReadMatx33(r, fs, "K2");
  CheckIntrinsics(r, c.K2, "K2");
  c.D2 = ReadDistortion(r, fs, "D2");
  c.R = ReadMatx33(r, fs, "R");
  const cv::Matx33d RtR = c.R.t() * c.R;
  if (cv::norm(RtR - cv::Matx33d::eye()) > 1e-4 || cv::determinant(c.R) < 0) {
    r.Fail("R", "expected a rotation matrix (orthonormal, det +1)");
  }
  const cv::Mat T = ReadMat(r, fs, "T");
  if (T.total() != 3) r.Fail("T", "expected a 3-vector (3x1)");
  c.T = cv::Vec3d(T.at<double>(0), T.at<double>(1), T.at<double>(2));
  if (!(cv::norm(c.T) > 0)) r.Fail("T", "expected a non-zero baseline");
  const YAML::Node rect = fs["rectified"];
  if (!rect || rect.IsNull()) r.Fail("rectified", "missing (expected 0 or 1)");
  const int rect_value = r.Scalar<int>(rect, "rectified", "0 or 1");
  if (rect_value != 0 && rect_value != 1) r.Fail("rectified", "expected 0 or 1");
  c.rectified = rect_value == 1;
  if (c.rectified && (cv::countNonZero(c.D1) || cv::countNonZero(c.D2) ||
                      cv::norm(c.R - cv::Matx33d::eye()) > 1e-9)) {
    r.Fail("rectified", "rectified: 1 requires D1 = D2 = 0 and R = I");
  }
  return c;
}
}  // namespace

StereoCalibration LoadCalibration(const std::filesystem::path& yml) {
  try {
    return LoadCalibrationUnchecked(yml);
  } catch (const cv::Exception& e) {
    // OpenCV asserts on some malformed structures (a key that is not a map, ...).
    throw FileError(yml.string(), "", "malformed OpenCV FileStorage YAML: " + e.err);
  }
}

void SaveCalibration(const std::filesystem::path& yml, const StereoCalibration& c) {
  POINTING_CHECK(c.image_width > 0 && c.image_height > 0, "calibration without an image size");
  // FileStorage cannot write to a stream of ours; write a sibling temporary, then rename.
  const std::filesystem::path tmp = yml.string() + ".tmp.yml";
  {
    cv::FileStorage fs(tmp.string(), cv::FileStorage::WRITE | cv::FileStorage::FORMAT_YAML);
    if (!fs.isOpened()) throw FileError(yml.string(), "", "cannot write");
    fs << "image_width" << c.image_width << "image_height" << c.image_height;
    fs << "K1" << cv::Mat(c.K1) << "D1" << c.D1 << "K2" << cv::Mat(c.K2) << "D2" << c.D2;
    fs << "R" << cv::Mat(c.R) << "T" << cv::Mat(c.T) << "rectified" << (c.rectified ? 1 : 0);
    fs.release();
  }
  std::error_code ec;
  std::filesystem::rename(tmp, yml, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw FileError(yml.string(), "", "cannot rename temporary file into place");
  }
}

}  // namespace pointing::capture
