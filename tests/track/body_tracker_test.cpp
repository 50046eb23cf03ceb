#include "track/body_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <tuple>
#include <utility>

#include <spdlog/spdlog.h>

#include "synthetic_scene.h"

namespace pointing::track {
namespace {

using testing::FacePhoto;
using testing::MakeFrame;
using testing::Pose;

detect::StereoCamera Camera640() { return {800.0, 319.5, 239.5, 0.09, 640, 480}; }

FrameInput Input(const testing::SceneFrame& f, std::int64_t frame) {
  FrameInput in;
  in.frame = frame;
  in.time_s = frame / 30.0;
  in.left = f.left;
  in.right = f.right;
  return in;
}

Pose Resting() {
  Pose pose;
  pose.head = Eigen::Vector3d(0.0, -0.3, 2.5);
  pose.left_hand = Eigen::Vector3d(0.28, 0.30, 2.35);
  pose.right_hand = Eigen::Vector3d(-0.28, 0.30, 2.35);
  return pose;
}

double Error(const PartState& part, const std::optional<Eigen::Vector3d>& truth) {
  if (!part.observed() || !truth) return std::numeric_limits<double>::infinity();
  return (part.p_camera - *truth).norm();
}

/// POINTING_TEST_VERBOSE: one line per frame, each hand's status, error (m) and confidence.
void PrintHands(int frame, const BodyState& state, const Pose& truth) {
  std::printf("%d L %s %.3f (c %.2f) R %s %.3f (c %.2f)\n", frame,
              ToString(state.left_hand.status).data(), Error(state.left_hand, truth.left_hand),
              state.left_hand.confidence, ToString(state.right_hand.status).data(),
              Error(state.right_hand, truth.right_hand), state.right_hand.confidence);
}

/// Paints a w x h metre box at depth c.z() centred on c into a Camera640 millimetre depth image.
void PaintBox(cv::Mat* depth_mm, const Eigen::Vector3d& c, double w, double h) {
  const Eigen::Vector2d uv = Camera640().Project(c);
  const int pw = static_cast<int>(800 * w / c.z()), ph = static_cast<int>(800 * h / c.z());
  const cv::Rect r(static_cast<int>(uv.x() - pw / 2.0), static_cast<int>(uv.y() - ph / 2.0), pw,
                   ph);
  (*depth_mm)(r & cv::Rect(0, 0, 640, 480)).setTo(static_cast<int>(std::lround(1000 * c.z())));
}

/// The RGB-D input (Camera640, frame number and time at 30 frames/s from `i`) of `frame` whose
/// trunk is a plane 0.1 m behind the head turned by yaw_rad about the vertical (its camera +x
/// side farther away for yaw_rad > 0), 0.46 m wide, from 0.1 to 1.3 m below the head; the head
/// and the hands are boxes at their depths, the wall is at 4.5 m.
FrameInput TurnedTrunkInput(const testing::SceneFrame& frame, double yaw_rad, std::int64_t i) {
  const detect::StereoCamera camera = Camera640();
  const Pose& t = frame.truth;
  cv::Mat depth_mm(480, 640, CV_16UC1, cv::Scalar(4500));
  const double z0 = t.head.z() + 0.1, slope = std::tan(yaw_rad);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const double k = (u + 0.5 - camera.cx) / camera.focal_px;
      const double z = (z0 - slope * t.head.x()) / (1.0 - slope * k);  // the plane on this ray
      const Eigen::Vector3d p = camera.Backproject(u + 0.5, v + 0.5, z);
      if (std::abs(p.x() - t.head.x()) < 0.23 && p.y() > t.head.y() + 0.1 &&
          p.y() < t.head.y() + 1.3) {
        depth_mm.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::lround(1000 * z));
      }
    }
  }
  PaintBox(&depth_mm, t.head, 0.24, 0.24);
  PaintBox(&depth_mm, *t.left_hand, 0.08, 0.10);
  PaintBox(&depth_mm, *t.right_hand, 0.08, 0.10);
  FrameInput in;
  in.frame = i;
  in.time_s = i / 30.0;
  in.left = frame.left;
  in.depth_mm = depth_mm;
  return in;
}

class BodyTrackerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    photo_ = testing::LoadFacePhoto();
    ASSERT_FALSE(photo_.face.empty()) << "data/faces/astronaut.png missing";
  }
  FacePhoto photo_;
};

TEST_F(BodyTrackerTest, DetectsThenTracksAStandingPerson) {
  BodyTracker tracker(Camera640());
  for (int i = 0; i < 15; ++i) {
    const auto frame = MakeFrame(Camera640(), photo_, Resting(), i + 1);
    const BodyState state = tracker.Process(Input(frame, i));
    ASSERT_TRUE(state.head.observed()) << "frame " << i;
    EXPECT_EQ(state.head.status, i == 0 ? PartStatus::kDetected : PartStatus::kTracked);
    EXPECT_LT(Error(state.head, frame.truth.head), 0.05) << "frame " << i;
    EXPECT_LT(Error(state.left_hand, frame.truth.left_hand), 0.05) << "frame " << i;
    EXPECT_LT(Error(state.right_hand, frame.truth.right_hand), 0.05) << "frame " << i;
    ASSERT_TRUE(state.left_shoulder && state.right_shoulder);
    // Facing the camera: the left shoulder is on +x, below the face.
    EXPECT_GT(state.left_shoulder->x(), state.head.p_camera.x());
    EXPECT_LT(state.right_shoulder->x(), state.head.p_camera.x());
    EXPECT_GT(state.left_shoulder->y(), state.head.p_camera.y());
  }
  EXPECT_EQ(tracker.summary().full_detections, 1);
  EXPECT_EQ(tracker.summary().face_viola_jones, 1);
}

TEST_F(BodyTrackerTest, ReportedShouldersHangJointDropBelowTheFace) {
  // The pair's centre is ShoulderOptions::joint_drop_m below the tracked face and depth_offset_m
  // behind it, whatever the trunk's turn; drop_m (the regions' shoulder line) does not move it.
  for (const auto& [joint_drop_m, drop_m] :
       {std::pair{0.185, 0.24}, std::pair{0.30, 0.24}, std::pair{0.185, 0.20}}) {
    BodyTrackerOptions options;
    options.shoulders.joint_drop_m = joint_drop_m;
    options.shoulders.drop_m = drop_m;
    BodyTracker tracker(Camera640(), options);
    for (int i = 0; i < 3; ++i) {
      const BodyState state =
          tracker.Process(Input(MakeFrame(Camera640(), photo_, Resting(), i + 1), i));
      ASSERT_TRUE(state.head.observed() && state.left_shoulder && state.right_shoulder);
      const Eigen::Vector3d centre = 0.5 * (*state.left_shoulder + *state.right_shoulder);
      const Eigen::Vector3d expected =
          state.head.p_camera +
          Eigen::Vector3d(0.0, joint_drop_m, options.shoulders.depth_offset_m);
      EXPECT_LT((centre - expected).norm(), 1e-12) << joint_drop_m << " " << drop_m;
    }
  }
}

TEST_F(BodyTrackerTest, HandsCrossingInDepthKeepTheirSides) {
  BodyTracker tracker(Camera640());
  const int n = 40;
  int worst_frame = -1, both_observed = 0;
  double worst = 0.0;
  for (int i = 0; i < n; ++i) {
    // The left hand sweeps from +x to -x 0.15 m in front of the right hand, which sweeps back.
    const double s = std::clamp((i - 5) / 25.0, 0.0, 1.0);
    Pose pose = Resting();
    pose.left_hand = Eigen::Vector3d(0.28 - 0.56 * s, 0.15, 2.2);
    pose.right_hand = Eigen::Vector3d(-0.28 + 0.56 * s, 0.18, 2.35);
    const auto frame = MakeFrame(Camera640(), photo_, pose, i + 1);
    const BodyState state = tracker.Process(Input(frame, i));
    // A hand fully hidden behind the other may be "not observed"; an observed hand must be
    // the right one (a swap would put it ~0.3 m off once the hands are apart again).
    double e = 0.0;
    if (state.left_hand.observed()) e = std::max(e, Error(state.left_hand, frame.truth.left_hand));
    if (state.right_hand.observed())
      e = std::max(e, Error(state.right_hand, frame.truth.right_hand));
    both_observed += state.left_hand.observed() && state.right_hand.observed();
    if (e > worst) worst = e, worst_frame = i;
    if (std::getenv("POINTING_TEST_VERBOSE")) {
      PrintHands(i, state, frame.truth);
    }
  }
  EXPECT_LT(worst, 0.08) << "worst frame " << worst_frame;
  EXPECT_GE(both_observed, n - 4);
}

// Resting, the left hand still (0.30, 0.30, 2.42: less than front_of_face_m in front of the face)
// and the right hand sweeping over to it in frames 10-13; from frame 14 on the right hand is out
// of view until the caller places it.
Pose RightHandSweepsToTheLeft(int i) {
  Pose pose = Resting();
  pose.left_hand = Eigen::Vector3d(0.30, 0.30, 2.42);
  if (i >= 10 && i < 14) {
    const double s = (i - 9) / 4.0;
    pose.right_hand = Eigen::Vector3d(-0.28 + 0.31 * s, 0.30 - 0.02 * s, 2.35 - 0.05 * s);
  } else if (i >= 14) {
    pose.right_hand.reset();
  }
  return pose;
}

// The right hand sweeps over to the left one, which hangs still, and is lost there when it jumps
// up in front of the face, pointing across the body (as the simulator's people do at a target on
// their left). That makes the identities ambiguous.
struct AcrossTheBody {
  int right_reported = 0, left_reported = 0, right_wrong = 0, left_wrong = 0;
  BodyTrackerSummary summary;
};
constexpr int kAcrossFrames = 45, kAcrossHoldFrom = 22;

AcrossTheBody PointAcrossTheBody(const FacePhoto& photo, const BodyTrackerOptions& options) {
  // POINTING_TEST_VERBOSE=2: the tracker's debug log too.
  const char* verbose = std::getenv("POINTING_TEST_VERBOSE");
  if (verbose && std::string_view(verbose) == "2") spdlog::set_level(spdlog::level::debug);
  BodyTracker tracker(Camera640(), options);
  AcrossTheBody out;
  for (int i = 0; i < kAcrossFrames; ++i) {
    Pose pose = RightHandSweepsToTheLeft(i);
    if (i >= 14) pose.right_hand = Eigen::Vector3d(0.24, -0.18, 2.15);
    const auto frame = MakeFrame(Camera640(), photo, pose, i + 1);
    const BodyState state = tracker.Process(Input(frame, i));
    if (verbose) {
      PrintHands(i, state, frame.truth);
    }
    if (i < kAcrossHoldFrom) continue;
    if (state.right_hand.observed()) {
      ++out.right_reported;
      out.right_wrong += Error(state.right_hand, frame.truth.right_hand) >= 0.08;
    }
    if (state.left_hand.observed()) {
      ++out.left_reported;
      out.left_wrong += Error(state.left_hand, frame.truth.left_hand) >= 0.05;
    }
  }
  out.summary = tracker.summary();
  return out;
}

// The still hand on its own side settles the ambiguity, so both hands are reported, each on its
// own hand, while the other points.
TEST_F(BodyTrackerTest, HandPointingAcrossTheBodyBesideAStillHandIsReported) {
  const AcrossTheBody r = PointAcrossTheBody(photo_, {});
  ASSERT_GE(r.summary.ambiguities, 1) << "the scene no longer makes the hands ambiguous";
  EXPECT_EQ(r.summary.identity_swaps, 0);
  EXPECT_GE(r.right_reported, kAcrossFrames - kAcrossHoldFrom - 3);
  EXPECT_GE(r.left_reported, kAcrossFrames - kAcrossHoldFrom - 3);
  EXPECT_EQ(r.right_wrong, 0);
  EXPECT_EQ(r.left_wrong, 0);
}

// steady_hand_m <= 0 is the rule before it: the raised hand keeps both unreported.
TEST_F(BodyTrackerTest, WithoutTheStillHandRuleAPointingHandKeepsBothUnreported) {
  BodyTrackerOptions options;
  options.redetection.steady_hand_m = 0.0;
  const AcrossTheBody r = PointAcrossTheBody(photo_, options);
  ASSERT_GE(r.summary.ambiguities, 1);
  EXPECT_EQ(r.right_reported, 0);
  EXPECT_EQ(r.left_reported, 0);
}

// The right hand has moved over to rest by the left one, on the person's left, when the left
// hand jumps up in front of the face: a still hand on the wrong side settles nothing (it may be a
// false blob as well as the other hand), so no track is swapped and no hand is reported as the
// other.
TEST_F(BodyTrackerTest, StillHandOnTheOtherSideSwapsNothing) {
  BodyTracker tracker(Camera640());
  int wrong = 0;
  for (int i = 0; i < 50; ++i) {
    Pose pose = Resting();
    const double s = std::clamp((i - 5) / 15.0, 0.0, 1.0);
    pose.right_hand = Eigen::Vector3d(-0.28 + 0.36 * s, 0.30, 2.42);
    pose.left_hand = Eigen::Vector3d(0.30, 0.30, 2.42);
    if (i >= 28) pose.left_hand = Eigen::Vector3d(-0.20, -0.18, 2.15);
    const auto frame = MakeFrame(Camera640(), photo_, pose, i + 1);
    const BodyState state = tracker.Process(Input(frame, i));
    wrong += state.left_hand.observed() && Error(state.left_hand, frame.truth.left_hand) > 0.1 &&
             (state.left_hand.p_camera - *frame.truth.right_hand).norm() < 0.1;
    wrong += state.right_hand.observed() && Error(state.right_hand, frame.truth.right_hand) > 0.1 &&
             (state.right_hand.p_camera - *frame.truth.left_hand).norm() < 0.1;
    if (std::getenv("POINTING_TEST_VERBOSE")) {
      PrintHands(i, state, frame.truth);
    }
  }
  ASSERT_GE(tracker.summary().ambiguities, 1) << "the scene no longer makes the hands ambiguous";
  EXPECT_EQ(tracker.summary().identity_swaps, 0);
  EXPECT_EQ(wrong, 0);
}

// The left hand leaves the view for good. Long after its memory is gone (memory_frames, 10) the
// right hand, resting 0.26 m from where the left was last seen, leaves the view too and comes back
// raised in front of the face, 0.15 m to the person's right: too near the middle for the side
// rules to settle an ambiguity. Where a forgotten hand was says nothing of which hand a blob is,
// so its loss makes no ambiguity and the raised hand is reported as the right one.
TEST_F(BodyTrackerTest, AHandLostNearAForgottenOneMakesNoAmbiguity) {
  BodyTracker tracker(Camera640());
  int reported = 0, wrong = 0;
  for (int i = 0; i < 70; ++i) {
    Pose pose = Resting();
    if (i >= 5) pose.left_hand.reset();
    const double s = std::clamp((i - 10) / 15.0, 0.0, 1.0);
    pose.right_hand = Eigen::Vector3d(-0.28 + 0.30 * s, 0.30, 2.35);
    if (i >= 40) pose.right_hand.reset();
    if (i >= 50) pose.right_hand = Eigen::Vector3d(-0.15, -0.10, 2.0);
    const auto frame = MakeFrame(Camera640(), photo_, pose, i + 1);
    const BodyState state = tracker.Process(Input(frame, i));
    if (std::getenv("POINTING_TEST_VERBOSE")) PrintHands(i, state, frame.truth);
    if (i < 50) continue;
    reported += Error(state.right_hand, frame.truth.right_hand) < 0.05;
    wrong +=
        state.left_hand.observed() ||
        (state.right_hand.observed() && Error(state.right_hand, frame.truth.right_hand) >= 0.05);
  }
  EXPECT_EQ(tracker.summary().ambiguities, 0);
  EXPECT_GE(reported, 15);
  EXPECT_EQ(wrong, 0);
}

// The left hand moves over onto the right one and rests in front of it, 2 cm nearer the camera,
// then goes back to its side. Two trackers on one hand cannot be told apart by repulsion: the one
// named for the other side gives up, so once the hands part each is reported on its own hand.
TEST_F(BodyTrackerTest, HandTrackersMergedOnOneHandPartAgain) {
  BodyTracker tracker(Camera640());
  const Pose rest = Resting();
  const Eigen::Vector3d on_right = *rest.right_hand + Eigen::Vector3d(0.0, 0.0, -0.02);
  int left_ok = 0, right_ok = 0, wrong = 0;
  for (int i = 0; i < 70; ++i) {
    Pose pose = rest;
    const double s = std::clamp((i - 10) / 10.0, 0.0, 1.0) - std::clamp((i - 35) / 10.0, 0.0, 1.0);
    pose.left_hand = (1.0 - s) * *rest.left_hand + s * on_right;
    const auto frame = MakeFrame(Camera640(), photo_, pose, i + 1);
    const BodyState state = tracker.Process(Input(frame, i));
    if (std::getenv("POINTING_TEST_VERBOSE")) PrintHands(i, state, frame.truth);
    if (i < 55) continue;
    left_ok += Error(state.left_hand, frame.truth.left_hand) < 0.05;
    right_ok += Error(state.right_hand, frame.truth.right_hand) < 0.05;
    wrong += state.left_hand.observed() && Error(state.left_hand, frame.truth.left_hand) >= 0.05;
    wrong += state.right_hand.observed() && Error(state.right_hand, frame.truth.right_hand) >= 0.05;
  }
  EXPECT_GE(left_ok, 10);
  EXPECT_GE(right_ok, 10);
  EXPECT_EQ(wrong, 0);
}

// The right hand sweeps over to the left one, which makes the identities ambiguous, and leaves
// the view; the left hand then rises 0.45 m to the person's left of the face and 0.35 m in front
// of it. No hand reaching across the body gets that far, so the raised hand is the left one
// (HandRedetectionOptions::raised_side_m) once the right one is forgotten.
struct RaisedFarSide {
  int left_reported = 0, left_wrong = 0;
  BodyTrackerSummary summary;
};
RaisedFarSide RaiseFarToTheSide(const FacePhoto& photo, const BodyTrackerOptions& options) {
  BodyTracker tracker(Camera640(), options);
  RaisedFarSide out;
  for (int i = 0; i < 50; ++i) {
    Pose pose = RightHandSweepsToTheLeft(i);
    if (i >= 16) pose.left_hand = Eigen::Vector3d(0.45, -0.18, 2.15);
    const auto frame = MakeFrame(Camera640(), photo, pose, i + 1);
    const BodyState state = tracker.Process(Input(frame, i));
    if (std::getenv("POINTING_TEST_VERBOSE")) PrintHands(i, state, frame.truth);
    if (i < 16) continue;
    if (state.left_hand.observed()) {
      ++out.left_reported;
      out.left_wrong += Error(state.left_hand, frame.truth.left_hand) >= 0.08;
    }
    out.left_wrong += state.right_hand.observed();
  }
  out.summary = tracker.summary();
  return out;
}

TEST_F(BodyTrackerTest, AHandRaisedFarToOneSideSettlesTheAmbiguity) {
  BodyTrackerOptions options;
  options.redetection.steady_hand_m = 0.0;  // the still-hand rule would settle it otherwise
  const RaisedFarSide with = RaiseFarToTheSide(photo_, options);
  ASSERT_GE(with.summary.ambiguities, 1) << "the scene no longer makes the hands ambiguous";
  EXPECT_GE(with.left_reported, 20);
  EXPECT_EQ(with.left_wrong, 0);
  options.redetection.raised_side_m = 0.0;
  const RaisedFarSide without = RaiseFarToTheSide(photo_, options);
  ASSERT_GE(without.summary.ambiguities, 1);
  EXPECT_EQ(without.left_reported, 0);
}

// A wrong start: the right hand rests on the person's left (say on the left hip) while the left
// one is out of view, so the first detection names it the left hand (the paper's side rule). It
// goes back to its own side, followed by the "left" track, and from frame 14 the left hand is in
// view on its side. The "left" track then rests on the wrong side while the right one was never
// tracked; with other_side_prior > 0 the free right track takes the left hand, and both rest on
// the wrong sides (HandRedetectionOptions::wrong_side_frames).
struct WrongStart {
  int named_right = 0, named_wrong = 0;  // from frame 25 on
  BodyTrackerSummary summary;
};
WrongStart StartOnTheWrongSide(const FacePhoto& photo, const BodyTrackerOptions& options) {
  BodyTracker tracker(Camera640(), options);
  WrongStart out;
  for (int i = 0; i < 40; ++i) {
    Pose pose = Resting();
    const double s = std::clamp((i - 3) / 8.0, 0.0, 1.0);
    // Both less than front_of_face_m in front of the face: resting.
    pose.right_hand = Eigen::Vector3d(0.22 - 0.50 * s, 0.30, 2.42);
    pose.left_hand = Eigen::Vector3d(0.30, 0.30, 2.42);
    if (i < 14) pose.left_hand.reset();
    const auto frame = MakeFrame(Camera640(), photo, pose, i + 1);
    const BodyState state = tracker.Process(Input(frame, i));
    if (std::getenv("POINTING_TEST_VERBOSE")) PrintHands(i, state, frame.truth);
    if (i < 25) continue;
    for (const auto& [part, own, other] :
         {std::tuple{&state.left_hand, frame.truth.left_hand, frame.truth.right_hand},
          std::tuple{&state.right_hand, frame.truth.right_hand, frame.truth.left_hand}}) {
      if (!part->observed()) continue;
      out.named_right += Error(*part, own) < 0.08;
      out.named_wrong += Error(*part, other) < 0.08;
    }
  }
  out.summary = tracker.summary();
  return out;
}

TEST_F(BodyTrackerTest, HandsRestingOnTheWrongSidesAreSwapped) {
  BodyTrackerOptions options;
  for (const double other_side_prior : {0.0, 0.5}) {
    options.redetection.other_side_prior = other_side_prior;
    const WrongStart with = StartOnTheWrongSide(photo_, options);
    EXPECT_GE(with.summary.identity_swaps, 1) << other_side_prior;
    EXPECT_GE(with.named_right, 20) << other_side_prior;  // of 30 (15 frames, two hands)
    EXPECT_EQ(with.named_wrong, 0) << other_side_prior;
  }
  options.redetection.wrong_side_frames = 0;
  const WrongStart without = StartOnTheWrongSide(photo_, options);
  EXPECT_EQ(without.summary.identity_swaps, 0);
  EXPECT_GE(without.named_wrong, 20) << "the scene no longer starts on the wrong side";
}

// A still hand counts only while it keeps its track: here the face is covered while the hands
// are ambiguous, so full detection drops every part, and meanwhile the hands change places (the
// left one rises in front of the face, the right one comes to rest where the left one was). The
// resting hand found again by the left track's anchor is the right hand, so it settles nothing,
// and no hand is reported as the other.
TEST_F(BodyTrackerTest, AHandFoundAgainAfterTheFaceWasLostIsNotAStillHand) {
  BodyTracker tracker(Camera640());
  int wrong = 0, covered_frames = 0;
  for (int i = 0; i < 45; ++i) {
    Pose pose = RightHandSweepsToTheLeft(i);  // lost beside the left hand: ambiguous
    const bool covered = i >= 16 && i < 26;
    if (i >= 18) {
      pose.left_hand = Eigen::Vector3d(-0.20, -0.18, 2.15);
      pose.right_hand = Eigen::Vector3d(0.30, 0.30, 2.42);
    }
    auto frame = MakeFrame(Camera640(), photo_, pose, i + 1);
    if (covered) {  // a flat patch over the face in both views: no face, no depth there
      const Eigen::Vector2d uv = Camera640().Project(pose.head);
      const cv::Rect face(static_cast<int>(uv.x()) - 60, static_cast<int>(uv.y()) - 70, 120, 140);
      frame.left(face).setTo(cv::Scalar(90, 90, 90));
      frame.right(face - cv::Point(29, 0)).setTo(cv::Scalar(90, 90, 90));  // 800 * 0.09 / 2.5
    }
    const BodyState state = tracker.Process(Input(frame, i));
    covered_frames += covered && !state.head.observed();
    const auto near = [](const PartState& part, const std::optional<Eigen::Vector3d>& p) {
      return part.observed() && p && (part.p_camera - *p).norm() < 0.1;
    };
    wrong += near(state.left_hand, frame.truth.right_hand);
    wrong += near(state.right_hand, frame.truth.left_hand);
    if (std::getenv("POINTING_TEST_VERBOSE")) {
      PrintHands(i, state, frame.truth);
    }
  }
  ASSERT_GE(tracker.summary().ambiguities, 1) << "the scene no longer makes the hands ambiguous";
  ASSERT_GE(covered_frames, 3) << "the face was not lost under the patch";
  EXPECT_EQ(wrong, 0);
}

// Hands raised in front of the face hide it from the cascade: Algorithm 1's guess (the
// upper-most part of the person) then lies on the hands, nearer the camera than the person.
// With HandRedetectionOptions::fallback_face_front_m that guess is dropped and the head is never
// reported on the hands; with 0 the test's scene does put it there (the guard of the test).
TEST_F(BodyTrackerTest, AGuessedFaceOnHandsRaisedInFrontOfTheFaceIsDropped) {
  const detect::StereoCamera camera = Camera640();
  for (const double front_m : {0.25, 0.0}) {
    BodyTrackerOptions options;
    options.redetection.fallback_face_front_m = front_m;
    BodyTracker tracker(camera, options);
    int on_hand = 0, covered_frames = 0;
    for (int i = 0; i < 30; ++i) {
      Pose pose = Resting();
      const bool covered = i >= 10 && i < 25;
      if (covered) {  // both hands raised in front of the face, 0.4 m nearer the camera
        pose.left_hand = Eigen::Vector3d(0.05, -0.40, 2.1);
        pose.right_hand = Eigen::Vector3d(-0.05, -0.40, 2.1);
      }
      auto frame = MakeFrame(camera, photo_, pose, i + 1);
      if (covered) {  // the rest of the face flat grey in both views: the cascade finds nothing
        const Eigen::Vector2d uv = camera.Project(frame.truth.head);
        const cv::Rect face_l(static_cast<int>(uv.x()) - 60, static_cast<int>(uv.y()) - 70, 120,
                              140);
        const int face_d = static_cast<int>(std::lround(camera.DisparityPx(frame.truth.head.z())));
        const int hand_d =
            static_cast<int>(std::lround(camera.DisparityPx(frame.truth.left_hand->z())));
        cv::Mat hand_r = cv::Mat::zeros(frame.skin.size(), CV_8UC1);  // the hand in the right view
        frame.skin(cv::Rect(hand_d, 0, 640 - hand_d, 480))
            .copyTo(hand_r(cv::Rect(0, 0, 640 - hand_d, 480)));
        const cv::Rect face_r = face_l - cv::Point(face_d, 0);
        frame.left(face_l).setTo(cv::Scalar(90, 90, 90), frame.skin(face_l) == 0);
        frame.right(face_r).setTo(cv::Scalar(90, 90, 90), hand_r(face_r) == 0);
      }
      const BodyState state = tracker.Process(Input(frame, i));
      if (covered) {
        ++covered_frames;
        on_hand +=
            state.head.observed() && (state.head.p_camera - *frame.truth.left_hand).norm() < 0.15;
      }
      if (std::getenv("POINTING_TEST_VERBOSE")) {
        std::printf("front %.2f frame %d head %s %.3f (%.2f %.2f %.2f)\n", front_m, i,
                    ToString(state.head.status).data(), Error(state.head, frame.truth.head),
                    state.head.p_camera.x(), state.head.p_camera.y(), state.head.p_camera.z());
      }
    }
    ASSERT_EQ(covered_frames, 15);
    if (front_m > 0.0) {
      EXPECT_EQ(on_hand, 0);
    } else {
      EXPECT_GE(on_hand, 3) << "the scene no longer puts the guessed face on the hands";
    }
  }
}

// From frame 10 the face is turned upside down (the cascade no longer finds it) and its chroma
// moved by (+14, -10) (Cr, Cb): the tracked face is lost and Algorithm 1's guess finds it
// again. With HandRedetectionOptions::fallback_keeps_cascade_skin the guess leaves the skin model
// of the cascade face as it was; with false it refits it (the guard of the test).
TEST_F(BodyTrackerTest, AGuessedFaceKeepsTheCascadeFacesSkinModel) {
  const detect::StereoCamera camera = Camera640();
  for (const bool keep : {true, false}) {
    BodyTrackerOptions options;
    options.redetection.fallback_keeps_cascade_skin = keep;
    BodyTracker tracker(camera, options);
    Eigen::Vector2d cascade_mean = Eigen::Vector2d::Zero();
    for (int i = 0; i < 30; ++i) {
      auto frame = MakeFrame(camera, photo_, Resting(), i + 1);
      if (i >= 10) {
        const Eigen::Vector2d uv = camera.Project(frame.truth.head);
        const cv::Rect face_l(static_cast<int>(uv.x()) - 60, static_cast<int>(uv.y()) - 70, 120,
                              140);
        const int d = static_cast<int>(std::lround(camera.DisparityPx(frame.truth.head.z())));
        for (auto [image, box] :
             {std::pair{&frame.left, face_l}, std::pair{&frame.right, face_l - cv::Point(d, 0)}}) {
          cv::Mat roi = (*image)(box), ycrcb;
          cv::flip(roi.clone(), roi, 0);
          cv::cvtColor(roi, ycrcb, cv::COLOR_BGR2YCrCb);
          cv::add(ycrcb, cv::Scalar(0, 14, 0), ycrcb);
          cv::subtract(ycrcb, cv::Scalar(0, 0, 10), ycrcb);
          cv::cvtColor(ycrcb, roi, cv::COLOR_YCrCb2BGR);
        }
      }
      tracker.Process(Input(frame, i));
      if (i == 9) {
        ASSERT_TRUE(tracker.skin_model().has_value());
        ASSERT_EQ(tracker.summary().face_viola_jones, 1);
        cascade_mean = tracker.skin_model()->mean();
      }
    }
    ASSERT_GE(tracker.summary().face_fallback, 1) << "the scene no longer makes a guessed face";
    const double moved = (tracker.skin_model()->mean() - cascade_mean).norm();
    if (keep) {
      EXPECT_EQ(moved, 0.0);
    } else {
      EXPECT_GT(moved, 5.0) << "the guessed face no longer refits the model";
    }
  }
}

TEST_F(BodyTrackerTest, RecoversAfterAHandLeavesTheView) {
  BodyTracker tracker(Camera640());
  int returned_at = -1, recovered_at = -1;
  for (int i = 0; i < 45; ++i) {
    Pose pose = Resting();
    const bool out = i >= 10 && i < 20;
    if (out) pose.right_hand.reset();  // out of the view
    const auto frame = MakeFrame(Camera640(), photo_, pose, i + 1);
    const BodyState state = tracker.Process(Input(frame, i));
    EXPECT_TRUE(state.head.observed());
    if (out && i >= 12) {
      EXPECT_FALSE(state.right_hand.observed())
          << "frame " << i << " at " << state.right_hand.p_camera.transpose();
    }
    if (i == 20) returned_at = i;
    if (returned_at >= 0 && recovered_at < 0 &&
        Error(state.right_hand, frame.truth.right_hand) < 0.05) {
      recovered_at = i;
    }
    EXPECT_LT(Error(state.left_hand, frame.truth.left_hand), 0.05) << "frame " << i;
  }
  ASSERT_GE(recovered_at, 0);
  EXPECT_LE(recovered_at - returned_at, 10);
}

// A skin blob carried 1.4 m from the shoulders towards the camera is followed by the hand's
// filter, but no hand reaches that far: with HandRedetectionOptions::max_tracked_reach_m the hand
// is lost and not reported; with 0 it stays on the blob.
TEST_F(BodyTrackerTest, AHandTrackedOutOfReachIsLost) {
  const Pose rest = Resting();
  const Eigen::Vector3d far(-0.28, 0.0, 1.1);  // 1.4-1.5 m from either shoulder
  for (const double max_reach_m : {1.3, 0.0}) {
    BodyTrackerOptions options;
    options.redetection.max_tracked_reach_m = max_reach_m;
    BodyTracker tracker(Camera640(), options);
    BodyState state;
    Pose pose = rest;
    for (int i = 0; i < 40; ++i) {
      const double s = std::clamp((i - 5) / 25.0, 0.0, 1.0);  // frames 5-30 carry it away
      pose.right_hand = (1.0 - s) * *rest.right_hand + s * far;
      state = tracker.Process(Input(MakeFrame(Camera640(), photo_, pose, i + 1), i));
      if (std::getenv("POINTING_TEST_VERBOSE")) PrintHands(i, state, pose);
    }
    EXPECT_LT(Error(state.left_hand, pose.left_hand), 0.05) << "reach " << max_reach_m;
    if (max_reach_m > 0.0) {
      EXPECT_FALSE(state.right_hand.observed()) << state.right_hand.p_camera.transpose();
      EXPECT_GE(tracker.summary().failures, 1);
    } else {
      EXPECT_LT(Error(state.right_hand, pose.right_hand), 0.1);
    }
  }
}

TEST_F(BodyTrackerTest, RgbdDepthImageGivesTheSameTracks) {
  BodyTracker tracker(Camera640());
  for (int i = 0; i < 5; ++i) {
    const auto frame = MakeFrame(Camera640(), photo_, Resting(), i + 1);
    // Depth image of the painted layers: rendered by a stereo-free route, the skin/face/torso
    // depths.
    cv::Mat depth_mm(480, 640, CV_16UC1, cv::Scalar(4500));
    const auto paint = [&](const Eigen::Vector3d& c, double w, double h) {
      PaintBox(&depth_mm, c, w, h);
    };
    const Pose& t = frame.truth;
    paint(Eigen::Vector3d(t.head.x(), t.head.y() + 0.7,
                          testing::SnapDepth(Camera640(), t.head.z() + 0.1)),
          0.46, 1.2);
    paint(t.head, 0.24, 0.24);
    for (const auto* hand : {&t.left_hand, &t.right_hand}) {  // arms as in MakeFrame
      const double side = hand == &t.left_hand ? 1.0 : -1.0;
      const Eigen::Vector3d shoulder = t.head + Eigen::Vector3d(side * 0.18, 0.25, 0.10);
      const Eigen::Vector3d wrist = **hand + Eigen::Vector3d(0.0, -0.06, 0.02);
      for (int k = 0; k <= 10; ++k) paint(shoulder + (wrist - shoulder) * (k / 10.0), 0.06, 0.06);
    }
    paint(*t.left_hand, 0.08, 0.10);
    paint(*t.right_hand, 0.08, 0.10);
    FrameInput in;
    in.frame = i;
    in.left = frame.left;
    in.depth_mm = depth_mm;
    const BodyState state = tracker.Process(in);
    EXPECT_LT(Error(state.head, t.head), 0.05);
    EXPECT_LT(Error(state.left_hand, t.left_hand), 0.05);
    EXPECT_LT(Error(state.right_hand, t.right_hand), 0.05);
  }
}

TEST_F(BodyTrackerTest, TorsoTurnTurnsTheShoulderLine) {
  // RGB-D frames whose trunk is a plane turned by 25 deg about the vertical (its camera +x side
  // farther away): with TorsoOptions::enabled the shoulder line follows it, without it stays
  // square to the camera's axis.
  const double yaw = 25.0 * M_PI / 180.0;
  for (const bool enabled : {false, true}) {
    BodyTrackerOptions options;
    options.torso.enabled = enabled;
    BodyTracker tracker(Camera640(), options);
    BodyState state;
    for (int i = 0; i < 5; ++i) {
      state = tracker.Process(
          TurnedTrunkInput(MakeFrame(Camera640(), photo_, Resting(), i + 1), yaw, i));
    }
    ASSERT_TRUE(state.left_shoulder && state.right_shoulder) << "enabled " << enabled;
    const Eigen::Vector3d line = *state.left_shoulder - *state.right_shoulder;
    const double turn_deg = std::atan2(line.z(), line.x()) * 180.0 / M_PI;
    EXPECT_NEAR(turn_deg, enabled ? 25.0 : 0.0, 3.0) << "enabled " << enabled;
  }
}

TEST_F(BodyTrackerTest, TorsoTurnIsHeldWhileAHandIsRaised) {
  // The trunk is turned 25 deg while both hands rest; then the right hand rises in front of the
  // chest and the trunk's depths read -15 deg (what an arm across the band does to the fit, the
  // sample's gesture 2). With TorsoOptions::max_hold_s the shoulder line keeps the 25 deg of
  // before; with 0 it follows the spoilt fit.
  const detect::StereoCamera camera = Camera640();
  const Pose rest = Resting();
  Pose raised = rest;
  raised.right_hand = rest.head + Eigen::Vector3d(-0.25, 0.12, -0.35);
  for (const double hold_s : {5.0, 0.0}) {
    BodyTrackerOptions options;
    options.torso.enabled = true;
    options.torso.max_hold_s = hold_s;
    BodyTracker tracker(camera, options);
    const auto input = [&](int i) {
      // Frames 0-5 at rest, 6-9 the hand rising, 10-13 raised; the trunk reads -15 deg from 6 on.
      const double s = std::clamp((i - 5) / 4.0, 0.0, 1.0);
      Pose pose = rest;
      pose.right_hand = (1.0 - s) * *rest.right_hand + s * *raised.right_hand;
      const double yaw = (i <= 5 ? 25.0 : -15.0) * M_PI / 180.0;
      return TurnedTrunkInput(MakeFrame(camera, photo_, pose, i + 1), yaw, i);
    };
    for (int i = 0; i < 13; ++i) tracker.Process(input(i));
    const BodyState state = tracker.Process(input(13));
    ASSERT_TRUE(state.right_hand.observed()) << "hold " << hold_s;
    EXPECT_LT((state.right_hand.p_camera - *raised.right_hand).norm(), 0.08) << "hold " << hold_s;
    ASSERT_TRUE(state.left_shoulder && state.right_shoulder) << "hold " << hold_s;
    const Eigen::Vector3d line = *state.left_shoulder - *state.right_shoulder;
    const double turn_deg = std::atan2(line.z(), line.x()) * 180.0 / M_PI;
    if (hold_s > 0.0) {
      EXPECT_NEAR(turn_deg, 25.0, 3.0);
    } else {
      EXPECT_LT(turn_deg, 10.0);  // 8 frames at 30 frames/s towards -15 with tau 0.3 s
    }
  }
}

TEST_F(BodyTrackerTest, NoPersonMissingDepthAndNoiseGiveNotObserved) {
  BodyTracker tracker(Camera640());
  cv::Mat grey(480, 640, CV_8UC3, cv::Scalar(100, 100, 100));
  cv::Mat noise(480, 640, CV_8UC3);
  cv::RNG(3).fill(noise, cv::RNG::UNIFORM, 0, 255);
  cv::Mat zeros(480, 640, CV_16UC1, cv::Scalar(0));
  FrameInput a;
  a.left = grey, a.right = grey;
  FrameInput b;
  b.left = noise, b.right = noise.clone();
  FrameInput c;
  c.left = noise, c.depth_mm = zeros;
  for (const FrameInput* in : {&a, &b, &c}) {
    const BodyState state = tracker.Process(*in);
    EXPECT_FALSE(state.head.observed());
    EXPECT_FALSE(state.left_hand.observed());
    EXPECT_FALSE(state.right_hand.observed());
    EXPECT_TRUE(state.detection_ran);
  }
  // A person appearing afterwards is found.
  const auto frame = MakeFrame(Camera640(), photo_, Resting());
  EXPECT_TRUE(tracker.Process(Input(frame, 10)).head.observed());
}

TEST_F(BodyTrackerTest, WrongImageSizeIsAContractError) {
  BodyTracker tracker(Camera640());
  FrameInput in;
  in.left = cv::Mat(240, 320, CV_8UC3, cv::Scalar::all(0));
  in.right = in.left;
  EXPECT_THROW(tracker.Process(in), std::invalid_argument);
}

TEST(BodyTracker, NegativeDisparitySigmaIsAnInvalidOption) {
  BodyTrackerOptions options;
  options.likelihood.disparity_sigma_px = -0.1;
  EXPECT_THROW(BodyTracker(Camera640(), options), std::invalid_argument);
}

TEST(BodyTracker, NegativeTrackedReachIsAnInvalidOption) {
  BodyTrackerOptions options;
  options.redetection.max_tracked_reach_m = -0.5;
  EXPECT_THROW(BodyTracker(Camera640(), options), std::invalid_argument);
}

TEST(BodyTracker, DarkFaceLumaOptionsOutOfRangeAreInvalid) {
  BodyTrackerOptions options;
  options.skin.face_luma_share = 1.5;
  EXPECT_THROW(BodyTracker(Camera640(), options), std::invalid_argument);
  options = {};
  options.skin.dark_face_fraction = -0.1;
  EXPECT_THROW(BodyTracker(Camera640(), options), std::invalid_argument);
  options = {};
  options.skin.dark_face_min_luma = -1;
  EXPECT_THROW(BodyTracker(Camera640(), options), std::invalid_argument);
}

TEST(ToTrackRow, NotObservedPartsAreEmpty) {
  BodyState state;
  state.frame = 7;
  state.time_s = 0.7;
  state.head.status = PartStatus::kTracked;
  state.head.p_camera = Eigen::Vector3d(0.1, -0.3, 2.5);
  const dataset::TrackRow row = ToTrackRow(state);
  EXPECT_EQ(row.frame, 7);
  ASSERT_TRUE(row.head.has_value());
  EXPECT_EQ(*row.head, state.head.p_camera);
  EXPECT_FALSE(row.left_hand.has_value());
  EXPECT_FALSE(row.right_hand.has_value());
}

}  // namespace
}  // namespace pointing::track
