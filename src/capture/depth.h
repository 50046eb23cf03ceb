// Depth: disparity of a rectified pair (OpenCV StereoBM / StereoSGBM, optionally inside a region
// of interest), triangulation to 3D points in the left rectified camera frame (metres, OpenCV
// axes: x right, y down, z forward), and depth images of RGB-D sources.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "capture/calibration.h"

namespace pointing::capture {

enum class DisparityAlgorithm {
  kBlockMatching,  ///< cv::StereoBM: fastest (NOTES.md: 10.8 ms at 640x480, one core)
  kSemiGlobal,     ///< cv::StereoSGBM: denser and more accurate (29 ms at 640x480, 3-way)
};

enum class SgbmMode { kFivePath, kEightPath, kThreeWay };

/// Knobs of the disparity estimator; defaults are OpenCV's recommended ones for 640x480.
struct DisparityOptions {
  DisparityAlgorithm algorithm = DisparityAlgorithm::kSemiGlobal;
  int min_disparity = 0;          ///< smallest disparity searched, pixels
  int num_disparities = 64;       ///< search range, pixels (multiple of 16)
  int block_size = 5;             ///< matching window side, pixels (odd; BM needs >= 5)
  int uniqueness_ratio = 10;      ///< percent the best cost must beat the second best by
  int speckle_window_size = 100;  ///< largest speckle removed, pixels (0 = off)
  int speckle_range = 2;          ///< disparity variation within a speckle, pixels
  int disp12_max_diff = 1;        ///< left-right consistency tolerance, pixels (< 0 = off)
  int pre_filter_cap = 31;        ///< clip of the x-derivative prefilter (OpenCV units)
  int texture_threshold = 10;     ///< BM only: minimum texture of a window
  SgbmMode sgbm_mode = SgbmMode::kThreeWay;  ///< SGBM only: aggregation paths
  /// SGBM smoothness penalties: P1 = p1_scale * channels * block_size^2 (OpenCV sample: 8, 32).
  int p1_scale = 8;
  int p2_scale = 32;

  /// False (with a reason) when a field is out of range.
  bool IsValid(std::string* why) const;
};

/// What one Compute() did.
struct DisparitySummary {
  cv::Rect roi;          ///< region computed (whole image when none was given), pixels
  int roi_pixels = 0;    ///< pixels in roi
  int valid_pixels = 0;  ///< pixels of roi with a disparity
  double density = 0.0;  ///< valid_pixels / roi_pixels
  double time_ms = 0.0;  ///< wall time of Compute()
};

/// Disparity of rectified pairs. Reuses its buffers between calls (no per-frame allocation once
/// the sizes are stable). Not thread-safe; one estimator per thread.
class DisparityEstimator {
 public:
  /// @throws std::invalid_argument if !options.IsValid().
  explicit DisparityEstimator(const DisparityOptions& options = {});
  ~DisparityEstimator();
  DisparityEstimator(DisparityEstimator&&) noexcept;
  DisparityEstimator& operator=(DisparityEstimator&&) noexcept;

  /// Disparity (CV_32FC1, pixels, d = u_left - u_right; NaN where unknown or outside `roi`) of a
  /// rectified pair (CV_8UC1 or CV_8UC3, same size). An empty roi means the whole image; a roi is
  /// clipped to the image. @throws std::invalid_argument on empty or mismatched images.
  DisparitySummary Compute(const cv::Mat& left_rectified, const cv::Mat& right_rectified,
                           cv::Mat* disparity_px, cv::Rect roi = {});

  const DisparityOptions& options() const { return options_; }

 private:
  struct Impl;
  DisparityOptions options_;
  std::unique_ptr<Impl> impl_;
};

/// A pixel of the left rectified image with its disparity.
struct RectifiedPixel {
  double u_px = 0.0;
  double v_px = 0.0;
  double disparity_px = 0.0;
};

/// Projects a point of the left rectified camera frame (metres, z > 0) into the rectified pair
/// (P1 and P2 of the rectification). @throws std::invalid_argument if p_camera.z() <= 0.
RectifiedPixel ProjectRectified(const Rectification& rectification,
                                const Eigen::Vector3d& p_camera);

/// Triangulates a left rectified pixel with its disparity to the left rectified camera frame,
/// metres. std::nullopt when the disparity is not finite or the point would lie at or behind
/// infinity (d <= cx_left - cx_right).
std::optional<Eigen::Vector3d> Triangulate(const Rectification& rectification, double u_px,
                                           double v_px, double disparity_px);

/// Depth image (CV_32FC1, metres along z; NaN where the disparity is unknown).
void DisparityToDepth(const Rectification& rectification, const cv::Mat& disparity_px,
                      cv::Mat* depth_m);

/// RGB-D: 16-bit depth in millimetres (0 = unknown) to metres (CV_32FC1, NaN unknown).
void DepthMmToMetres(const cv::Mat& depth_mm, cv::Mat* depth_m);

/// RGB-D: back-projects pixel (u, v) with depth z (metres along the optical axis) through the
/// colour camera's intrinsics K. std::nullopt when depth_m is not finite or <= 0.
std::optional<Eigen::Vector3d> BackprojectDepth(const cv::Matx33d& K, double u_px, double v_px,
                                                double depth_m);

/// Fraction of finite pixels of a CV_32FC1 image inside roi (whole image when roi is empty).
double FiniteDensity(const cv::Mat& image, cv::Rect roi = {});

}  // namespace pointing::capture
