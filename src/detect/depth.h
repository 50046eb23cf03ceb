// Depth where it is needed: block matching (cv::StereoBM) run only on a rectangle of the left
// rectified image and only over the disparities of a depth interval, so tracking pays for the
// pixels around the tracked parts instead of a full-frame disparity map. RGB-D frames (depth
// registered to the colour image, CV_16U millimetres) go through the same calls.
#pragma once

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "detect/camera.h"

namespace pointing::detect {

struct DepthOptions {
  /// Block-matching window, pixels (odd, 5..21). 9 at 640x480, smaller at 320x240 keeps hands
  /// (~16 px wide at 3 m) from being smeared into the background.
  int block_size = 9;
  /// cv::StereoBM texture threshold: windows with less texture are left unknown.
  int texture_threshold = 6;
  /// cv::StereoBM uniqueness ratio, percent: the best match must beat the second by this much.
  int uniqueness_ratio = 10;
  /// cv::StereoBM pre-filter cap (1..63).
  int prefilter_cap = 31;
  /// Depth range searched when no tighter one is given, metres.
  double min_depth_m = 0.6;
  double max_depth_m = 8.0;
  /// The full-frame depth used by person detection is computed on images shrunk by this factor
  /// (2: 320x240 from 640x480; NOTES.md: StereoBM 1.8 ms at 320x240 on one core).
  int coarse_factor = 2;
  /// Block size at the coarse resolution, pixels (odd).
  int coarse_block_size = 7;
  /// Pad the pair on the left before matching, so that a pixel near the left border is
  /// matched at the disparities its column allows: StereoBM otherwise leaves the first
  /// (min + num - 1 + half) columns unknown, 72 px of a 320x240 frame in Coarse (a person at
  /// the left border has no depth). Off by default (on for SEPO's set-up, docs/sepo.md: it
  /// changes the 12-subject tracking figures).
  bool match_left_border = false;
};

/// Per-frame depth queries. Not thread-safe (reuses its buffers between calls).
class DepthProvider {
 public:
  /// @throws std::invalid_argument if the camera is invalid or the options out of range.
  explicit DepthProvider(const StereoCamera& camera, const DepthOptions& options = {});

  /// The current frame: rectified left/right images (CV_8UC3 BGR or CV_8UC1). The images are
  /// referenced, not copied: keep them alive until the next Set call.
  /// @throws std::invalid_argument if sizes differ from the camera's.
  void SetStereo(const cv::Mat& left, const cv::Mat& right);
  /// The current frame of an RGB-D source: depth registered to the colour image, CV_16UC1
  /// millimetres, 0 = unknown.
  void SetDepthImage(const cv::Mat& depth_mm);

  /// Depth in metres (CV_32FC1, NaN = unknown) of the pixels of `roi` clipped to the image,
  /// searching only depths in [z_near_m, z_far_m] (stereo). Returns the clipped rectangle (empty
  /// when `roi` misses the image); `depth_m` gets its size and aliases an internal buffer that
  /// the next call overwrites.
  cv::Rect Roi(const cv::Rect& roi, double z_near_m, double z_far_m, cv::Mat* depth_m);

  /// Depth of the whole frame at 1/coarse_factor of the resolution (CV_32FC1 metres, NaN
  /// unknown) and the camera of that resolution.
  void Coarse(cv::Mat* depth_m, StereoCamera* coarse_camera);

  const StereoCamera& camera() const { return camera_; }
  const DepthOptions& options() const { return options_; }

 private:
  void ToGray(const cv::Mat& image, const cv::Rect& rect, cv::Mat* gray) const;

  StereoCamera camera_;
  DepthOptions options_;
  cv::Ptr<cv::StereoBM> bm_;
  cv::Mat left_, right_, depth_mm_;
  cv::Mat left_gray_, right_gray_, disparity_, out_;  // views into the buffers below
  cv::Mat left_gray_buffer_, right_gray_buffer_, disparity_buffer_, out_buffer_;
  cv::Mat coarse_left_, coarse_right_, coarse_out_;
  cv::Mat coarse_left_padded_, coarse_right_padded_;  ///< the coarse pair padded on the left
};

}  // namespace pointing::detect
