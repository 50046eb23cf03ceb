// The elbow from the stereo depth around a tracked arm: SEPO's LEH ray (elbow -> hand) needs an
// elbow, and the tracker follows only the face and the hands. Given the shoulder (placed from
// the face) and the hand, the elbow lies on the circle where the sphere of the upper arm's
// length around the shoulder meets the sphere of the forearm's around the hand (anthropometric
// lengths from the person's height); the point of that circle whose forearm and upper arm best
// match the measured depths is the elbow.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "detect/camera.h"
#include "detect/depth.h"

namespace pointing::track {

struct ElbowOptions {
  /// Off: the tracker reports no elbows.
  bool enabled = true;
  /// Segment lengths as fractions of the body height (Drillis and Contini): shoulder joint to
  /// elbow 0.186 H; elbow to the hand's centre, the forearm 0.146 H plus half the hand 0.108 H.
  double upper_arm_ratio = 0.186;
  double forearm_ratio = 0.2;
  /// Height of the head's centre above the floor as a fraction of the body height (eye level is
  /// 0.936 H); the body height is the tracked head's height above the floor plane over this.
  double head_height_ratio = 0.935;
  /// An arm whose hand hangs within this angle of straight below its shoulder (shoulder -> hand
  /// against gravity) is at rest and gets no elbow: it points nowhere, and its depth box is not
  /// worth the time. Pointing hands on the 12 rendered 320x240 takes are all above 25 deg, the
  /// resting hands 83 % below. Degrees; 0 = every arm.
  double min_elevation_deg = 25.0;
  /// Candidate elbows, evenly spaced on the circle.
  int candidates = 36;
  /// Depth samples per candidate along the forearm (from the elbow to forearm_extent of the way
  /// to the hand's centre: the hand's own pixels are the hand tracker's) and along the upper arm
  /// (from upper_arm_start of the way from the shoulder, which lies inside the body, to the elbow).
  int forearm_samples = 8;
  double forearm_extent = 0.7;
  int upper_arm_samples = 6;
  double upper_arm_start = 0.4;
  /// The surface seen lies this much nearer the camera than the arm's axis, metres.
  double arm_radius_m = 0.04;
  /// A sample scores exp(-dz^2 / (2 sigma^2)), dz = measured - expected depth, sigma the larger
  /// of depth_sigma_m and the stereo noise z^2 disparity_sigma_px / (f b) (LikelihoodOptions'
  /// values), metres and pixels.
  double depth_sigma_m = 0.05;
  double disparity_sigma_px = 0.27;
  /// A sample with no measured depth, or hidden behind something more than 2 sigma nearer (the
  /// other arm, the hand), tells nothing: this score, between a miss (0) and a match (1).
  double neutral_score = 0.3;
  /// A relaxed arm's elbow hangs: each candidate gets this times its height on the circle
  /// (-1 at the top, +1 at the bottom) added to its summed sample scores; a tie-breaker
  /// (0 = the depths alone).
  double hanging_prior = 0.5;
  /// The depths searched: from the arm's nearest point minus this to its farthest plus
  /// depth_search_far_m, metres.
  double depth_search_near_m = 0.6;
  double depth_search_far_m = 1.5;

  bool IsValid(std::string* why = nullptr) const;
};

struct ElbowEstimate {
  Eigen::Vector3d p_camera = Eigen::Vector3d::Zero();  ///< metres, left camera frame
  /// The hand is at or beyond the arm's reach: the elbow on the shoulder-hand line, no search.
  bool straight = false;
  double score = 0.0;  ///< the winning candidate's summed sample scores (prior excluded)
  int samples = 0;     ///< its samples with a measured depth
};

/// The elbow of the arm from `shoulder_camera` to `hand_camera` (metres, camera frame) of a
/// person of `height_m`, `down_camera` the unit gravity direction in the camera frame, from the
/// depth of the current frame in `depth`. nullopt when the arm is at rest (min_elevation_deg),
/// no sample has a measured depth (the arm is out of view, or textureless) or the hand sits on
/// the shoulder. Overwrites `depth`'s Roi
/// buffer.
/// @throws std::invalid_argument if `options` is invalid.
std::optional<ElbowEstimate> EstimateElbow(const detect::StereoCamera& camera,
                                           detect::DepthProvider* depth,
                                           const Eigen::Vector3d& shoulder_camera,
                                           const Eigen::Vector3d& hand_camera, double height_m,
                                           const Eigen::Vector3d& down_camera,
                                           const ElbowOptions& options = {});

}  // namespace pointing::track
