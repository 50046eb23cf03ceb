// Face detection inside a person region with the paper's Algorithm 1: Viola-Jones (OpenCV Haar
// cascade from Debian's opencv-data, found at run time) searched only in the upper part of the
// region; no face -> the upper-most part of the region; several -> the upper-most.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/objdetect.hpp>

#include "detect/camera.h"
#include "detect/person.h"

namespace pointing::detect {

struct FaceDetectorOptions {
  /// Cascade file. Empty: `cascade_name` looked up in `search_dirs` (then $OPENCV_HAARCASCADES).
  std::string cascade_path;
  std::string cascade_name = "haarcascade_frontalface_default.xml";
  std::vector<std::string> search_dirs = {"/usr/share/opencv4/haarcascades",
                                          "/usr/share/opencv/haarcascades",
                                          "/usr/local/share/opencv4/haarcascades"};
  /// cv::CascadeClassifier::detectMultiScale parameters.
  double scale_factor = 1.1;
  int min_neighbors = 3;
  /// Width of the cascade's square box on a face, metres (the box spans the eyes to the mouth,
  /// ~0.11-0.16 m); the scan is limited to [min_size_factor, max_size_factor] times that size at
  /// the person's depth.
  double face_width_m = 0.14;
  double min_size_factor = 0.55;
  double max_size_factor = 1.8;
  /// Share of the person box height searched, from its top (at least three face heights).
  double upper_fraction = 0.35;
  /// Regions whose expected face is smaller than this are upscaled before the scan (the cascade
  /// window is 24 px; at 320x240 and 3 m a face is ~20 px), pixels. 0 disables.
  int min_face_px = 24;
  /// Algorithm 1, N = 0: a box of face_width_m x fallback_face_height_m whose centre lies
  /// fallback_top_to_centre_m below the region's top (head top to face centre ~0.11 m).
  double fallback_face_height_m = 0.20;
  double fallback_top_to_centre_m = 0.11;
  /// ... searched only in the columns within this distance of the region's median column (the
  /// trunk, which holds most of the mask's pixels), so that a hand raised above the head is not
  /// taken for it; metres at the region's depth. 0 = the whole width (Algorithm 1 as printed).
  double fallback_column_half_width_m = 0.0;
};

enum class FaceSource {
  kViolaJones,     ///< the cascade found it (Algorithm 1, N >= 1)
  kUpperMostPart,  ///< no detection: the upper-most part of the region (N = 0)
};

struct FaceDetection {
  cv::Rect box;  ///< full-resolution pixels of the left image
  FaceSource source = FaceSource::kViolaJones;
  int candidates = 0;  ///< N of Algorithm 1
};

class FaceDetector {
 public:
  /// @throws pointing::FileError if the cascade file cannot be found or loaded (names the paths
  /// tried).
  explicit FaceDetector(const FaceDetectorOptions& options = {});

  /// Algorithm 1 on the upper part of `person`. std::nullopt only when the region has no pixels.
  std::optional<FaceDetection> Detect(const cv::Mat& gray, const PersonRegion& person,
                                      const StereoCamera& camera);

  /// Raw cascade detections inside `rect` of a grey image, in image pixels, for face boxes
  /// between min_size_px and max_size_px (0 = unbounded). The detector's storage, valid until
  /// the next call.
  const std::vector<cv::Rect>& DetectIn(const cv::Mat& gray, const cv::Rect& rect, int min_size_px,
                                        int max_size_px);

  const std::string& cascade_path() const { return path_; }

 private:
  FaceDetectorOptions options_;
  std::string path_;
  cv::CascadeClassifier cascade_;
  cv::Mat scaled_;
  cv::Mat column_counts_;  ///< mask pixels per column, the fallback's
  std::vector<cv::Rect> found_;
};

}  // namespace pointing::detect
