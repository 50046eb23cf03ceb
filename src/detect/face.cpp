#include "detect/face.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "common/check.h"

namespace pointing::detect {

FaceDetector::FaceDetector(const FaceDetectorOptions& options) : options_(options) {
  POINTING_CHECK(options.scale_factor > 1.0, "FaceDetectorOptions::scale_factor must be > 1");
  POINTING_CHECK(options.upper_fraction > 0.0 && options.upper_fraction <= 1.0,
                 "FaceDetectorOptions::upper_fraction must be in (0, 1]");
  std::vector<std::string> tried;
  if (!options.cascade_path.empty()) {
    tried.push_back(options.cascade_path);
  } else {
    std::vector<std::string> dirs = options.search_dirs;
    if (const char* env = std::getenv("OPENCV_HAARCASCADES")) dirs.emplace_back(env);
    for (const auto& dir : dirs)
      tried.push_back((std::filesystem::path(dir) / options.cascade_name).string());
  }
  for (const auto& candidate : tried) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec)) {
      path_ = candidate;
      break;
    }
  }
  if (path_.empty()) {
    std::string list;
    for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t;
    throw FileError(tried.empty() ? options.cascade_name : tried.front(), "cascade",
                    "Haar cascade not found (tried " + list +
                        "); install Debian's opencv-data or set FaceDetectorOptions::cascade_path");
  }
  if (!cascade_.load(path_)) {
    throw FileError(path_, "cascade", "not a loadable OpenCV cascade classifier");
  }
}

const std::vector<cv::Rect>& FaceDetector::DetectIn(const cv::Mat& gray, const cv::Rect& rect,
                                                    int min_size_px, int max_size_px) {
  POINTING_CHECK(gray.type() == CV_8UC1, "FaceDetector::DetectIn needs a CV_8UC1 image");
  const cv::Rect r = rect & cv::Rect(0, 0, gray.cols, gray.rows);
  std::vector<cv::Rect>& found = found_;
  found.clear();
  if (r.width < 24 || r.height < 24) return found;
  double scale = 1.0;
  if (options_.min_face_px > 0 && min_size_px > 0 && min_size_px < options_.min_face_px) {
    scale = static_cast<double>(options_.min_face_px) / min_size_px;
  }
  const cv::Size min_size(std::max(24, static_cast<int>(min_size_px * scale)),
                          std::max(24, static_cast<int>(min_size_px * scale)));
  const cv::Size max_size = max_size_px > 0 ? cv::Size(static_cast<int>(max_size_px * scale),
                                                       static_cast<int>(max_size_px * scale))
                                            : cv::Size();
  if (scale > 1.0) {
    cv::resize(gray(r), scaled_, cv::Size(), scale, scale, cv::INTER_LINEAR);
  } else {
    scaled_ = gray(r);
  }
  if (max_size_px > 0 && (max_size.width < min_size.width)) return found;
  cascade_.detectMultiScale(scaled_, found, options_.scale_factor, options_.min_neighbors, 0,
                            min_size, max_size);
  for (auto& f : found) {
    f = cv::Rect(static_cast<int>(std::lround(f.x / scale)) + r.x,
                 static_cast<int>(std::lround(f.y / scale)) + r.y,
                 static_cast<int>(std::lround(f.width / scale)),
                 static_cast<int>(std::lround(f.height / scale)));
  }
  return found;
}

std::optional<FaceDetection> FaceDetector::Detect(const cv::Mat& gray, const PersonRegion& person,
                                                  const StereoCamera& camera) {
  if (person.box.empty() || person.depth_m <= 0.0) return std::nullopt;
  const double face_px = camera.Pixels(options_.face_width_m, person.depth_m);
  const int search_h = std::max(static_cast<int>(options_.upper_fraction * person.box.height),
                                static_cast<int>(3.0 * face_px));
  // The region may be cut by the depth map's block border: widen a little.
  const int margin = static_cast<int>(0.5 * face_px);
  const cv::Rect upper(person.box.x - margin, person.box.y - margin, person.box.width + 2 * margin,
                       search_h + margin);
  const int min_px = static_cast<int>(options_.min_size_factor * face_px);
  const int max_px = static_cast<int>(std::ceil(options_.max_size_factor * face_px));
  const std::vector<cv::Rect>& faces = DetectIn(gray, upper, min_px, max_px);
  FaceDetection detection;
  detection.candidates = static_cast<int>(faces.size());
  if (!faces.empty()) {
    // Algorithm 1: N = 1 -> that face; N >= 2 -> the upper-most.
    detection.box = *std::min_element(
        faces.begin(), faces.end(), [](const cv::Rect& a, const cv::Rect& b) { return a.y < b.y; });
    detection.source = FaceSource::kViolaJones;
    return detection;
  }
  // N = 0: the upper-most part of the region, centred on the top rows of its mask.
  cv::Rect columns(0, 0, person.mask.cols, person.mask.rows);
  if (options_.fallback_column_half_width_m > 0.0) {
    // The median column of the mask's pixels (the trunk), +- the half width.
    cv::reduce(person.mask, column_counts_, 0, cv::REDUCE_SUM, CV_32S);
    const int* counts = column_counts_.ptr<int>(0);
    const double total = cv::sum(column_counts_)[0];
    if (total > 0) {
      double seen = 0;
      int median = 0;
      while (median < column_counts_.cols - 1 && (seen += counts[median]) * 2 < total) ++median;
      const int half = std::max(1, static_cast<int>(camera.Pixels(
                                       options_.fallback_column_half_width_m, person.depth_m)));
      columns = cv::Rect(median - half, 0, 2 * half + 1, person.mask.rows) & columns;
    }
  }
  const cv::Mat searched = person.mask(columns);
  int top = -1;
  for (int r = 0; r < searched.rows && top < 0; ++r) {
    if (cv::countNonZero(searched.row(r)) > 0) top = r;
  }
  if (top < 0) return std::nullopt;
  const int face_h =
      static_cast<int>(camera.Pixels(options_.fallback_face_height_m, person.depth_m));
  const int band = std::min(searched.rows - top, std::max(1, face_h));
  const cv::Moments m = cv::moments(searched(cv::Rect(0, top, searched.cols, band)), true);
  const double centre_x = columns.x + (m.m00 > 0 ? m.m10 / m.m00 : searched.cols / 2.0);
  const double centre_y = top + camera.Pixels(options_.fallback_top_to_centre_m, person.depth_m);
  const int w = static_cast<int>(std::lround(face_px));
  detection.box =
      cv::Rect(static_cast<int>(std::lround(person.box.x + centre_x - w / 2.0)),
               static_cast<int>(std::lround(person.box.y + centre_y - face_h / 2.0)), w, face_h) &
      cv::Rect(0, 0, gray.cols, gray.rows);
  detection.source = FaceSource::kUpperMostPart;
  if (detection.box.empty()) return std::nullopt;
  return detection;
}

}  // namespace pointing::detect
