// Rays, body parts and the camera -> robot transform.
//
// Camera frame: the left rectified camera, OpenCV axes (x right, y down, z forward), metres.
// Robot frame (REP-103): x forward, y left, z up, origin on the floor directly below the lens.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>

#include "dataset/types.h"

namespace pointing::direction {

/// A half-line. Invariant: `direction` has unit length (every factory guarantees it).
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();      ///< metres
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();  ///< unit vector
  /// Distance from `origin` to the point the ray was built through (the hand), metres; the
  /// hit-point search starts beyond it so the arm itself is not "hit".
  double reach_m = 0.0;

  /// The ray from `from` through `through`; std::nullopt when the two points are closer than
  /// `min_length_m` (no direction) or not finite.
  static std::optional<Ray> Through(const Eigen::Vector3d& from, const Eigen::Vector3d& through,
                                    double min_length_m = 1e-3);
  /// A ray with the given origin and direction (normalised here).
  /// @throws std::invalid_argument if `direction` is zero or not finite.
  static Ray FromDirection(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction);

  Eigen::Vector3d At(double t_m) const { return origin + t_m * direction; }
};

/// X_robot_camera: p_robot = X_robot_camera * p_camera. The camera sits `height_m` above the
/// robot origin and is pitched down by `pitch_deg` about its x axis; no roll, no yaw.
Eigen::Isometry3d RobotFromCamera(const dataset::CameraPose& pose);

/// The ray re-expressed in another frame: origin transformed, direction rotated.
Ray Transform(const Eigen::Isometry3d& X_to_from, const Ray& ray_from);

/// The body parts of one frame, camera frame; std::nullopt = not observed.
struct BodyParts {
  dataset::OptionalPoint head;
  dataset::OptionalPoint left_hand;
  dataset::OptionalPoint right_hand;
  dataset::OptionalPoint left_shoulder;
  dataset::OptionalPoint right_shoulder;
  dataset::OptionalPoint left_elbow;
  dataset::OptionalPoint right_elbow;

  static BodyParts FromTrackRow(const dataset::TrackRow& row);
  const dataset::OptionalPoint& Hand(dataset::Hand side) const;
  const dataset::OptionalPoint& Shoulder(dataset::Hand side) const;
  const dataset::OptionalPoint& Elbow(dataset::Hand side) const;
};

/// Angle between two non-zero vectors, degrees (0..180); robust near 0 and 180 (atan2 form).
double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

}  // namespace pointing::direction
