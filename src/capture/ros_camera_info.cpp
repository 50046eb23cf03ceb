// LoadRosCameraInfoPair: the camera_info YAML files of ROS camera_calibration / stereo drivers.
#include <cmath>
#include <filesystem>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "capture/calibration.h"
#include "common/check.h"
#include "common/yaml_reader.h"

namespace pointing::capture {
namespace {

struct CameraInfo {
  int width = 0, height = 0;
  cv::Matx33d K, R;
  cv::Mat D;
  cv::Matx34d P;
};

// Every read goes through YamlReader, so that a node of the wrong kind is a FileError naming the
// key, never a yaml-cpp exception (BadSubscript, TypedBadConversion, InvalidNode).
std::vector<double> ReadMatrix(const YamlReader& r, const YAML::Node& root, const std::string& key,
                               int rows, int cols, bool any_cols = false) {
  const YAML::Node node = root[key];
  if (!node) r.Fail(key, "missing");
  if (!node.IsMap())
    r.Fail(key, "expected a mapping of rows, cols and data, got " + YamlReader::Describe(node));
  const YAML::Node data = node["data"];
  if (!data || !data.IsSequence()) r.Fail(key + ".data", "missing or not a list");
  if (node["rows"] && node["cols"]) {
    int r_rows = 0, r_cols = 0;
    r.Read(node["rows"], key + ".rows", &r_rows);
    r.Read(node["cols"], key + ".cols", &r_cols);
    if (r_rows != rows || (!any_cols && r_cols != cols)) {
      r.Fail(key, "expected " + std::to_string(rows) + "x" + std::to_string(cols) + ", got rows " +
                      std::to_string(r_rows) + " cols " + std::to_string(r_cols));
    }
    if (any_cols) cols = r_cols;
  } else if (any_cols) {
    cols = static_cast<int>(data.size());
  }
  if (static_cast<long long>(data.size()) != static_cast<long long>(rows) * cols) {
    r.Fail(key + ".data", "expected " + std::to_string(static_cast<long long>(rows) * cols) +
                              " numbers, got " + std::to_string(data.size()));
  }
  std::vector<double> values(data.size());
  r.Finite(data, key + ".data", values);
  return values;
}

CameraInfo ReadCameraInfo(const std::filesystem::path& path) {
  const YamlFile yaml = LoadYamlFile(path);
  const YamlReader reader(yaml.file);
  const YAML::Node& root = yaml.root;
  if (!root.IsMap())
    reader.Fail("(root)", "expected a camera_info YAML map, got " + YamlReader::Describe(root));
  CameraInfo info;
  for (const char* key : {"image_width", "image_height"}) {
    if (!root[key]) reader.Fail(key, "missing");
    int v = 0;
    reader.Read(root[key], key, &v);
    if (v <= 0) reader.Fail(key, "must be positive");
    (std::string(key) == "image_width" ? info.width : info.height) = v;
  }
  const auto k = ReadMatrix(reader, root, "camera_matrix", 3, 3);
  const auto r = ReadMatrix(reader, root, "rectification_matrix", 3, 3);
  const auto p = ReadMatrix(reader, root, "projection_matrix", 3, 4);
  const auto d = ReadMatrix(reader, root, "distortion_coefficients", 1, 5, true);
  if (const YAML::Node model = root["distortion_model"]) {
    std::string m;
    reader.Read(model, "distortion_model", &m);
    if (m != "plumb_bob" && m != "rational_polynomial")
      reader.Fail("distortion_model", "expected plumb_bob or rational_polynomial, got '" + m + "'");
  }
  const int n = static_cast<int>(d.size());
  if (!(n == 4 || n == 5 || n == 8 || n == 12 || n == 14)) {
    reader.Fail("distortion_coefficients",
                "expected 4, 5, 8, 12 or 14 coefficients, got " + std::to_string(n));
  }
  info.K = cv::Matx33d(k.data());
  info.R = cv::Matx33d(r.data());
  info.P = cv::Matx34d(p.data());
  info.D = cv::Mat(d, true).reshape(1, 1);
  if (info.K(0, 0) <= 0 || info.K(1, 1) <= 0) {
    reader.Fail("camera_matrix", "focal lengths must be positive");
  }
  if (std::abs(cv::determinant(info.R) - 1.0) > 1e-3) {
    reader.Fail("rectification_matrix", "expected a rotation (det 1)");
  }
  return info;
}

}  // namespace

StereoCalibration LoadRosCameraInfoPair(const std::filesystem::path& left_yml,
                                        const std::filesystem::path& right_yml) {
  const CameraInfo left = ReadCameraInfo(left_yml);
  const CameraInfo right = ReadCameraInfo(right_yml);
  if (left.width != right.width || left.height != right.height) {
    throw FileError(right_yml.string(), "image_width", "size differs from " + left_yml.string());
  }
  if (right.P(0, 0) <= 0 || right.P(0, 3) == 0) {
    throw FileError(right_yml.string(), "projection_matrix",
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
