#include "pipeline/recognizer.h"

#include <gtest/gtest.h>

#include "synthetic.h"

namespace pointing::pipeline {
namespace {

using dataset::Hand;
using dataset::Phase;
using dataset::Task;

std::vector<Event> RunTake(const SyntheticTake& take, const RecognizerOptions& options = {},
                           RecognizerSummary* summary = nullptr) {
  Recognizer r(ExampleScene(), std::make_unique<LabelPhaseProvider>(take.labels), options);
  std::vector<Event> events;
  for (const auto& row : take.tracks) {
    const auto f = r.Process(row);
    events.insert(events.end(), f.events.begin(), f.events.end());
  }
  if (summary) *summary = r.summary();
  return events;
}

TEST(MakeDirectionInput, TakesTheCascadesEstimateAndFillsOnlyTheMissingPointingShoulder) {
  dataset::TrackRow row;
  row.head = Eigen::Vector3d(0.1, -0.3, 2.8);
  row.right_hand = Eigen::Vector3d(-0.5, -0.2, 2.4);  // raised and stretched
  row.left_hand = Eigen::Vector3d(0.3, 0.5, 2.9);     // hanging
  PhaseEstimate estimate;
  estimate.mapped_hand_camera = Eigen::Vector3d(-0.4, -0.2, 2.3);
  estimate.mapped_hand_posterior_camera = Eigen::Vector3d(-0.41, -0.21, 2.3);
  estimate.shoulder_camera = Eigen::Vector3d(-0.07, -0.08, 2.85);
  estimate.head_camera = Eigen::Vector3d(0.11, -0.31, 2.82);
  estimate.arm_length_m = 0.66;
  const direction::EstimatorOptions options;

  // No hand from the cascade: the most extended one, and the cascade's shoulder on its side.
  direction::DirectionInput in = MakeDirectionInput(row, estimate, options);
  EXPECT_EQ(in.pointing_hand, Hand::kRight);
  ASSERT_TRUE(in.parts.right_shoulder);
  EXPECT_TRUE(in.parts.right_shoulder->isApprox(*estimate.shoulder_camera));
  EXPECT_FALSE(in.parts.left_shoulder);
  EXPECT_TRUE(in.mapped_hand->isApprox(*estimate.mapped_hand_camera));
  EXPECT_TRUE(in.mapped_hand_posterior->isApprox(*estimate.mapped_hand_posterior_camera));
  ASSERT_TRUE(in.body_head);
  EXPECT_TRUE(in.body_head->isApprox(*estimate.head_camera));
  EXPECT_TRUE(in.parts.head->isApprox(*row.head));  // the baselines keep the tracked head
  EXPECT_DOUBLE_EQ(*in.arm_length_m, 0.66);
  EXPECT_FALSE(in.down_camera);  // no scene: the estimators take a level camera

  // Gravity is minus the scene's floor normal (a camera pitched down sees the floor's normal
  // tilted towards it).
  dataset::Scene scene;
  scene.floor_normal = Eigen::Vector3d(0, -0.8, -0.6);
  ASSERT_TRUE(MakeDirectionInput(row, estimate, options, &scene).down_camera);
  EXPECT_TRUE(MakeDirectionInput(row, estimate, options, &scene)
                  .down_camera->isApprox(Eigen::Vector3d(0, 0.8, 0.6)));

  // The cascade's hand wins over extension; its shoulder goes to that side only.
  estimate.pointing_hand = Hand::kLeft;
  in = MakeDirectionInput(row, estimate, options);
  EXPECT_EQ(in.pointing_hand, Hand::kLeft);
  EXPECT_TRUE(in.parts.left_shoulder->isApprox(*estimate.shoulder_camera));
  EXPECT_FALSE(in.parts.right_shoulder);

  // A tracked shoulder is never replaced.
  row.left_shoulder = Eigen::Vector3d(0.28, -0.1, 2.9);
  in = MakeDirectionInput(row, estimate, options);
  EXPECT_TRUE(in.parts.left_shoulder->isApprox(*row.left_shoulder));
}

TEST(Recognizer, SelectsTheLabelledTarget) {
  RecognizerSummary summary;
  const auto events =
      RunTake(Take({-2.2, -0.5, 2.0}, Task::kTargetSelection, "picture_frame"), {}, &summary);
  int selected = 0;
  for (const auto& e : events) {
    if (const auto* s = std::get_if<TargetSelectedEvent>(&e.body)) {
      ++selected;
      EXPECT_EQ(s->target, "picture_frame");
      EXPECT_GE(e.frame, 17);  // 0.2 s into Point_To at 10 frames/s
    }
  }
  EXPECT_EQ(selected, 1);
  EXPECT_EQ(summary.frames, 30);
  EXPECT_EQ(summary.frames_with_ray, 30);
  EXPECT_EQ(summary.fallback_frames, 30);  // the labels give no mapped hand: head_hand
  EXPECT_EQ(summary.events.gestures, 1);
}

TEST(Recognizer, GuidanceNearTheLabelledFloorPoint) {
  const Eigen::Vector3d floor_target(-0.8, 1.3, 1.2);
  const auto events = RunTake(Take(floor_target, Task::kRobotGuidance, ""));
  int guidance = 0;
  for (const auto& e : events) {
    if (const auto* g = std::get_if<GuidanceEvent>(&e.body)) {
      ++guidance;
      ASSERT_TRUE(g->floor_point_camera);
      EXPECT_LT((*g->floor_point_camera - floor_target).norm(), 0.5);
    }
    EXPECT_FALSE(std::holds_alternative<TargetSelectedEvent>(e.body));
  }
  EXPECT_EQ(guidance, 1);
}

TEST(Recognizer, CursorEventsForTheScreenGesture) {
  const Eigen::Vector3d screen_point(1.5, 0.1, 0.825);
  const auto events = RunTake(Take(screen_point, Task::kVirtualMouse, "tv"));
  int cursors = 0;
  for (const auto& e : events) {
    if (const auto* c = std::get_if<CursorEvent>(&e.body)) {
      ++cursors;
      EXPECT_EQ(c->cursor.screen, "tv");
    }
    EXPECT_FALSE(std::holds_alternative<TargetSelectedEvent>(e.body));
  }
  // Every Point_To frame lands on the screen (the Move_To frames sweep up from the rest pose).
  EXPECT_GE(cursors, 10);
  EXPECT_LE(cursors, 15);
}

TEST(Recognizer, MappedHandFromTheProviderIsUsed) {
  // A provider that reports a mapped posterior hand straight towards the tv centre (what the
  // default estimator `hmm_posterior` uses) and a plain mapped hand towards u = 0.75.
  class Fixed final : public PhaseProvider {
   public:
    std::string_view name() const override { return "fixed"; }
    PhaseEstimate Step(const dataset::TrackRow& row) override {
      PhaseEstimate e;
      e.phase = Phase::kPointTo;
      e.pointing_hand = Hand::kRight;
      e.mapped_hand_posterior_camera =
          *row.head + 0.6 * (Eigen::Vector3d(1.6, 0.0, 0.825) - *row.head).normalized();
      e.mapped_hand_camera =
          *row.head + 0.6 * (Eigen::Vector3d(1.375, 0.0, 0.825) - *row.head).normalized();
      return e;
    }
  };
  const auto take = Take({-2.2, -0.5, 2.0}, Task::kTargetSelection, "picture_frame");
  Recognizer r(ExampleScene(), std::make_unique<Fixed>());
  const auto f = r.Process(take.tracks[20]);
  EXPECT_EQ(f.estimator_used, "hmm_posterior");
  ASSERT_TRUE(f.task);
  EXPECT_EQ(f.task->task, Task::kVirtualMouse);
  EXPECT_NEAR(f.task->cursor->u, 0.5, 1e-9);
  ASSERT_TRUE(r.X_robot_camera());
  // `hmm` takes the plain mapped hand.
  RecognizerOptions o;
  o.estimator = "hmm";
  Recognizer plain(ExampleScene(), std::make_unique<Fixed>(), o);
  const auto g = plain.Process(take.tracks[20]);
  EXPECT_EQ(g.estimator_used, "hmm");
  ASSERT_TRUE(g.task && g.task->cursor);
  EXPECT_NEAR(g.task->cursor->u, 0.75, 1e-9);  // u along up x normal = -x: (2.05 - 1.375) / 0.9
}

TEST(Recognizer, TheRowsShouldersReachTheRayOnlyWhenTheProviderUsedThem) {
  // A provider that places its own shoulder, as the cascade does from the head with models
  // trained without shoulder columns, and says whether it took the row's.
  class Placing final : public PhaseProvider {
   public:
    Placing(bool columns, Eigen::Vector3d placed) : columns_(columns), placed_(placed) {}
    std::string_view name() const override { return "placing"; }
    PhaseEstimate Step(const dataset::TrackRow&) override {
      PhaseEstimate e;
      e.phase = Phase::kPointTo;
      e.pointing_hand = Hand::kRight;
      e.shoulder_camera = placed_;
      e.shoulder_columns = columns_;
      return e;
    }

   private:
    bool columns_;
    Eigen::Vector3d placed_;
  };
  const Eigen::Vector3d placed(-0.10, -0.14, 2.87);
  dataset::TrackRow row;
  row.head = Eigen::Vector3d(0.0, -0.3, 2.8);
  row.right_hand = Eigen::Vector3d(-0.6, -0.1, 2.5);
  row.left_shoulder = Eigen::Vector3d(0.18, -0.06, 2.88);
  row.right_shoulder = Eigen::Vector3d(-0.18, -0.06, 2.88);  // the tracker's, 8 cm lower

  for (const bool columns : {false, true}) {
    SCOPED_TRACE(columns ? "provider used the columns" : "provider placed its own");
    RecognizerOptions o;
    o.estimator = "shoulder_hand";
    Recognizer r(ExampleScene(), std::make_unique<Placing>(columns, placed), o);
    const auto& f = r.Process(row);
    ASSERT_TRUE(f.ray_camera);
    EXPECT_EQ(f.estimator_used, "shoulder_hand");
    const Eigen::Vector3d origin = columns ? *row.right_shoulder : placed;
    EXPECT_TRUE(f.ray_camera->origin.isApprox(origin, 1e-12)) << f.ray_camera->origin.transpose();

    // Process(row, estimate) and MakeDirectionInput follow the estimate the same way.
    PhaseEstimate given;
    given.phase = Phase::kPointTo;
    given.pointing_hand = Hand::kRight;
    given.shoulder_camera = placed;
    given.shoulder_columns = columns;
    const auto& g = r.Process(row, given);
    ASSERT_TRUE(g.ray_camera);
    EXPECT_TRUE(g.ray_camera->origin.isApprox(origin, 1e-12));
    const direction::DirectionInput in = MakeDirectionInput(row, given, o.estimators);
    EXPECT_EQ(in.parts.left_shoulder.has_value(), columns);  // the other side: the row's or none
    ASSERT_TRUE(in.parts.right_shoulder);
    EXPECT_TRUE(in.parts.right_shoulder->isApprox(origin, 1e-12));
    EXPECT_TRUE(in.parts.right_hand && in.parts.head);  // the rest stays
  }
}

TEST(Recognizer, BadOptionsThrow) {
  RecognizerOptions o;
  o.estimator = "nose_hand";
  EXPECT_THROW(
      Recognizer(ExampleScene(),
                 std::make_unique<LabelPhaseProvider>(std::vector<dataset::LabelRow>{}), o),
      std::invalid_argument);
  Recognizer no_provider(ExampleScene(), nullptr);
  EXPECT_THROW(no_provider.Process(dataset::TrackRow{}), std::invalid_argument);
  EXPECT_NO_THROW(no_provider.Process(dataset::TrackRow{}, PhaseEstimate{}));
}

TEST(RecognizerSummary, BriefReportNamesTheCounts) {
  RecognizerSummary s;
  s.frames = 12;
  s.events.cursor = 3;
  s.hanging_point_to_frames = 5;
  const std::string r = s.BriefReport();
  EXPECT_NE(r.find("12 frames"), std::string::npos);
  EXPECT_NE(r.find("3 cursor"), std::string::npos);
  EXPECT_NE(r.find("5 Point_To frames with both hands hanging"), std::string::npos);
}

int PointToEvents(const std::vector<Event>& events) {
  int n = 0;
  for (const auto& e : events)
    if (const auto* p = std::get_if<PhaseEvent>(&e.body)) n += p->phase == Phase::kPointTo;
  return n;
}

TEST(Recognizer, APointToWithBothHandsHangingIsNonGesture) {
  const auto pointing = Take({-2.2, -0.5, 2.0}, Task::kTargetSelection, "picture_frame");
  // The same labels with the right hand left hanging (the left one hangs throughout).
  auto hanging = pointing;
  for (auto& row : hanging.tracks) row.right_hand = hanging.tracks.front().right_hand;
  // A Point_To frame without both hands keeps the decision of the frame before it.
  hanging.tracks[20].right_hand.reset();
  RecognizerSummary summary;
  EXPECT_EQ(PointToEvents(RunTake(hanging, {}, &summary)), 0);
  EXPECT_EQ(summary.hanging_point_to_frames, 10);  // the labels' 10 Point_To frames
  RecognizerOptions off;
  off.min_point_to_arm_deg = 0.0;
  EXPECT_EQ(PointToEvents(RunTake(hanging, off, &summary)), 1);
  EXPECT_EQ(summary.hanging_point_to_frames, 0);
  // Without the left hand from the start the right one may be hanging while the left points.
  auto one_hand = hanging;
  for (auto& row : one_hand.tracks) row.left_hand.reset();
  EXPECT_EQ(PointToEvents(RunTake(one_hand, {}, &summary)), 1);
  EXPECT_EQ(summary.hanging_point_to_frames, 0);
  // A raised hand keeps the Point_To and its selection.
  const auto events = RunTake(pointing, {}, &summary);
  EXPECT_EQ(PointToEvents(events), 1);
  EXPECT_EQ(summary.hanging_point_to_frames, 0);
  EXPECT_EQ(summary.events.target_selected, 1);
  off.min_point_to_arm_deg = 180.0;
  EXPECT_THROW(Recognizer(ExampleScene(), nullptr, off), std::invalid_argument);
}

}  // namespace
}  // namespace pointing::pipeline
