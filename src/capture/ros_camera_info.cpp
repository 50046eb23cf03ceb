// LoadRosCameraInfoPair: the camera_info YAML files of ROS camera_calibration / stereo drivers.
#include <cmath>
#include <filesystem>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "capture/calibration.h"
#include "common/check.h"

namespace pointing::capture {
namespace {

struct CameraInfo {
  int width = 0, height = 0;
  cv::Matx33d K, R;
  cv::Mat D;
  cv::Matx34d P;
};

std::vector<double> ReadMatrix(const YAML::Node& root, const std::string& file,
                               const std::string& key, int rows, int cols, bool any_cols = false) {
  const YAML::Node node = root[key];
  if (!node) throw FileError(file, "key '" + key + "'", "missing");
  const YAML::Node data = node["data"];
  if (!data || !data.IsSequence()) {
    throw FileError(file, "key '" + key + ".data'", "missing or not a list");
  }
  if (node["rows"] && node["cols"]) {
    const int r = node["rows"].as<int>(), c = node["cols"].as<int>();
    if (r != rows || (!any_cols && c != cols)) {
      throw FileError(file, "key '" + key + "'",
                      "expected " + std::to_string(rows) + "x" + std::to_string(cols) +
                          ", got rows " + std::to_string(r) + " cols " + std::to_string(c));
    }
    if (any_cols) cols = c;
  } else if (any_cols) {
    cols = static_cast<int>(data.size());
  }
  if (static_cast<int>(data.size()) != rows * cols) {
    throw FileError(
        file, "key '" + key + ".data'",
        "expected " + std::to_string(rows * cols) + " numbers, got " + std::to_string(data.size()));
  }
  std::vector<double> values;
  for (const auto& v : data) {
    double x = 0;
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) {
      throw FileError(file, "key '" + key + ".data'", "expected numbers");
    }
    if (!std::isfinite(x)) throw FileError(file, "key '" + key + ".data'", "non-finite value");
    values.push_back(x);
  }
  return values;
}

CameraInfo ReadCameraInfo(const std::filesystem::path& path) {
  const std::string file = path.string();
  if (!std::filesystem::exists(path)) throw FileError(file, "", "file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw FileError(file, "line " + std::to_string(e.mark.line + 1), "not YAML: " + e.msg);
  }
  if (!root.IsMap()) throw FileError(file, "", "expected a camera_info YAML map");
  CameraInfo info;
  for (const auto* key : {"image_width", "image_height"}) {
    if (!root[key]) throw FileError(file, std::string("key '") + key + "'", "missing");
    int v = 0;
    try {
      v = root[key].as<int>();
    } catch (const YAML::Exception&) {
      throw FileError(file, std::string("key '") + key + "'", "expected an integer");
    }
    if (v <= 0) throw FileError(file, std::string("key '") + key + "'", "must be positive");
    (std::string(key) == "image_width" ? info.width : info.height) = v;
  }
  const auto k = ReadMatrix(root, file, "camera_matrix", 3, 3);
  const auto r = ReadMatrix(root, file, "rectification_matrix", 3, 3);
  const auto p = ReadMatrix(root, file, "projection_matrix", 3, 4);
  const auto d = ReadMatrix(root, file, "distortion_coefficients", 1, 5, true);
  if (const YAML::Node model = root["distortion_model"]) {
    const std::string m = model.as<std::string>();
    if (m != "plumb_bob" && m != "rational_polynomial") {
      throw FileError(file, "key 'distortion_model'",
                      "expected plumb_bob or rational_polynomial, got '" + m + "'");
    }
  }
  const int n = static_cast<int>(d.size());
  if (!(n == 4 || n == 5 || n == 8 || n == 12 || n == 14)) {
    throw FileError(file, "key 'distortion_coefficients'",
                    "expected 4, 5, 8, 12 or 14 coefficients, got " + std::to_string(n));
  }
  info.K = cv::Matx33d(k.data());
  info.R = cv::Matx33d(r.data());
  info.P = cv::Matx34d(p.data());
  info.D = cv::Mat(d, true).reshape(1, 1);
  if (info.K(0, 0) <= 0 || info.K(1, 1) <= 0) {
    throw FileError(file, "key 'camera_matrix'", "focal lengths must be positive");
  }
  if (std::abs(cv::determinant(info.R) - 1.0) > 1e-3) {
    throw FileError(file, "key 'rectification_matrix'", "expected a rotation (det 1)");
  }
  return info;
}

}  // namespace

StereoCalibration LoadRosCameraInfoPair(const std::filesystem::path& left_yml,
                                        const std::filesystem::path& right_yml) {
  const CameraInfo left = ReadCameraInfo(left_yml);
  const CameraInfo right = ReadCameraInfo(right_yml);
  if (left.width != right.width || left.height != right.height) {
    throw FileError(right_yml.string(), "key 'image_width'",
                    "size differs from " + left_yml.string());
  }
  if (right.P(0, 0) <= 0 || right.P(0, 3) == 0) {
    throw FileError(right_yml.string(), "key 'projection_matrix'",
                    "expected P[0][3] = -fx * baseline != 0 (the right camera of a pair)");
  }
  // In the rectified frames the right camera sits at T_rect = (P[0][3]/fx', P[1][3]/fy', 0):
  // p_right_rect = p_left_rect + T_rect, p_rect = R_rect * p_camera. Hence (OpenCV convention)
  // p_right = R * p_left + T with R = R2^T R1 and T = R2^T T_rect.
  const cv::Vec3d t_rect(right.P(0, 3) / right.P(0, 0), right.P(1, 3) / right.P(1, 1),
                         right.P(2, 3));
  StereoCalibration c;
  c.image_width = left.width;
  c.image_height = left.height;
  c.K1 = left.K;
  c.D1 = left.D.clone();
  c.K2 = right.K;
  c.D2 = right.D.clone();
  c.R = right.R.t() * left.R;
  c.T = right.R.t() * t_rect;
  const bool no_distortion = cv::countNonZero(c.D1 != 0) == 0 && cv::countNonZero(c.D2 != 0) == 0;
  c.rectified = no_distortion && cv::norm(cv::Mat(left.R), cv::Mat(cv::Matx33d::eye())) < 1e-9 &&
                cv::norm(cv::Mat(right.R), cv::Mat(cv::Matx33d::eye())) < 1e-9;
  return c;
}

}  // namespace pointing::capture
