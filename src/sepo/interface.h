// SEPO's selection interface per frame (seed 000, Fig. 2 blocks 5-8): the selection state
// machine (selection.h) on the tracked body, the 3D hit point of the pointing ray in the depth
// cloud at a confirmation (direction/hit_point.h, eq. 1-2), and the CamShift tracker of the
// selected object (object_tracker.h) from the confirmation on. One Step() per frame; what
// happened comes back as events: selection_confirmed, tracking (each frame of the tracking
// state), tracking_lost.
//
// Frame: camera frame (left rectified camera, x right, y down, z forward), metres.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "direction/hit_point.h"
#include "direction/ray.h"
#include "sepo/object_tracker.h"
#include "sepo/selection.h"

namespace pointing::sepo {

struct SepoOptions {
  SelectionOptions selection;
  ObjectTrackerOptions tracker;
  direction::HitPointOptions hit;
  /// The hit-point cloud takes every n-th pixel of the depth image in both directions (2 at
  /// 320x240: 19,200 points; the 3 cm spheres still hold several points at 4 m).
  int cloud_stride_px = 2;

  bool IsValid(std::string* why = nullptr) const;
};

enum class SepoEventType { kSelectionConfirmed, kTracking, kTrackingLost };
std::string_view ToString(SepoEventType type);

struct SepoEvent {
  SepoEventType type = SepoEventType::kSelectionConfirmed;
  std::int64_t frame = 0;
  double time_s = 0.0;
  std::int64_t selection = 0;  ///< 1, 2, ...: which confirmation this event belongs to
  /// selection_confirmed: the hit point (nullopt: the ray met no depth); tracking: the tracked
  /// object's 3D point; tracking_lost: the last tracked point, if any.
  std::optional<Eigen::Vector3d> p_camera;
  std::optional<direction::Ray> ray_camera;     ///< selection_confirmed: the confirmed ray
  TrackStatus status = TrackStatus::kTracking;  ///< tracking_lost: why
};

/// One JSON object per event (docs/events.md): points and rays in the camera frame and, with
/// X_robot_camera, also in the robot frame.
nlohmann::json ToJson(const SepoEvent& event,
                      const std::optional<Eigen::Isometry3d>& X_robot_camera = std::nullopt);

/// What the interface sees of one frame.
struct SepoFrame {
  std::int64_t frame = 0;
  double time_s = 0.0;
  SelectionInput body;                       ///< tracked parts, cascade phase, pointing hand
  std::optional<direction::Ray> ray_camera;  ///< this frame's pointing ray
  /// The left image and depth (or the right image: SGBM then runs on the whole frame at a
  /// confirmation and on a band around the tracked window otherwise). An empty left image
  /// means no tracking this frame (a confirmation then has no hit point).
  TrackerImages images;
};

struct SepoOutput {
  SelectionResult selection;
  std::optional<TrackResult> track;        ///< when the tracker ran this frame
  std::optional<direction::HitPoint> hit;  ///< at a confirmation
  std::vector<SepoEvent> events;           ///< in order
};

class SepoInterface {
 public:
  /// @throws std::invalid_argument if the options or the geometry are invalid.
  SepoInterface(const StereoGeometry& camera, const SepoOptions& options = {});
  ~SepoInterface();
  SepoInterface(SepoInterface&&) noexcept;
  SepoInterface& operator=(SepoInterface&&) noexcept;

  /// Feeds one frame (in time order). @throws std::invalid_argument on images of the wrong
  /// type or size (ObjectTracker's contract).
  SepoOutput Step(const SepoFrame& frame);

  SelectionState state() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// SEPO's hit point from a depth image (CV_32FC1, z metres, NaN/<= 0 unknown): the cloud of every
/// `stride`-th pixel, swept along the ray (direction::FindHitPoint). nullopt: no hit.
std::optional<direction::HitPoint> HitPointFromDepth(const cv::Mat& depth_m,
                                                     const StereoGeometry& camera,
                                                     const direction::Ray& ray,
                                                     const direction::HitPointOptions& options = {},
                                                     int stride_px = 2);

}  // namespace pointing::sepo
