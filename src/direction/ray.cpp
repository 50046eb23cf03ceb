#include "direction/ray.h"

#include <cmath>
#include <numbers>

#include "common/check.h"

namespace pointing::direction {

std::optional<Ray> Ray::Through(const Eigen::Vector3d& from, const Eigen::Vector3d& through,
                                double min_length_m) {
  if (!from.allFinite() || !through.allFinite()) return std::nullopt;
  const Eigen::Vector3d d = through - from;
  const double length = d.norm();
  if (!(length >= min_length_m) || length <= 0.0) return std::nullopt;
  Ray ray;
  ray.origin = from;
  ray.direction = d / length;
  ray.reach_m = length;
  return ray;
}

Ray Ray::FromDirection(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction) {
  POINTING_CHECK(origin.allFinite() && direction.allFinite(), "ray origin/direction not finite");
  const double n = direction.norm();
  POINTING_CHECK(n > 0.0, "ray direction is zero");
  Ray ray;
  ray.origin = origin;
  ray.direction = direction / n;
  return ray;
}

Eigen::Isometry3d RobotFromCamera(const dataset::CameraPose& pose) {
  const double p = pose.pitch_deg * std::numbers::pi / 180.0;
  const double c = std::cos(p), s = std::sin(p);
  // Columns: the camera's x (right), y (down), z (forward) axes expressed in the robot frame.
  Eigen::Matrix3d R_robot_camera;
  R_robot_camera.col(0) = Eigen::Vector3d(0, -1, 0);
  R_robot_camera.col(1) = Eigen::Vector3d(-s, 0, -c);
  R_robot_camera.col(2) = Eigen::Vector3d(c, 0, -s);
  Eigen::Isometry3d X_robot_camera = Eigen::Isometry3d::Identity();
  X_robot_camera.linear() = R_robot_camera;
  X_robot_camera.translation() = Eigen::Vector3d(0, 0, pose.height_m);
  return X_robot_camera;
}

Ray Transform(const Eigen::Isometry3d& X_to_from, const Ray& ray_from) {
  Ray ray_to;
  ray_to.origin = X_to_from * ray_from.origin;
  ray_to.direction = (X_to_from.linear() * ray_from.direction).normalized();
  ray_to.reach_m = ray_from.reach_m;
  return ray_to;
}

BodyParts BodyParts::FromTrackRow(const dataset::TrackRow& row) {
  BodyParts parts;
  parts.head = row.head;
  parts.left_hand = row.left_hand;
  parts.right_hand = row.right_hand;
  parts.left_shoulder = row.left_shoulder;
  parts.right_shoulder = row.right_shoulder;
  parts.left_elbow = row.left_elbow;
  parts.right_elbow = row.right_elbow;
  return parts;
}

namespace {
const dataset::OptionalPoint kNoPoint;
}

const dataset::OptionalPoint& BodyParts::Hand(dataset::Hand side) const {
  if (side == dataset::Hand::kLeft) return left_hand;
  if (side == dataset::Hand::kRight) return right_hand;
  return kNoPoint;
}
const dataset::OptionalPoint& BodyParts::Shoulder(dataset::Hand side) const {
  if (side == dataset::Hand::kLeft) return left_shoulder;
  if (side == dataset::Hand::kRight) return right_shoulder;
  return kNoPoint;
}
const dataset::OptionalPoint& BodyParts::Elbow(dataset::Hand side) const {
  if (side == dataset::Hand::kLeft) return left_elbow;
  if (side == dataset::Hand::kRight) return right_elbow;
  return kNoPoint;
}

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

}  // namespace pointing::direction
