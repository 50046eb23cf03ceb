// The events of `pointing-robot` (docs/events.md is the schema) and the per-gesture logic that
// turns per-frame phase + task resolution into them.
//
// A gesture starts when the phase leaves non_gesture and ends when it returns to it. Per gesture:
// at most one decision, either `target_selected` (the same target resolved on every Point_To frame
// for `stable_s` and `stable_frames`) or `guidance` (robot guidance on every Point_To frame for as
// long); `cursor` on every Move_To / Point_To frame whose ray meets a screen; `phase` on each
// change.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "dataset/types.h"
#include "direction/ray.h"
#include "direction/task.h"

namespace pointing::pipeline {

struct PhaseEvent {
  dataset::Phase phase = dataset::Phase::kNonGesture;
  dataset::Phase previous = dataset::Phase::kNonGesture;
};

struct TargetSelectedEvent {
  std::string target;       ///< object id of scene.yml
  double confidence = 0.0;  ///< 0..1, mean of TaskResolution::confidence over the stable window
  double angle_deg = 0.0;   ///< angular distance of the ray to the target's box on the last frame
  direction::Ray ray_camera;
};

struct GuidanceEvent {
  /// Mean floor point over the stable window, camera frame; nullopt: the ray does not meet the
  /// floor, `direction_camera` is the guidance.
  std::optional<Eigen::Vector3d> floor_point_camera;
  Eigen::Vector3d direction_camera = Eigen::Vector3d::UnitZ();  ///< mean unit direction
  direction::Ray ray_camera;
};

struct CursorEvent {
  direction::CursorHit cursor;
};

struct Event {
  std::int64_t frame = 0;
  double time_s = 0.0;
  std::int64_t gesture = 0;  ///< 1, 2, ... within the run; 0 before the first gesture
  std::variant<PhaseEvent, TargetSelectedEvent, GuidanceEvent, CursorEvent> body;

  /// "phase", "target_selected", "guidance" or "cursor".
  std::string_view type() const;
};

/// One JSON object (docs/events.md). Coordinates are given in the camera frame and, when
/// `X_robot_camera` is set, also in the robot frame (REP-103).
nlohmann::json ToJson(const Event& event,
                      const std::optional<Eigen::Isometry3d>& X_robot_camera = std::nullopt);

/// What the generator sees of one frame.
struct FrameState {
  std::int64_t frame = 0;
  double time_s = 0.0;
  dataset::Phase phase = dataset::Phase::kNonGesture;
  std::optional<direction::Ray> ray_camera;       ///< nullopt: no direction this frame
  std::optional<direction::TaskResolution> task;  ///< resolved from ray_camera
};

struct EventGeneratorOptions {
  /// A target or a guidance must hold this long in Point_To before it is emitted, seconds
  /// (the paper's 5-frame window at 10 frames/s is 0.5 s; a decision needs less).
  double stable_s = 0.2;
  /// ... and on at least this many consecutive Point_To frames.
  int stable_frames = 3;
  /// Emit cursor events during Move_To too (paper 5.1: the virtual mouse uses both phases).
  bool cursor_in_move_to = true;
  /// false: a gesture that has moved the cursor in Point_To is a virtual-mouse gesture to its
  /// end, and when its ray slides off the screen it emits neither guidance nor a target (the
  /// person moved past the edge; the robot must not drive there). true: each Point_To frame off
  /// the screen is resolved on its own, as the per-frame rule of task resolution.
  bool decide_after_cursor = false;
  /// A floor point nearer than this to the person (TaskResolution::floor_reach_m, along the floor
  /// from the ray's origin) is no guidance: the robot cannot be sent onto the person's own feet,
  /// and a hand hanging at rest aims there. Such a frame breaks the stable window like a frame
  /// without a ray. Metres (a standing person's footprint, about 0.3 m, plus room for the robot);
  /// 0 = off. docs/events.md.
  double min_guidance_reach_m = 0.5;

  bool IsValid(std::string* why = nullptr) const;
};

/// Counts of emitted events, by type.
struct EventCounts {
  std::int64_t phase = 0;
  std::int64_t target_selected = 0;
  std::int64_t guidance = 0;
  std::int64_t cursor = 0;
  std::int64_t gestures = 0;
  std::int64_t frames = 0;
};

/// Events one Update can emit: a phase change, a decision (target_selected or guidance) and a
/// cursor.
inline constexpr std::size_t kMaxEventsPerFrame = 3;

class EventGenerator {
 public:
  /// @throws std::invalid_argument if the options are invalid.
  explicit EventGenerator(const EventGeneratorOptions& options = {});

  /// Feeds one frame (frames in time order) and returns the events it causes, in order:
  /// phase, then target_selected / guidance, then cursor.
  /// @throws std::invalid_argument if time_s decreases.
  std::vector<Event> Update(const FrameState& state);
  /// The same without a FrameState copy: `ray_camera` / `task` may be null (no direction this
  /// frame); the events are appended to `*out`. Allocates nothing once `out` has room for
  /// kMaxEventsPerFrame more (ids of up to 15 characters stay in std::string's own buffer).
  void Update(std::int64_t frame, double time_s, dataset::Phase phase,
              const direction::Ray* ray_camera, const direction::TaskResolution* task,
              std::vector<Event>* out);

  const EventCounts& counts() const { return counts_; }
  std::int64_t gesture() const { return gesture_; }
  dataset::Phase phase() const { return phase_; }

 private:
  void ResetWindow();

  EventGeneratorOptions options_;
  EventCounts counts_;
  dataset::Phase phase_ = dataset::Phase::kNonGesture;
  std::int64_t gesture_ = 0;
  bool decided_ = false;         // target_selected or guidance already emitted in this gesture
  bool cursor_gesture_ = false;  // a cursor event in Point_To in this gesture
  std::optional<double> last_time_s_;

  // The current stable window of Point_To frames.
  enum class WindowKind { kNone, kTarget, kFloor, kDirection };
  WindowKind window_kind_ = WindowKind::kNone;
  std::string window_target_;
  double window_start_s_ = 0.0;
  int window_frames_ = 0;
  double window_confidence_sum_ = 0.0;
  Eigen::Vector3d window_sum_ = Eigen::Vector3d::Zero();
};

}  // namespace pointing::pipeline
