// Task resolution from the scene (paper section 5.2, SEPO II.B): which object a ray selects, where
// it meets a screen (virtual mouse) or the floor (robot guidance).
//
// Geometry only: the phase rules (selection only in Point_To, cursor in Move_To and Point_To) are
// applied by the caller (pipeline::EventGenerator). All positions are in the camera frame.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "dataset/types.h"
#include "direction/ray.h"

namespace pointing::direction {

struct TaskOptions {
  /// An object is a candidate when the ray passes within this angle of its box, degrees
  /// (the recognizer's tolerance; the paper gives no number, SEPO's ~10 cm accuracy at 2 m is
  /// about 3 deg).
  double angular_tolerance_deg = 5.0;
  /// Objects farther than this from the ray origin are ignored, metres.
  double max_object_distance_m = 20.0;
  /// A floor point farther than this from the ray origin is reported as a direction, metres.
  double max_floor_distance_m = 20.0;

  bool IsValid(std::string* why = nullptr) const;
};

/// One object the ray passes within the tolerance of.
struct TargetCandidate {
  std::string id;
  /// Smallest angle between the ray and a point of the box, degrees; 0 when the ray hits it.
  double angle_deg = 0.0;
  /// Signed angular distance to the box outline, degrees: angle_deg outside, minus the angle
  /// to the outline when the ray hits the box (deeper = more negative).
  double signed_angle_deg = 0.0;
  double distance_m = 0.0;  ///< ray origin to the box centre
};

/// Where a ray meets a screen. (u, v) origin at the top-left corner, u along up x normal,
/// v along -up.
struct CursorHit {
  std::string screen;
  double u = 0.0;                                      ///< 0..1 across the width
  double v = 0.0;                                      ///< 0..1 down the height
  double u_m = 0.0;                                    ///< metres from the left edge
  double v_m = 0.0;                                    ///< metres from the top edge
  Eigen::Vector3d p_camera = Eigen::Vector3d::Zero();  ///< the hit point on the screen's face
  double distance_m = 0.0;                             ///< along the ray
};

struct TaskResolution {
  /// kTargetSelection, kVirtualMouse or kRobotGuidance (never kNone: a ray always guides).
  dataset::Task task = dataset::Task::kRobotGuidance;
  /// Candidates sorted best first (smallest angle_deg, then nearest); empty unless objects are
  /// within the tolerance. candidates.front() is the selected target for kTargetSelection.
  std::vector<TargetCandidate> candidates;
  /// 0..1 from the angular margin of the winner: 0 at the tolerance edge, 0.5 on the box
  /// outline, 1 when the ray is `angular_tolerance_deg` inside the outline.
  double confidence = 0.0;
  std::optional<CursorHit> cursor;  ///< set for kVirtualMouse
  /// Where the ray meets the floor plane, camera frame (computed for every task; the guidance of
  /// kRobotGuidance); nullopt when it does not within max_floor_distance_m: then
  /// `direction_camera` is the guidance.
  std::optional<Eigen::Vector3d> floor_point_camera;
  /// Distance from the ray's origin to floor_point_camera along the floor plane (how far from
  /// the person the floor point lies), metres; 0 without a floor point.
  double floor_reach_m = 0.0;
  Eigen::Vector3d direction_camera = Eigen::Vector3d::UnitZ();  ///< the ray's unit direction

  const TargetCandidate* target() const {
    return task == dataset::Task::kTargetSelection && !candidates.empty() ? &candidates.front()
                                                                          : nullptr;
  }
};

/// Angular distance of a ray to an axis-aligned box (exact: the box is centrally projected onto
/// the plane perpendicular to the ray at unit distance, where the angle to a point is
/// atan(its distance from the ray's foot)). nullopt when the box lies entirely behind the origin.
std::optional<TargetCandidate> AngularDistance(const Ray& ray, const dataset::SceneObject& box);

/// The cursor where the ray meets the screen's front face; nullopt when it misses the screen.
std::optional<CursorHit> IntersectScreen(const Ray& ray, const dataset::SceneObject& screen);

/// Point where the ray meets the plane through `point` with `normal`, at most `max_distance_m`
/// along the ray; nullopt when parallel or behind.
std::optional<Eigen::Vector3d> IntersectPlane(const Ray& ray, const Eigen::Vector3d& point,
                                              const Eigen::Vector3d& normal, double max_distance_m);

/// Resolves the task of one ray. Order: a screen the ray meets -> virtual mouse (unless an object
/// the ray hits lies in front of it); else objects within the tolerance -> target selection;
/// else robot guidance.
/// @throws std::invalid_argument if the options are invalid.
TaskResolution ResolveTask(const Ray& ray_camera, const dataset::Scene& scene,
                           const TaskOptions& options = {});
/// The same into `*out`, reusing its storage: once `out->candidates` has grown to the number of
/// candidates a frame has, no heap allocation per call (object ids of up to 15 characters stay in
/// std::string's own buffer).
void ResolveTask(const Ray& ray_camera, const dataset::Scene& scene, const TaskOptions& options,
                 TaskResolution* out);

}  // namespace pointing::direction
