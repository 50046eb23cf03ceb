// The recording format shared by every tool (docs/dataset-format.md is the normative text).
//
// Positions are metres in the left rectified camera frame (OpenCV axes: x right, y down,
// z forward). std::nullopt means "not observed".
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pointing::dataset {

using OptionalPoint = std::optional<Eigen::Vector3d>;

enum class Phase { kNonGesture = 0, kMoveTo = 1, kPointTo = 2 };
enum class Task { kNone = 0, kTargetSelection = 1, kRobotGuidance = 2, kVirtualMouse = 3 };
enum class Hand { kNone = 0, kLeft = 1, kRight = 2 };
enum class Scale { kNone = 0, kLarge = 1, kSmall = 2 };

/// Names exactly as written in labels.csv (non_gesture, move_to, ...).
std::string_view ToString(Phase phase);
std::string_view ToString(Task task);
std::string_view ToString(Hand hand);
std::string_view ToString(Scale scale);
/// Parse a name; std::nullopt when unknown.
std::optional<Phase> ParsePhase(std::string_view name);
std::optional<Task> ParseTask(std::string_view name);
std::optional<Hand> ParseHand(std::string_view name);
std::optional<Scale> ParseScale(std::string_view name);

/// One row of tracks.csv.
struct TrackRow {
  std::int64_t frame = 0;
  double time_s = 0.0;  ///< capture time, seconds
  OptionalPoint head;   ///< centre of the visible face surface
  OptionalPoint left_hand;
  OptionalPoint right_hand;
  OptionalPoint left_shoulder;  ///< optional columns: joint centres
  OptionalPoint right_shoulder;
  OptionalPoint left_elbow;
  OptionalPoint right_elbow;
};

/// One row of labels.csv.
struct LabelRow {
  std::int64_t frame = 0;
  Phase phase = Phase::kNonGesture;
  Task task = Task::kNone;
  std::string target;          ///< object id of scene.yml, or empty
  OptionalPoint target_point;  ///< 3D point pointed at (object centre, floor or screen point)
  Hand hand = Hand::kNone;
  Scale scale = Scale::kNone;
  std::optional<std::int64_t> gesture;  ///< gesture id within the take (optional column)
};

/// One row of frames.csv. For stereo takes `first`/`second` are left/right; for RGB-D takes
/// colour/depth (depth a 16-bit PNG in millimetres). Paths are relative to the take folder.
struct FrameRow {
  std::int64_t frame = 0;
  double time_s = 0.0;
  std::string first;
  std::string second;
};

struct FrameIndex {
  bool rgbd = false;  ///< columns color,depth instead of left,right
  std::vector<FrameRow> rows;
};

/// meta.yml (every field optional).
struct TakeMeta {
  std::string subject;
  std::optional<double> fps;  ///< nominal frame rate, frames/s
  Hand handedness = Hand::kNone;
  std::optional<double> height_m;
  std::map<std::string, std::string> extra;  ///< other scalar keys (free notes), kept verbatim
};

struct SceneObject {
  enum class Kind { kObject, kScreen };
  std::string id;
  Kind kind = Kind::kObject;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< metres, camera frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();    ///< box extent along x, y, z (axis-aligned)
  /// Screens only: unit normal (towards the viewer) and unit up vector. The cursor (u, v) has
  /// its origin at the top-left corner; u along up x normal, v along -up.
  Eigen::Vector3d normal = Eigen::Vector3d(0, 0, 1);
  Eigen::Vector3d up = Eigen::Vector3d(0, -1, 0);
};

struct CameraPose {
  double height_m = 0.0;   ///< lens above the floor
  double pitch_deg = 0.0;  ///< positive = looking down
};

/// scene.yml.
struct Scene {
  int format_version = 1;
  Eigen::Vector3d floor_point = Eigen::Vector3d(0, 1.3, 0);
  Eigen::Vector3d floor_normal =
      Eigen::Vector3d(0, -1, 0);  ///< unit, pointing up (away from floor)
  std::optional<CameraPose> camera_pose;
  std::vector<SceneObject> objects;

  /// nullptr when no object has this id.
  const SceneObject* Find(std::string_view id) const;
};

/// One take folder, read whole.
struct Take {
  std::filesystem::path dir;
  std::string subject;  ///< meta.subject, else the parent folder's name
  std::string name;     ///< the folder's name
  std::vector<TrackRow> tracks;
  std::optional<std::vector<LabelRow>> labels;  ///< nullopt: unlabelled take
  std::optional<TakeMeta> meta;
  std::optional<FrameIndex> frames;  ///< nullopt: track-level take without images
  std::optional<Scene> scene;        ///< the take's own scene.yml, if any
  bool has_calibration = false;      ///< calibration.yml present (read it with capture)
  bool has_shoulders = false;        ///< optional shoulder columns present in tracks.csv
  bool has_elbows = false;           ///< optional elbow columns present in tracks.csv
};

struct Dataset {
  std::filesystem::path root;
  Scene scene;              ///< the dataset's scene.yml
  std::vector<Take> takes;  ///< sorted by subject, then take name

  /// The scene that applies to a take: its own if it has one, else the dataset's.
  const Scene& SceneOf(const Take& take) const { return take.scene ? *take.scene : scene; }
  /// Sorted unique subject names.
  std::vector<std::string> Subjects() const;
};

}  // namespace pointing::dataset
