// SEPO's object selection state machine (seed 000, section II.A and Fig. 3), as pure logic.
//
//   initialisation --(person and face tracked)--> target selection
//   target selection: confirmation = the non-pointing hand rises above its shoulder while the
//     pointing hand is in Point_To  -> selection_confirmed (the selection is held while the hand
//     stays up)
//   held selection --(non-pointing hand lowered below its shoulder)--> tracking
//   tracking --(a new confirmation)--> target selection (selects again)
//   tracking --(the object tracker reports loss: TrackingLost())--> target selection
//
// A confirmation is the moment the conjunction "other hand raised AND pointing hand in Point_To"
// becomes true: a raise without pointing selects nothing, and a hand raised during Move_To selects
// nothing until the pointing hand reaches Point_To (then it confirms, if the hand is still up).
//
// Frame: camera frame (left rectified camera, x right, y down, z forward), metres.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "dataset/types.h"
#include "direction/ray.h"

namespace pointing::sepo {

enum class SelectionState {
  kInitialisation,   ///< Fig. 3 state 1: until the person and the face are tracked
  kTargetSelection,  ///< Fig. 3 state 2: pointing; a confirmation selects the target
  kTracking,         ///< Fig. 3 state 3: the selected object is tracked
};
std::string_view ToString(SelectionState state);

/// What one Step() changed.
enum class SelectionEvent {
  kNone,
  kInitialised,         ///< initialisation -> target selection
  kSelectionConfirmed,  ///< a confirmation: the pointing ray of this frame selects the target
  kTrackingStarted,     ///< the confirming hand came down: track the selected object
  kTrackingLost,        ///< TrackingLost() while tracking: back to target selection
};
std::string_view ToString(SelectionEvent event);

struct SelectionOptions {
  /// The hand counts as raised when its centroid is this far above its shoulder joint, metres.
  /// SEPO: "raises her non-dominant hand over her shoulder" (no number; 5 cm rejects noise of a
  /// stereo tracker, ~3 cm per axis).
  double raise_above_shoulder_m = 0.05;
  /// ... and as lowered when it is below shoulder height + this, metres (SEPO: "lowers her
  /// non-dominant hand below her shoulder"; the gap to raise_above_shoulder_m is hysteresis).
  double lower_above_shoulder_m = 0.0;
  /// Consecutive frames the raise (and, separately, the lowering) must hold before it counts
  /// (1 = at once).
  int min_frames = 2;
  /// Consecutive frames with the head (face) observed that end initialisation (SEPO: the
  /// skeleton tracker's calibration pose; here: the face tracked this long).
  int init_frames = 3;
  /// Up direction in the camera frame (unit): the level camera of the simulator and robot head
  /// has up = -y. For a pitched camera pass the floor normal.
  Eigen::Vector3d up_camera = Eigen::Vector3d(0, -1, 0);
  /// Estimate a missing shoulder from the head (direction::ShoulderOf: 22 cm below the face);
  /// false: a hand without an observed shoulder is never raised.
  bool estimate_shoulder = true;

  bool IsValid(std::string* why = nullptr) const;
};

/// What the state machine sees of one frame.
struct SelectionInput {
  direction::BodyParts parts;
  /// The cascade's phase of the pointing hand (src/hmm).
  dataset::Phase phase = dataset::Phase::kNonGesture;
  /// The pointing hand; kNone: the one farther from its shoulder (direction::ChoosePointingHand).
  dataset::Hand pointing_hand = dataset::Hand::kNone;
};

struct SelectionResult {
  SelectionState state = SelectionState::kInitialisation;
  SelectionEvent event = SelectionEvent::kNone;
  dataset::Hand pointing_hand = dataset::Hand::kNone;  ///< this frame's pointing hand
  dataset::Hand other_hand = dataset::Hand::kNone;     ///< the confirming hand
  /// Height of the other hand above its shoulder, metres (nullopt: hand or shoulder unknown).
  std::optional<double> other_hand_above_shoulder_m;
  bool other_hand_raised = false;  ///< debounced
  bool selection_held = false;     ///< a confirmation is held (the other hand still up)
  std::int64_t selections = 0;     ///< confirmations so far
};

/// Invariant: selection_held implies state == kTargetSelection.
class SelectionStateMachine {
 public:
  /// @throws std::invalid_argument if the options are invalid.
  explicit SelectionStateMachine(const SelectionOptions& options = {});

  /// Feeds one frame (in time order).
  SelectionResult Step(const SelectionInput& input);
  /// The object tracker lost the object: tracking -> target selection (event kTrackingLost);
  /// in any other state nothing changes (event kNone).
  SelectionResult TrackingLost();

  SelectionState state() const { return state_; }
  const SelectionOptions& options() const { return options_; }

 private:
  SelectionResult Result(SelectionEvent event) const;

  SelectionOptions options_;
  SelectionState state_ = SelectionState::kInitialisation;
  int face_frames_ = 0;
  int raised_frames_ = 0;   // consecutive frames above the raise threshold
  int lowered_frames_ = 0;  // consecutive frames below the lower threshold
  bool raised_ = false;     // debounced
  bool armed_ = false;      // previous frame's "raised and pointing" (for the rising edge)
  bool held_ = false;
  std::int64_t selections_ = 0;
  dataset::Hand pointing_hand_ = dataset::Hand::kNone;
  dataset::Hand other_hand_ = dataset::Hand::kNone;
  std::optional<double> above_m_;
};

}  // namespace pointing::sepo
