// Transitions of SEPO's selection state machine (seed 000, Fig. 3).
#include "sepo/selection.h"

#include <gtest/gtest.h>

#include <vector>

namespace pointing::sepo {
namespace {

using dataset::Hand;
using dataset::Phase;

// A person 2.5 m in front of the camera, facing it: right shoulder at camera -x, y down.
struct Pose {
  bool face = true;
  bool left_raised = false;  // the left (non-pointing) hand above its shoulder
  bool left_seen = true;
};

SelectionInput Frame(const Pose& pose, Phase phase, Hand pointing = Hand::kRight) {
  SelectionInput in;
  const Eigen::Vector3d head(0, -0.35, 2.5);
  if (pose.face) in.parts.head = head;
  in.parts.right_shoulder = Eigen::Vector3d(-0.19, -0.12, 2.58);
  in.parts.left_shoulder = Eigen::Vector3d(0.19, -0.12, 2.58);
  // Pointing hand: stretched forward-right at shoulder height.
  in.parts.right_hand = Eigen::Vector3d(-0.45, -0.15, 2.0);
  if (pose.left_seen) {
    in.parts.left_hand = pose.left_raised ? Eigen::Vector3d(0.45, -0.55, 2.5)   // 43 cm up
                                          : Eigen::Vector3d(0.22, 0.45, 2.55);  // hanging
  }
  in.phase = phase;
  in.pointing_hand = pointing;
  return in;
}

// Runs frames and returns the events, one per frame.
std::vector<SelectionEvent> Feed(SelectionStateMachine& sm, const std::vector<SelectionInput>& in) {
  std::vector<SelectionEvent> events;
  for (const auto& f : in) events.push_back(sm.Step(f).event);
  return events;
}

int Count(const std::vector<SelectionEvent>& events, SelectionEvent e) {
  int n = 0;
  for (auto x : events) n += x == e;
  return n;
}

SelectionOptions Fast() {
  SelectionOptions o;
  o.min_frames = 1;
  o.init_frames = 2;
  return o;
}

TEST(SelectionStateMachine, StaysInInitialisationUntilTheFaceIsTracked) {
  SelectionStateMachine sm(Fast());
  Pose no_face;
  no_face.face = false;
  no_face.left_raised = true;
  // Without a face even a raise while pointing does nothing.
  for (int k = 0; k < 5; ++k) {
    const auto r = sm.Step(Frame(no_face, Phase::kPointTo));
    EXPECT_EQ(r.state, SelectionState::kInitialisation);
    EXPECT_EQ(r.event, SelectionEvent::kNone);
  }
  EXPECT_EQ(sm.Step(Frame({}, Phase::kNonGesture)).event, SelectionEvent::kNone);  // 1 frame
  const auto r = sm.Step(Frame({}, Phase::kNonGesture));                           // 2 frames
  EXPECT_EQ(r.event, SelectionEvent::kInitialised);
  EXPECT_EQ(r.state, SelectionState::kTargetSelection);
}

TEST(SelectionStateMachine, FaceMustBeTrackedOnConsecutiveFrames) {
  SelectionOptions o = Fast();
  o.init_frames = 3;
  SelectionStateMachine sm(o);
  Pose no_face;
  no_face.face = false;
  Feed(sm, {Frame({}, Phase::kNonGesture), Frame({}, Phase::kNonGesture),
            Frame(no_face, Phase::kNonGesture), Frame({}, Phase::kNonGesture)});
  EXPECT_EQ(sm.state(), SelectionState::kInitialisation);
  Feed(sm, {Frame({}, Phase::kNonGesture), Frame({}, Phase::kNonGesture)});
  EXPECT_EQ(sm.state(), SelectionState::kTargetSelection);
}

TEST(SelectionStateMachine, RaiseWhilePointingConfirmsAndLoweringStartsTracking) {
  SelectionStateMachine sm(Fast());
  Feed(sm, {Frame({}, Phase::kNonGesture), Frame({}, Phase::kNonGesture)});
  Pose up;
  up.left_raised = true;
  EXPECT_EQ(sm.Step(Frame({}, Phase::kMoveTo)).event, SelectionEvent::kNone);
  EXPECT_EQ(sm.Step(Frame({}, Phase::kPointTo)).event, SelectionEvent::kNone);
  const auto confirmed = sm.Step(Frame(up, Phase::kPointTo));
  EXPECT_EQ(confirmed.event, SelectionEvent::kSelectionConfirmed);
  EXPECT_EQ(confirmed.state, SelectionState::kTargetSelection);
  EXPECT_EQ(confirmed.pointing_hand, Hand::kRight);
  EXPECT_EQ(confirmed.other_hand, Hand::kLeft);
  EXPECT_TRUE(confirmed.selection_held);
  ASSERT_TRUE(confirmed.other_hand_above_shoulder_m);
  EXPECT_NEAR(*confirmed.other_hand_above_shoulder_m, 0.43, 1e-9);
  // Held: more raised frames, and the end of pointing, change nothing.
  EXPECT_EQ(sm.Step(Frame(up, Phase::kPointTo)).event, SelectionEvent::kNone);
  EXPECT_EQ(sm.Step(Frame(up, Phase::kNonGesture)).event, SelectionEvent::kNone);
  const auto tracking = sm.Step(Frame({}, Phase::kNonGesture));
  EXPECT_EQ(tracking.event, SelectionEvent::kTrackingStarted);
  EXPECT_EQ(tracking.state, SelectionState::kTracking);
  EXPECT_FALSE(tracking.selection_held);
  EXPECT_EQ(tracking.selections, 1);
  // Tracking persists while nothing happens.
  for (int k = 0; k < 3; ++k)
    EXPECT_EQ(sm.Step(Frame({}, Phase::kNonGesture)).event, SelectionEvent::kNone);
  EXPECT_EQ(sm.state(), SelectionState::kTracking);
}

TEST(SelectionStateMachine, RaiseWithoutPointingSelectsNothing) {
  SelectionStateMachine sm(Fast());
  Feed(sm, {Frame({}, Phase::kNonGesture), Frame({}, Phase::kNonGesture)});
  Pose up;
  up.left_raised = true;
  const auto events = Feed(sm, {Frame(up, Phase::kNonGesture), Frame(up, Phase::kNonGesture),
                                Frame({}, Phase::kNonGesture), Frame(up, Phase::kNonGesture),
                                Frame({}, Phase::kNonGesture)});
  EXPECT_EQ(Count(events, SelectionEvent::kSelectionConfirmed), 0);
  EXPECT_EQ(Count(events, SelectionEvent::kTrackingStarted), 0);
  EXPECT_EQ(sm.state(), SelectionState::kTargetSelection);
}

TEST(SelectionStateMachine, RaiseDuringMoveToSelectsOnlyWhenPointToBegins) {
  SelectionStateMachine sm(Fast());
  Feed(sm, {Frame({}, Phase::kNonGesture), Frame({}, Phase::kNonGesture)});
  Pose up;
  up.left_raised = true;
  const auto during_move =
      Feed(sm, {Frame(up, Phase::kMoveTo), Frame(up, Phase::kMoveTo), Frame(up, Phase::kMoveTo)});
  EXPECT_EQ(Count(during_move, SelectionEvent::kSelectionConfirmed), 0);
  EXPECT_EQ(sm.Step(Frame(up, Phase::kPointTo)).event, SelectionEvent::kSelectionConfirmed);
}

TEST(SelectionStateMachine, RaiseDuringMoveToLoweredBeforePointToSelectsNothing) {
  SelectionStateMachine sm(Fast());
  Feed(sm, {Frame({}, Phase::kNonGesture), Frame({}, Phase::kNonGesture)});
  Pose up;
  up.left_raised = true;
  const auto events = Feed(sm, {Frame(up, Phase::kMoveTo), Frame({}, Phase::kMoveTo),
                                Frame({}, Phase::kPointTo), Frame({}, Phase::kPointTo)});
  EXPECT_EQ(Count(events, SelectionEvent::kSelectionConfirmed), 0);
}

TEST(SelectionStateMachine, NewConfirmationWhileTrackingSelectsAgain) {
  SelectionStateMachine sm(Fast());
  Pose up;
  up.left_raised = true;
  Feed(sm, {Frame({}, Phase::kNonGesture), Frame({}, Phase::kNonGesture),
            Frame(up, Phase::kPointTo), Frame({}, Phase::kNonGesture)});
  ASSERT_EQ(sm.state(), SelectionState::kTracking);
  EXPECT_EQ(sm.Step(Frame({}, Phase::kPointTo)).event, SelectionEvent::kNone);
  const auto again = sm.Step(Frame(up, Phase::kPointTo));
  EXPECT_EQ(again.event, SelectionEvent::kSelectionConfirmed);
  EXPECT_EQ(again.state, SelectionState::kTargetSelection);
  EXPECT_EQ(again.selections, 2);
  EXPECT_EQ(sm.Step(Frame({}, Phase::kPointTo)).event, SelectionEvent::kTrackingStarted);
}

TEST(SelectionStateMachine, TrackingLostReturnsToSelectionOnlyWhenTracking) {
  SelectionStateMachine sm(Fast());
  EXPECT_EQ(sm.TrackingLost().event, SelectionEvent::kNone);  // initialisation
  EXPECT_EQ(sm.state(), SelectionState::kInitialisation);
  Pose up;
  up.left_raised = true;
  Feed(sm, {Frame({}, Phase::kNonGesture), Frame({}, Phase::kNonGesture)});
  EXPECT_EQ(sm.TrackingLost().event, SelectionEvent::kNone);  // target selection
  Feed(sm, {Frame(up, Phase::kPointTo)});
  EXPECT_EQ(sm.TrackingLost().event, SelectionEvent::kNone);  // held selection
  EXPECT_EQ(sm.state(), SelectionState::kTargetSelection);
  Feed(sm, {Frame({}, Phase::kNonGesture)});
  ASSERT_EQ(sm.state(), SelectionState::kTracking);
  const auto lost = sm.TrackingLost();
  EXPECT_EQ(lost.event, SelectionEvent::kTrackingLost);
  EXPECT_EQ(lost.state, SelectionState::kTargetSelection);
  // A new confirmation after the loss selects again.
  EXPECT_EQ(sm.Step(Frame(up, Phase::kPointTo)).event, SelectionEvent::kSelectionConfirmed);
}

TEST(SelectionStateMachine, DebounceNeedsConsecutiveFrames) {
  SelectionOptions o = Fast();
  o.min_frames = 3;
  SelectionStateMachine sm(o);
  Pose up;
  up.left_raised = true;
  Feed(sm, {Frame({}, Phase::kNonGesture), Frame({}, Phase::kNonGesture)});
  // Two raised frames, one down, two raised: never three in a row.
  const auto flicker =
      Feed(sm, {Frame(up, Phase::kPointTo), Frame(up, Phase::kPointTo), Frame({}, Phase::kPointTo),
                Frame(up, Phase::kPointTo), Frame(up, Phase::kPointTo)});
  EXPECT_EQ(Count(flicker, SelectionEvent::kSelectionConfirmed), 0);
  EXPECT_EQ(sm.Step(Frame(up, Phase::kPointTo)).event, SelectionEvent::kSelectionConfirmed);
}

TEST(SelectionStateMachine, MissingHandNeitherRaisesNorLowers) {
  SelectionStateMachine sm(Fast());
  Pose up;
  up.left_raised = true;
  Pose unseen;
  unseen.left_seen = false;
  Feed(sm,
       {Frame({}, Phase::kNonGesture), Frame({}, Phase::kNonGesture), Frame(up, Phase::kPointTo)});
  // The raised hand lost for a few frames (next to the face): the selection stays held.
  const auto events = Feed(sm, {Frame(unseen, Phase::kPointTo), Frame(unseen, Phase::kPointTo)});
  EXPECT_EQ(Count(events, SelectionEvent::kTrackingStarted), 0);
  EXPECT_EQ(sm.Step(Frame({}, Phase::kPointTo)).event, SelectionEvent::kTrackingStarted);
}

TEST(SelectionStateMachine, EstimatesTheShoulderFromTheHeadWhenNotObserved) {
  SelectionStateMachine sm(Fast());
  auto strip = [](SelectionInput in) {
    in.parts.left_shoulder.reset();
    in.parts.right_shoulder.reset();
    return in;
  };
  Pose up;
  up.left_raised = true;
  Feed(sm, {strip(Frame({}, Phase::kNonGesture)), strip(Frame({}, Phase::kNonGesture))});
  const auto r = sm.Step(strip(Frame(up, Phase::kPointTo)));
  EXPECT_EQ(r.event, SelectionEvent::kSelectionConfirmed);
  // direction::ShoulderOf puts the shoulder 22 cm below the face: hand y -0.55 vs -0.13.
  ASSERT_TRUE(r.other_hand_above_shoulder_m);
  EXPECT_NEAR(*r.other_hand_above_shoulder_m, 0.42, 1e-9);

  SelectionOptions no_estimate = Fast();
  no_estimate.estimate_shoulder = false;
  SelectionStateMachine strict(no_estimate);
  const auto events =
      Feed(strict, {strip(Frame({}, Phase::kNonGesture)), strip(Frame({}, Phase::kNonGesture)),
                    strip(Frame(up, Phase::kPointTo))});
  EXPECT_EQ(Count(events, SelectionEvent::kSelectionConfirmed), 0);
}

TEST(SelectionStateMachine, ThePointingHandIsChosenWhenNotGiven) {
  SelectionStateMachine sm(Fast());
  Pose up;
  up.left_raised = true;
  Feed(sm,
       {Frame({}, Phase::kNonGesture, Hand::kNone), Frame({}, Phase::kNonGesture, Hand::kNone)});
  // The right hand (55 cm from its shoulder) is more extended than the hanging left one.
  const auto r = sm.Step(Frame({}, Phase::kPointTo, Hand::kNone));
  EXPECT_EQ(r.pointing_hand, Hand::kRight);
  EXPECT_EQ(r.other_hand, Hand::kLeft);
}

TEST(SelectionOptions, RejectsBadValues) {
  SelectionOptions o;
  EXPECT_TRUE(o.IsValid());
  o.lower_above_shoulder_m = 0.1;  // above the raise threshold
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("hysteresis"), std::string::npos);
  o = {};
  o.min_frames = 0;
  EXPECT_FALSE(o.IsValid());
  o = {};
  o.up_camera = Eigen::Vector3d(0, -2, 0);
  EXPECT_FALSE(o.IsValid());
  EXPECT_THROW(SelectionStateMachine{o}, std::invalid_argument);
}

}  // namespace
}  // namespace pointing::sepo
