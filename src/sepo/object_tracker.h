// SEPO's tracking of the selected object (seed 000, section II.C): the 3D hit point is projected
// into the left image, a CamShift tracker (Bradski 1998, OpenCV video module) follows the
// object's colour (hue histogram) from there, and each frame the tracked window is mapped back to
// 3D through depth. Because CamShift climbs to the mode of the colour's back-projection, the
// tracked point moves from the hit point to the centre of a uniformly coloured object, as SEPO
// describes.
//
// Frames: camera frame = left rectified camera (x right, y down, z forward), metres; images are
// the left rectified image (pixels). Loss is a return value (TrackStatus), never an exception.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace pointing::sepo {

/// A rectified stereo pair with square pixels (the right camera displaced by the baseline
/// along +x), as the recording format's calibration.yml describes for rectified takes.
struct StereoGeometry {
  double focal_px = 400.0;  ///< simulator/robot head at 320x240: 400 px
  double cx_px = 159.5;     ///< principal point, pixels
  double cy_px = 119.5;
  double baseline_m = 0.09;  ///< robot head: 9 cm

  Eigen::Vector2d Project(const Eigen::Vector3d& p_camera) const;
  Eigen::Vector3d Backproject(double u_px, double v_px, double z_m) const;
};

struct ObjectTrackerOptions {
  /// Side of the start window around the projected hit point, metres at the hit point's depth
  /// (SEPO: "in the neighborhood region"; no number given). 20 cm is twice SEPO's accuracy
  /// (9.6 cm), so the window holds the object when the hit point misses it by that much.
  double start_window_m = 0.20;
  int min_start_window_px = 8;  ///< the start window is never smaller than this, pixels
  /// Hue histogram bins over OpenCV's 0..180 hue (OpenCV's camshiftdemo uses 16).
  int hue_bins = 16;
  /// Pixels with saturation or value below these (0..255) carry no usable hue and are left out
  /// of the histogram and the back-projection (camshiftdemo: smin 30, vmin 10).
  int min_saturation = 60;
  int min_value = 30;
  /// CamShift's termination: iterations and window shift, pixels (camshiftdemo: 10, 1).
  int max_iterations = 10;
  double epsilon_px = 1.0;
  /// A window whose shorter side is below this is lost as too small, pixels.
  int min_window_px = 4;
  /// A window covering more than this fraction of the image has spread over the background: lost.
  double max_window_fraction = 0.25;
  /// Start: the mean back-projection inside the window must be at least this many times that of
  /// the ring around it (3x the window), else the object's colour matches the background: lost.
  double min_contrast = 2.0;
  /// Start: at least this fraction of the start window must be coloured (saturation, value).
  double min_coloured_fraction = 0.1;
  /// Every frame: the mean back-projection (0..255) inside the window below this means the
  /// colour is gone (occluded, left the view): the window has collapsed.
  double min_back_projection = 20.0;
  /// Object pixels: back-projection at least this (0..255).
  int object_back_projection = 40;
  /// A window centre this close to the image border means the object leaves the view, pixels.
  double border_margin_px = 2.0;
  /// The 3D point needs at least this many object pixels with depth in the window.
  int min_depth_pixels = 6;
  /// Object pixels farther than this from their median depth are dropped (background seen
  /// through the window), metres.
  double depth_inlier_m = 0.10;
  /// Without a depth image the tracker matches the stereo pair itself (StereoSGBM) on a band
  /// around the window: the band's margin, pixels, and the disparity search range (multiple of
  /// 16), pixels (64 reaches 0.56 m at 400 px x 9 cm).
  int band_margin_px = 8;
  int num_disparities = 64;
  int block_size = 5;

  bool IsValid(std::string* why = nullptr) const;
};

enum class TrackStatus {
  kTracking,    ///< the object is tracked; p_camera is set
  kNotStarted,  ///< Update before a successful Start
  kCollapsed,   ///< the window lost the colour (back-projection gone, CamShift found nothing)
  kTooSmall,    ///< the window shrank below min_window_px
  kLeftImage,   ///< the hit point projects outside the image, or the window reached the border
  kNoDepth,     ///< no depth around the window
  kNoContrast,  ///< the object's colour matches the background, or the object has no colour
  kSpread,      ///< the window grew over max_window_fraction of the image
};
std::string_view ToString(TrackStatus status);

/// The images of one frame. Give `depth_m` (CV_32FC1, z in metres, NaN or <= 0 unknown, the
/// left image's size) when the caller has depth; otherwise `right_bgr` and the tracker matches a
/// band itself.
struct TrackerImages {
  cv::Mat left_bgr;   ///< CV_8UC3, left rectified image
  cv::Mat depth_m;    ///< optional
  cv::Mat right_bgr;  ///< optional, used when depth_m is empty
};

struct TrackResult {
  TrackStatus status = TrackStatus::kNotStarted;
  /// The tracked object: mean 3D point of the window's object pixels with depth, camera frame.
  std::optional<Eigen::Vector3d> p_camera;
  Eigen::Vector2d centre_px = Eigen::Vector2d::Zero();  ///< CamShift's window centre
  int x_px = 0, y_px = 0, width_px = 0, height_px = 0;  ///< window (axis-aligned bounds)
  double back_projection = 0.0;  ///< mean back-projection inside the window, 0..255
  int depth_pixels = 0;          ///< object pixels with depth used for p_camera

  bool ok() const { return status == TrackStatus::kTracking; }
};

/// One tracked object. Not thread-safe. After a loss the tracker stays stopped until Start.
class ObjectTracker {
 public:
  /// @throws std::invalid_argument if the options or the geometry are invalid.
  explicit ObjectTracker(const StereoGeometry& camera, const ObjectTrackerOptions& options = {});
  ~ObjectTracker();
  ObjectTracker(ObjectTracker&&) noexcept;
  ObjectTracker& operator=(ObjectTracker&&) noexcept;

  /// Starts on the object around `hit_camera` (SEPO's 3D hit point).
  /// @throws std::invalid_argument if the left image is not a non-empty CV_8UC3 image, or a
  /// depth image of another size or type is given.
  TrackResult Start(const TrackerImages& images, const Eigen::Vector3d& hit_camera);
  /// Follows the object into this frame. Same throws as Start.
  TrackResult Update(const TrackerImages& images);

  bool tracking() const;
  void Stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pointing::sepo
