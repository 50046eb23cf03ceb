#include "capture/stereo_calibrate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include <spdlog/spdlog.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/check.h"

namespace pointing::capture {
namespace {

namespace fs = std::filesystem;

bool IsImage(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png";
}

std::vector<ImagePair> PairsFromList(const fs::path& list) {
  cv::FileStorage storage;
  try {
    storage.open(list.string(), cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw FileError(list.string(), "", "cannot parse as an OpenCV image list: " + e.msg);
  }
  if (!storage.isOpened()) throw FileError(list.string(), "", "cannot open as OpenCV FileStorage");
  cv::FileNode node = storage["imagelist"];
  if (node.empty()) node = storage.getFirstTopLevelNode();
  if (node.type() != cv::FileNode::SEQ) {
    throw FileError(list.string(), "imagelist", "expected a sequence of image names");
  }
  std::vector<std::string> names;
  for (const auto& item : node) names.push_back(static_cast<std::string>(item));
  if (names.size() % 2 != 0) {
    throw FileError(list.string(), "imagelist",
                    "expected left, right, left, right, ... (an even count), got " +
                        std::to_string(names.size()));
  }
  std::vector<ImagePair> pairs;
  for (std::size_t i = 0; i < names.size(); i += 2) {
    ImagePair p;
    p.left = fs::path(names[i]).is_absolute() ? fs::path(names[i]) : list.parent_path() / names[i];
    p.right = fs::path(names[i + 1]).is_absolute() ? fs::path(names[i + 1])
                                                   : list.parent_path() / names[i + 1];
    p.name = fs::path(names[i]).stem().string();
    pairs.push_back(p);
  }
  return pairs;
}

}  // namespace

std::vector<ImagePair> FindImagePairs(const fs::path& where) {
  if (!fs::exists(where)) throw FileError(where.string(), "", "no such file or folder");
  if (fs::is_regular_file(where)) return PairsFromList(where);
  std::map<std::string, fs::path> lefts, rights;
  for (const auto& entry : fs::directory_iterator(where)) {
    if (!entry.is_regular_file() || !IsImage(entry.path())) continue;
    const std::string stem = entry.path().stem().string();
    if (stem.rfind("left", 0) == 0) lefts[stem.substr(4)] = entry.path();
    if (stem.rfind("right", 0) == 0) rights[stem.substr(5)] = entry.path();
  }
  std::vector<ImagePair> pairs;
  for (const auto& [key, left] : lefts) {
    const auto it = rights.find(key);
    if (it == rights.end()) {
      throw FileError(left.string(), "", "no right" + key + ".* to pair it with");
    }
    pairs.push_back({key, left, it->second});
  }
  for (const auto& [key, right] : rights) {
    if (!lefts.count(key))
      throw FileError(right.string(), "", "no left" + key + ".* to pair it with");
  }
  if (pairs.empty()) {
    throw FileError(where.string(), "", "no left*/right* .jpg or .png pairs in this folder");
  }
  return pairs;
}

std::optional<std::vector<cv::Point2f>> FindChessboard(const cv::Mat& image,
                                                       const ChessboardOptions& options) {
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  } else {
    grey = image;
  }
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCorners(grey, options.inner_corners, corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    return std::nullopt;
  }
  const int w = options.subpix_half_window;
  cv::cornerSubPix(grey, corners, cv::Size(w, w), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01));
  return corners;
}

StereoCalibrateSummary CalibrateStereo(const std::vector<ImagePair>& pairs,
                                       const StereoCalibrateOptions& options) {
  POINTING_CHECK(options.board.inner_corners.width > 1 && options.board.inner_corners.height > 1,
                 "board needs at least 2x2 inner corners");
  POINTING_CHECK(options.board.square_m > 0, "square size must be positive");
  StereoCalibrateSummary s;
  s.pairs_total = static_cast<int>(pairs.size());
  std::vector<cv::Point3f> board;
  for (int y = 0; y < options.board.inner_corners.height; ++y) {
    for (int x = 0; x < options.board.inner_corners.width; ++x) {
      board.emplace_back(static_cast<float>(x * options.board.square_m),
                         static_cast<float>(y * options.board.square_m), 0.0f);
    }
  }
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> left_points, right_points;
  std::vector<std::size_t> used_index;
  cv::Size size;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    ViewReport view;
    view.name = pairs[i].name;
    const cv::Mat left = cv::imread(pairs[i].left.string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat right = cv::imread(pairs[i].right.string(), cv::IMREAD_GRAYSCALE);
    if (left.empty()) throw FileError(pairs[i].left.string(), "", "cannot read image");
    if (right.empty()) throw FileError(pairs[i].right.string(), "", "cannot read image");
    if (left.size() != right.size() || (size.area() > 0 && left.size() != size)) {
      throw FileError(pairs[i].right.string(), "",
                      "image size differs from the other images of the calibration set");
    }
    size = left.size();
    const auto cl = FindChessboard(left, options.board);
    const auto cr = cl ? FindChessboard(right, options.board) : std::nullopt;
    if (cl && cr) {
      view.used = true;
      object.push_back(board);
      left_points.push_back(*cl);
      right_points.push_back(*cr);
      used_index.push_back(s.views.size());
    } else {
      spdlog::warn("calibrate: board not found in {} of pair {}", cl ? "right" : "left",
                   pairs[i].name);
    }
    s.views.push_back(view);
  }
  s.pairs_used = static_cast<int>(object.size());
  if (s.pairs_used < 3) {
    throw std::runtime_error("calibrate: the " + std::to_string(options.board.inner_corners.width) +
                             "x" + std::to_string(options.board.inner_corners.height) +
                             " board was found in only " + std::to_string(s.pairs_used) + " of " +
                             std::to_string(s.pairs_total) + " pairs (need 3)");
  }
  // Each camera alone first: a good start for the joint optimisation.
  cv::Mat K1, D1, K2, D2, rv, tv;
  s.rms_left_px = cv::calibrateCamera(object, left_points, size, K1, D1, rv, tv);
  s.rms_right_px = cv::calibrateCamera(object, right_points, size, K2, D2, rv, tv);
  cv::Mat R, T, E, F, per_view;
  const int flags =
      (options.refine_intrinsics ? cv::CALIB_USE_INTRINSIC_GUESS : cv::CALIB_FIX_INTRINSIC) |
      options.extra_flags;
  s.rms_px = cv::stereoCalibrate(
      object, left_points, right_points, K1, D1, K2, D2, size, R, T, E, F, per_view, flags,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
  for (int i = 0; i < per_view.rows; ++i) {
    ViewReport& view = s.views[used_index[i]];
    view.error_left_px = per_view.at<double>(i, 0);
    view.error_right_px = per_view.at<double>(i, 1);
  }
  StereoCalibration& c = s.calibration;
  c.image_width = size.width;
  c.image_height = size.height;
  c.K1 = cv::Matx33d(K1);
  c.K2 = cv::Matx33d(K2);
  D1.reshape(1, 1).convertTo(c.D1, CV_64F);
  D2.reshape(1, 1).convertTo(c.D2, CV_64F);
  c.R = cv::Matx33d(R);
  c.T = cv::Vec3d(T.reshape(1, 3));
  c.rectified = false;
  s.baseline_m = c.baseline_m();

  // Rectified row error of the matched corners.
  const Rectification rect = ComputeRectification(c);
  double sum = 0, worst = 0;
  std::size_t n = 0;
  for (std::size_t v = 0; v < left_points.size(); ++v) {
    std::vector<cv::Point2f> l, r;
    cv::undistortPoints(left_points[v], l, cv::Mat(c.K1), c.D1, cv::Mat(rect.R1), cv::Mat(rect.P1));
    cv::undistortPoints(right_points[v], r, cv::Mat(c.K2), c.D2, cv::Mat(rect.R2),
                        cv::Mat(rect.P2));
    for (std::size_t k = 0; k < l.size(); ++k) {
      const double dy = std::abs(l[k].y - r[k].y);
      sum += dy;
      worst = std::max(worst, dy);
      ++n;
    }
  }
  s.rectified_row_error_mean_px = sum / n;
  s.rectified_row_error_max_px = worst;
  return s;
}

std::string StereoCalibrateSummary::BriefReport() const {
  char line[256];
  std::snprintf(line, sizeof(line),
                "rms=%.4fpx (left alone %.4f, right alone %.4f) pairs=%d/%d baseline=%.5fm "
                "rectified_dy mean=%.4fpx max=%.4fpx",
                rms_px, rms_left_px, rms_right_px, pairs_used, pairs_total, baseline_m,
                rectified_row_error_mean_px, rectified_row_error_max_px);
  return line;
}

}  // namespace pointing::capture
