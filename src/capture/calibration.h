// Stereo calibration: calibration.yml (OpenCV FileStorage YAML) and ROS camera_info pairs.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>

namespace pointing::capture {

/// A calibrated stereo pair. Frame conventions follow OpenCV's stereoCalibrate: a point in the
/// left camera frame maps to the right camera frame as p_right = R * p_left + T (T in metres).
struct StereoCalibration {
  int image_width = 0;   ///< pixels
  int image_height = 0;  ///< pixels
  cv::Matx33d K1 = cv::Matx33d::eye();  ///< left intrinsics (pixels)
  cv::Mat D1 = cv::Mat::zeros(1, 5, CV_64F);  ///< left distortion (OpenCV model, 4..14 coeffs)
  cv::Matx33d K2 = cv::Matx33d::eye();
  cv::Mat D2 = cv::Mat::zeros(1, 5, CV_64F);
  cv::Matx33d R = cv::Matx33d::eye();  ///< rotation left -> right
  cv::Vec3d T = cv::Vec3d(0, 0, 0);    ///< translation left -> right, metres
  bool rectified = false;  ///< images are already rectified (then D = 0, R = I)

  /// Baseline in metres (|T|).
  double baseline_m() const { return cv::norm(T); }
};

/// Loads calibration.yml. @throws pointing::FileError naming the file and the key when a key is
/// missing, a matrix has the wrong size or holds non-finite values.
StereoCalibration LoadCalibration(const std::filesystem::path& yml);

/// Writes calibration.yml atomically (OpenCV FileStorage YAML, readable by OpenCV's own tools).
void SaveCalibration(const std::filesystem::path& yml, const StereoCalibration& calibration);

/// Reads a pair of ROS camera_info YAML files (image_width, image_height, camera_matrix,
/// distortion_coefficients, rectification_matrix, projection_matrix) as written by ROS stereo
/// drivers and camera_calibration. The baseline comes from the right projection matrix
/// (P2[0][3] = -fx * Tx).
StereoCalibration LoadRosCameraInfoPair(const std::filesystem::path& left_yml,
                                        const std::filesystem::path& right_yml);

/// Rectification of a calibrated pair (cv::stereoRectify with alpha 0 and the maps of
/// cv::initUndistortRectifyMap). For `rectified` calibrations it is the identity.
struct Rectification {
  cv::Matx33d R1, R2;  ///< rectifying rotations
  cv::Matx34d P1, P2;  ///< projection matrices in the rectified frames
  cv::Matx44d Q;       ///< disparity-to-depth matrix
  cv::Mat map1_left, map2_left, map1_right, map2_right;  ///< for cv::remap (empty if identity)
  bool identity = false;
  double focal_px = 0.0;   ///< rectified focal length, pixels
  double baseline_m = 0.0; ///< rectified baseline, metres
  cv::Point2d principal_point;  ///< rectified principal point (left), pixels
};

Rectification ComputeRectification(const StereoCalibration& calibration);

/// Remaps a pair into the rectified frames (copies when the rectification is the identity).
void Rectify(const Rectification& rectification, const cv::Mat& left, const cv::Mat& right,
             cv::Mat* left_rectified, cv::Mat* right_rectified);

}  // namespace pointing::capture
