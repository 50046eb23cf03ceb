// The turn of the torso from the stereo depth of the chest: the tracker follows the face and the
// hands, and places the shoulders from the face, square to the camera's axis; a person who turns
// towards what they point at (the simulator's people turn up to 30 deg, 0.4 of the target's
// bearing) brings one shoulder 10 cm nearer the camera and takes the other 10 cm away. A line
// fitted to the depths of the trunk across the body gives the turn; the face-placed shoulder
// pair is turned by it about its centre (docs/tracking.md "Torso turn").
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "detect/camera.h"
#include "detect/depth.h"

namespace pointing::track {

struct TorsoOptions {
  /// Off: the shoulders are placed from the face alone, square to the camera's axis. On by
  /// default since the twenty-first session: on the 12 rendered takes the shoulder line's turn
  /// error on point_to frames falls from 13.8 to 7.2 deg (with max_hold_s). The shipped models
  /// ignore the rows' shoulders (hemisphere.yml shoulder_columns: false), so the default
  /// estimator's decisions do not change; the elbows and tracks.csv's shoulders do
  /// (docs/tracking.md "Torso turn").
  bool enabled = true;
  /// The trunk band searched: from the shoulder line (ShoulderOptions::drop_m below the face)
  /// this far down (chest and belly), metres, and band_half_width_ratio of the shoulders' half
  /// width either side of the face. A band of 0.2 m x 0.8 was too noisy at 320x240 (turn error
  /// 17.8 deg against 10.9 deg for 0.5 m x 1.1 on the 12 rendered takes).
  double band_height_m = 0.50;
  double band_half_width_ratio = 1.1;
  /// Depths searched around the face's, metres (the wall behind stays out).
  double depth_near_m = 0.5;
  double depth_far_m = 0.5;
  /// Pixel step of the samples in the band (1 = every pixel; larger images are subsampled so
  /// that no more than max_samples pixels are read).
  int max_samples = 600;
  /// Robust fit: rounds of refitting to the samples within outlier_sigmas robust sigmas (1.4826
  /// MAD, at least min_sigma_m) of the last line. An arm in front of the chest lies 20-50 cm
  /// nearer and drops out.
  int rounds = 3;
  double outlier_sigmas = 2.5;
  double min_sigma_m = 0.02;
  /// Fewer inliers than this, or inliers spanning less than min_span_m across the body: no
  /// estimate (the face's placement stands).
  int min_samples = 30;
  double min_span_m = 0.15;
  /// The turn is clamped to this, degrees (past it the chest is seen edge-on).
  double max_yaw_deg = 50.0;
  /// Low-pass filter of the turn and the surface depth over frames, seconds (stereo noise on the
  /// trunk; a turn takes about half a second); 0 = this frame's fit.
  double time_constant_s = 0.3;
  /// An arm raised in front of the trunk fills the band with its own, nearer depths and drags
  /// the fit towards square (the sample's gesture 2: 31 deg true, 19-26 deg at rest, 4 to -2 deg
  /// while pointing). While a hand is raised (BodyTracker: its shoulder-hand axis at least
  /// ElbowOptions::min_elevation_deg from hanging) the last fit is held for at most this long,
  /// seconds; people turn before they point, not while. 0 = always fit.
  double max_hold_s = 5.0;

  bool IsValid(std::string* why = nullptr) const;
};

struct TorsoEstimate {
  /// Turn about the vertical, radians: 0 = the chest square to the camera's axis, > 0 = the
  /// chest's camera +x side farther from the camera (dz/dx = tan yaw).
  double yaw_rad = 0.0;
  /// The fitted chest surface at the face's lateral position, at the shoulders' height, camera
  /// frame, metres.
  Eigen::Vector3d surface_camera = Eigen::Vector3d::Zero();
  int samples = 0;     ///< inliers of the last round
  double rms_m = 0.0;  ///< their RMS distance from the line, metres
};

/// The chest's turn and surface below a tracked face, frame by frame, with its low-pass filter.
/// Buffers are reserved at construction: no allocation per frame.
class TorsoEstimator {
 public:
  /// @throws std::invalid_argument if `options` is invalid.
  explicit TorsoEstimator(const TorsoOptions& options = {});

  /// This frame's fit below the face at `face_camera` (metres, camera frame) from the depth of
  /// the current frame; `drop_m` the shoulder line below the face and `half_width_m` the
  /// shoulders' half width. nullopt when the band has too few measured pixels (out of view,
  /// textureless, hidden). Overwrites `depth`'s Roi buffer.
  /// @throws std::invalid_argument if `depth` is null.
  std::optional<TorsoEstimate> Estimate(const detect::StereoCamera& camera,
                                        detect::DepthProvider* depth,
                                        const Eigen::Vector3d& face_camera, double drop_m,
                                        double half_width_m);
  /// Estimate, low-pass filtered over time_constant_s (the filter restarts after Reset or a
  /// frame with no fit); time_s the frame's time, seconds.
  std::optional<TorsoEstimate> Update(const detect::StereoCamera& camera,
                                      detect::DepthProvider* depth,
                                      const Eigen::Vector3d& face_camera, double drop_m,
                                      double half_width_m, double time_s);
  /// The last filtered estimate, unchanged, while it is at most max_hold_s older than `time_s`
  /// (seconds); nullopt after that, after Reset, or when max_hold_s is 0.
  std::optional<TorsoEstimate> Hold(double time_s) const;
  void Reset() { filtered_.reset(); }
  const TorsoOptions& options() const { return options_; }

 private:
  TorsoOptions options_;
  std::vector<Eigen::Vector2d> xz_;
  std::vector<char> keep_;
  std::vector<double> values_;
  std::optional<TorsoEstimate> filtered_;
  double last_time_s_ = 0.0;
};

/// The shoulder joint centres (person's left, right), half_width_m either side of
/// `centre_camera` along a chest turned by yaw_rad (TorsoEstimate::yaw_rad); `faces_camera`
/// false swaps the sides (seen from behind). yaw_rad = 0 is the face's square placement.
std::pair<Eigen::Vector3d, Eigen::Vector3d> TurnedShoulders(const Eigen::Vector3d& centre_camera,
                                                            double yaw_rad, double half_width_m,
                                                            bool faces_camera);

}  // namespace pointing::track
