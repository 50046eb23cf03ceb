#include "sepo/selection.h"

#include <cmath>
#include <stdexcept>

#include "direction/estimators.h"

namespace pointing::sepo {

using dataset::Hand;
using dataset::Phase;

std::string_view ToString(SelectionState state) {
  switch (state) {
    case SelectionState::kInitialisation:
      return "initialisation";
    case SelectionState::kTargetSelection:
      return "target_selection";
    case SelectionState::kTracking:
      return "tracking";
  }
  return "initialisation";
}

std::string_view ToString(SelectionEvent event) {
  switch (event) {
    case SelectionEvent::kNone:
      return "none";
    case SelectionEvent::kInitialised:
      return "initialised";
    case SelectionEvent::kSelectionConfirmed:
      return "selection_confirmed";
    case SelectionEvent::kTrackingStarted:
      return "tracking";
    case SelectionEvent::kTrackingLost:
      return "tracking_lost";
  }
  return "none";
}

bool SelectionOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(raise_above_shoulder_m) || !std::isfinite(lower_above_shoulder_m))
    return fail("raise/lower thresholds must be finite");
  if (lower_above_shoulder_m > raise_above_shoulder_m)
    return fail("lower_above_shoulder_m must be <= raise_above_shoulder_m (hysteresis)");
  if (min_frames < 1) return fail("min_frames must be >= 1");
  if (init_frames < 1) return fail("init_frames must be >= 1");
  if (!up_camera.allFinite() || std::abs(up_camera.norm() - 1.0) > 1e-6)
    return fail("up_camera must be a unit vector");
  return true;
}

SelectionStateMachine::SelectionStateMachine(const SelectionOptions& options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("SelectionOptions: " + why);
}

SelectionResult SelectionStateMachine::Result(SelectionEvent event) const {
  SelectionResult r;
  r.state = state_;
  r.event = event;
  r.pointing_hand = pointing_hand_;
  r.other_hand = other_hand_;
  r.other_hand_above_shoulder_m = above_m_;
  r.other_hand_raised = raised_;
  r.selection_held = held_;
  r.selections = selections_;
  return r;
}

SelectionResult SelectionStateMachine::Step(const SelectionInput& input) {
  const direction::BodyParts& parts = input.parts;
  if (state_ == SelectionState::kInitialisation) {
    face_frames_ = parts.head ? face_frames_ + 1 : 0;
    if (face_frames_ < options_.init_frames) return Result(SelectionEvent::kNone);
    state_ = SelectionState::kTargetSelection;
    return Result(SelectionEvent::kInitialised);
  }

  // The hands keep their roles while a confirmation is held, so the raised hand cannot become
  // the "pointing" hand by being the more extended one.
  if (!held_) {
    direction::EstimatorOptions estimator;
    estimator.estimate_shoulder = options_.estimate_shoulder;
    pointing_hand_ = input.pointing_hand != Hand::kNone
                         ? input.pointing_hand
                         : direction::ChoosePointingHand(parts, estimator);
    other_hand_ = pointing_hand_ == Hand::kLeft    ? Hand::kRight
                  : pointing_hand_ == Hand::kRight ? Hand::kLeft
                                                   : Hand::kNone;
  }

  above_m_.reset();
  if (other_hand_ != Hand::kNone) {
    direction::EstimatorOptions estimator;
    estimator.estimate_shoulder = options_.estimate_shoulder;
    const auto& hand = parts.Hand(other_hand_);
    const auto shoulder = direction::ShoulderOf(parts, other_hand_, estimator);
    if (hand && shoulder) above_m_ = (*hand - *shoulder).dot(options_.up_camera);
  }
  // Debounce: a missing hand neither raises nor lowers (the raised hand is often lost for a
  // frame or two next to the face).
  if (above_m_) {
    raised_frames_ = *above_m_ > options_.raise_above_shoulder_m ? raised_frames_ + 1 : 0;
    lowered_frames_ = *above_m_ < options_.lower_above_shoulder_m ? lowered_frames_ + 1 : 0;
    if (!raised_ && raised_frames_ >= options_.min_frames) raised_ = true;
    if (raised_ && lowered_frames_ >= options_.min_frames) raised_ = false;
  }

  const bool armed = raised_ && input.phase == Phase::kPointTo && pointing_hand_ != Hand::kNone;
  const bool rising = armed && !armed_;
  armed_ = armed;

  if (held_ && !raised_) {
    held_ = false;
    state_ = SelectionState::kTracking;
    return Result(SelectionEvent::kTrackingStarted);
  }
  if (rising && !held_) {
    held_ = true;
    ++selections_;
    state_ = SelectionState::kTargetSelection;
    return Result(SelectionEvent::kSelectionConfirmed);
  }
  return Result(SelectionEvent::kNone);
}

SelectionResult SelectionStateMachine::TrackingLost() {
  if (state_ != SelectionState::kTracking) return Result(SelectionEvent::kNone);
  state_ = SelectionState::kTargetSelection;
  return Result(SelectionEvent::kTrackingLost);
}

}  // namespace pointing::sepo
