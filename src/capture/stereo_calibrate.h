// Stereo calibration from chessboard views (what pointing-calibrate runs).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "capture/calibration.h"

namespace pointing::capture {

struct ChessboardOptions {
  cv::Size inner_corners{9, 6};  ///< inner corners per row x per column (OpenCV samples: 9x6)
  double square_m = 0.025;       ///< side of one square, metres (sets the units of T)
  /// cv::cornerSubPix half window, pixels (OpenCV's stereo_calib sample: 11).
  int subpix_half_window = 11;
};

struct StereoCalibrateOptions {
  ChessboardOptions board;
  /// Refine the intrinsics in the stereo step (true) or keep each camera's own calibration.
  bool refine_intrinsics = true;
  /// Extra cv::stereoCalibrate flags (CALIB_*), OR-ed in.
  int extra_flags = 0;
};

/// A left/right image pair of one view.
struct ImagePair {
  std::string name;  ///< what the two names share (e.g. "01" for left01.jpg/right01.jpg)
  std::filesystem::path left, right;
};

/// DIR holding left*.{jpg,png} and right*.{jpg,png} (paired by the rest of the name), or an
/// OpenCV image-list XML/YAML (like OpenCV's stereo_calib.xml: left, right, left, right, ...;
/// relative paths are relative to the list's folder). Sorted by name.
/// @throws pointing::FileError if nothing pairs, a name has no partner, or the list is malformed.
std::vector<ImagePair> FindImagePairs(const std::filesystem::path& dir_or_list);

/// Chessboard inner corners refined to sub-pixel, or std::nullopt when the board is not found.
std::optional<std::vector<cv::Point2f>> FindChessboard(const cv::Mat& image,
                                                       const ChessboardOptions& options);

struct ViewReport {
  std::string name;
  bool used = false;         ///< board found in both images
  double error_left_px = 0;  ///< RMS reprojection error of this view (stereo solution)
  double error_right_px = 0;
};

struct StereoCalibrateSummary {
  StereoCalibration calibration;
  double rms_px = 0.0;       ///< RMS reprojection error of cv::stereoCalibrate, pixels
  double rms_left_px = 0.0;  ///< cv::calibrateCamera of each camera alone, pixels
  double rms_right_px = 0.0;
  int pairs_total = 0;
  int pairs_used = 0;
  std::vector<ViewReport> views;
  double baseline_m = 0.0;  ///< |T|
  /// After rectification, mean and max |y_left - y_right| of the matched corners, pixels.
  double rectified_row_error_mean_px = 0.0;
  double rectified_row_error_max_px = 0.0;

  std::string BriefReport() const;
};

/// Detects the board in every pair, calibrates each camera (cv::calibrateCamera), then the pair
/// (cv::stereoCalibrate, refining the intrinsics), and measures the rectified row error.
/// @throws std::runtime_error naming the images when fewer than 3 pairs show the board or the
/// images differ in size.
StereoCalibrateSummary CalibrateStereo(const std::vector<ImagePair>& pairs,
                                       const StereoCalibrateOptions& options = {});

}  // namespace pointing::capture
