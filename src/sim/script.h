// What one person does during one take, in continuous time: where they stand and walk, what
// their arms do, and the gestures with their phases. A script is drawn from a seed once and is
// then sampled at any frame rate, so --fps changes the sampling only, never the people or gestures.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dataset/types.h"
#include "sim/person.h"
#include "sim/world.h"

namespace pointing::sim {

/// Timings of the gesture phases and the non-gesture activity between gestures (seconds).
struct MotionOptions {
  double min_move_s = 0.3;  ///< issue 3: Move_To lasts 0.3-0.8 s
  double max_move_s = 0.8;
  double min_hold_s = 0.5;  ///< issue 3: Point_To held 0.5-2 s
  double max_hold_s = 2.0;
  double min_mouse_hold_s = 1.5;  ///< virtual mouse: the cursor travels while the hand points
  double max_mouse_hold_s = 3.0;
  double min_return_s = 0.4;  ///< the hand going back to rest (labelled non_gesture)
  double max_return_s = 1.0;
  double min_gap_s = 1.0;  ///< marker sessions: non-gesture time between gestures
  double max_gap_s = 3.0;
  double min_cascade_gap_s = 1.5;  ///< cascade takes: non-gesture time between gestures
  double max_cascade_gap_s = 5.0;
  double idle_action_probability = 0.35;  ///< gap holds scratching, waving, hand on chest ...
  double walk_probability = 0.6;          ///< cascade takes: walk to a new place before a gesture
  double min_walk_speed_mps = 0.6;
  double max_walk_speed_mps = 1.1;
  double large_fraction = 0.7;  ///< cascade takes: share of large gestures
};

/// One pointing gesture.
struct GestureSpec {
  std::int64_t id = 0;
  dataset::Task task = dataset::Task::kTargetSelection;
  dataset::Scale scale = dataset::Scale::kLarge;
  dataset::Hand hand = dataset::Hand::kRight;
  std::string target_id;         ///< scene object id; empty for robot guidance
  Eigen::Vector3d target_start;  ///< camera frame; the cursor's start for the virtual mouse
  Eigen::Vector3d target_end;    ///< equals target_start unless the cursor moves
  /// Marker sessions: the hemisphere direction (h, v) in degrees, body frame of the pointing
  /// shoulder (see docs/simulation.md).
  std::optional<Eigen::Vector2d> direction_hv_deg;
  double move_start_s = 0, hold_start_s = 0, hold_end_s = 0, return_end_s = 0;

  /// The point pointed at, at time t (the cursor moves during the hold).
  Eigen::Vector3d TargetAt(double time_s) const;
};

/// kCross, kReachOut and kCoverFace are the fault scenarios' postures (MakeFaultTake): both hands
/// across the chest (they pass each other), the arm stretched out sideways, the palm in front of
/// the face.
enum class ArmMode { kRest, kClasp, kChest, kScratch, kWave, kAim, kCross, kReachOut, kCoverFace };

/// Over [t0, t1) the arm moves (minimum-jerk) from the pose of `from` to the pose of `to`;
/// from == to holds a pose.
struct ArmSegment {
  double t0 = 0, t1 = 0;
  ArmMode from = ArmMode::kRest, to = ArmMode::kRest;
  int gesture = -1;  ///< index into TakeScript::gestures for kAim
};

/// Over [t0, t1) the body goes (minimum-jerk) from one floor place and yaw to another.
struct BodySegment {
  double t0 = 0, t1 = 0;
  Eigen::Vector2d from_xz, to_xz;
  double from_yaw_deg = 0, to_yaw_deg = 0;
  double distance_before_m = 0;  ///< walked before t0 (for the gait phase)
};

enum class Session { kMarkersLarge, kMarkersSmall, kMarkersTest, kCascade };
std::string_view ToString(Session session);

/// Runtime-fault takes (issue 9): a cascade take with fault episodes between its gestures.
enum class Scenario {
  kNone,          ///< plain cascade take
  kCrossing,      ///< both hands cross in front of the body
  kLeaveView,     ///< the whole person walks out of the view and back; a hand leaves the view
  kTwoPeople,     ///< a second person (never pointing) walks and idles behind the first
  kNoPerson,      ///< nobody in the room for the whole take
  kFaceCovered,   ///< a palm held in front of the face
  kDepthMissing,  ///< a region of both images textureless (black, or a blank background)
};
std::string_view ToString(Scenario scenario);
/// "crossing", "leave_view", ... @throws std::invalid_argument listing the names otherwise.
Scenario ParseScenario(std::string_view name);

/// One fault episode of a take (faults.csv): its kind and its time span.
struct FaultEpisode {
  std::string kind;  ///< crossing, leave_view, hand_out_of_view, face_covered, depth_black, ...
  double start_s = 0, end_s = 0;
};

/// Over [t0, t1) a rectangle of both images (fractions of width and height) has no texture.
struct BlankRegion {
  double t0 = 0, t1 = 0;
  double u0 = 0, v0 = 0, u1 = 1, v1 = 1;  ///< image fractions, u0 < u1, v0 < v1
  /// true: only the room behind the person is blanked (a white wall); false: everything
  /// (a covered or saturated part of the lens), the person included.
  bool background_only = false;
  int grey = 0;  ///< the flat grey level, 0..255
};

struct TakeScript {
  std::string name;
  Session session = Session::kCascade;
  Subject subject;
  double duration_s = 0;
  std::vector<BodySegment> body;
  std::array<std::vector<ArmSegment>, 2> arms;  ///< [0] left, [1] right
  std::vector<GestureSpec> gestures;
  dataset::Scene scene;          ///< objects the labels name (default scene + this take's markers)
  bool own_scene = false;        ///< write scene as the take's scene.yml
  std::array<double, 6> sway{};  ///< idle sway phases (rad)
  Scenario scenario = Scenario::kNone;
  bool person_present = true;          ///< false: nobody in the images, no tracks, no truth
  std::vector<TakeScript> bystanders;  ///< other people, never pointing (not in tracks/truth)
  std::vector<FaultEpisode> faults;    ///< faults.csv
  std::vector<BlankRegion> blanks;     ///< textureless image regions (kDepthMissing)
};

/// A marker for the marker sessions: hemisphere direction and scale.
struct MarkerSpec {
  double h_deg = 90, v_deg = 90;
  dataset::Scale scale = dataset::Scale::kLarge;
};
/// The paper's marker protocol: the 101 hemisphere states for large gestures (20 deg steps plus
/// the 90 deg lines), 37 of them for small gestures, and the test markers (horizontal sweep at
/// 10 deg steps for large and 20 deg steps for small gestures).
std::vector<MarkerSpec> MarkerDirections(Session session);
/// Unit pointing direction for hemisphere angles, in body axes (right, up, forward):
/// h = 0 the person's right, 90 forward, 180 left; v = 0 straight down, 90 level, 180 up.
Eigen::Vector3d HemisphereDirection(double h_deg, double v_deg);

/// Builds a marker-session take: the subject stands at home and points at each marker in order.
TakeScript MakeMarkerTake(const World& world, const Subject& subject, Session session,
                          std::uint64_t seed, const MotionOptions& options = {});
/// Builds a cascade take: `gestures` gestures at objects, floor points and the TV, walking
/// between them. The first three gestures cover the three tasks (in random order).
TakeScript MakeCascadeTake(const World& world, const Subject& subject, const std::string& name,
                           int gestures, std::uint64_t seed, const MotionOptions& options = {});

/// A fault take: a cascade take of `gestures` gestures (same generator as MakeCascadeTake) with
/// fault episodes of `scenario` before each gesture after the first (kNoPerson: an empty room
/// for 15 s; kTwoPeople: a bystander for the whole take). Fault timings come from their own
/// generator derived from `seed`.
TakeScript MakeFaultTake(const World& world, const Subject& subject, const std::string& name,
                         Scenario scenario, int gestures, std::uint64_t seed,
                         const MotionOptions& options = {});

/// The pose at time t.
BodyPose EvaluatePose(const TakeScript& script, double time_s);
/// The ground-truth label at time t (frame number filled in by the caller).
dataset::LabelRow EvaluateLabel(const TakeScript& script, double time_s);

}  // namespace pointing::sim
