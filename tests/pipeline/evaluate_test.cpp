#include "pipeline/evaluate.h"

#include <gtest/gtest.h>

#include "synthetic.h"

namespace pointing::pipeline {
namespace {

dataset::Take ToTake(const SyntheticTake& s, std::string name) {
  dataset::Take t;
  t.name = std::move(name);
  t.subject = "synthetic";
  t.tracks = s.tracks;
  t.labels = s.labels;
  return t;
}

ProviderFactory Labels() {
  return [](const dataset::Take& t, const dataset::Scene&) {
    return std::make_unique<LabelPhaseProvider>(*t.labels);
  };
}

TEST(Sample, MeanAndMedian) {
  Sample s;
  EXPECT_FALSE(s.Mean());
  EXPECT_FALSE(s.Median());
  s.values = {4, 1, 3, 2};
  EXPECT_DOUBLE_EQ(*s.Mean(), 2.5);
  EXPECT_DOUBLE_EQ(*s.Median(), 2.5);
  s.values.push_back(10);
  EXPECT_DOUBLE_EQ(*s.Median(), 3.0);
}

TEST(EvaluateTake, ExactHeadHandScoresPerfectly) {
  // The synthetic hand lies on the eye-target line: head_hand is exact on point_to frames.
  EvaluationReport report;
  const auto scene = ExampleScene();
  const EvaluationOptions options;
  ASSERT_TRUE(
      EvaluateTake(ToTake(Take({-2.2, -0.5, 2.0}, Task::kTargetSelection, "picture_frame"), "a"),
                   scene, Labels(), options, report));
  ASSERT_TRUE(EvaluateTake(ToTake(Take({-0.8, 1.3, 1.2}, Task::kRobotGuidance, ""), "b"), scene,
                           Labels(), options, report));
  ASSERT_TRUE(EvaluateTake(ToTake(Take({1.5, 0.1, 0.825}, Task::kVirtualMouse, "tv"), "c"), scene,
                           Labels(), options, report));
  EXPECT_EQ(report.takes, 3);
  EXPECT_EQ(report.frames, 90);
  const EstimatorScores& hh = report.estimators.at("head_hand");
  EXPECT_EQ(hh.target_frames, 10);
  EXPECT_DOUBLE_EQ(*hh.TargetSelectionRate(), 1.0);
  EXPECT_LT(*hh.guidance_error_m.Mean(), 1e-9);
  EXPECT_EQ(hh.cursor_error_cm.values.size(), 10u);
  EXPECT_LT(*hh.cursor_error_cm.Mean(), 1e-7);
  EXPECT_LT(*hh.direction_error_deg.at("large").Mean(), 1e-6);
  // No mapped hand from the labels: the hmm estimators have no ray.
  EXPECT_EQ(report.estimators.at("hmm").frames_without_ray, 30);
  EXPECT_FALSE(report.estimators.at("hmm").TargetSelectionRate().value_or(1.0) > 0.0);
  // The elbow is not tracked in the synthetic takes.
  EXPECT_EQ(report.estimators.at("elbow_hand").frames_without_ray, 30);
  const GestureScores& g = report.gestures;
  EXPECT_EQ(g.selection_gestures, 1);
  EXPECT_EQ(g.selection_correct, 1);
  EXPECT_EQ(g.guidance_gestures, 1);
  EXPECT_EQ(g.guidance_ok, 1);
  EXPECT_EQ(g.cursor_gestures, 1);
  EXPECT_EQ(g.cursor_ok, 1);
  EXPECT_EQ(g.spurious_selections, 0);
  const auto j = report.ToJson();
  EXPECT_DOUBLE_EQ(j["estimators"]["head_hand"]["target_selection_rate"].get<double>(), 1.0);
  EXPECT_TRUE(j["estimators"]["hmm"]["guidance_error_m"]["mean"].is_null());
}

TEST(EvaluateTake, WrongTargetIsCounted) {
  EvaluationReport report;
  // Pointing at the frame while the label says another object.
  auto take = Take({-2.2, -0.5, 2.0}, Task::kTargetSelection, "vase");
  ASSERT_TRUE(EvaluateTake(ToTake(take, "w"), ExampleScene(), Labels(), {}, report));
  EXPECT_EQ(report.gestures.selection_correct, 0);
  EXPECT_EQ(report.gestures.selection_wrong, 1);
  EXPECT_DOUBLE_EQ(*report.estimators.at("head_hand").TargetSelectionRate(), 0.0);
}

// The labels' phases, but Point_To on the first frames, where the labels say non_gesture (a
// spurious gesture before the labelled one).
class EarlyPointTo final : public PhaseProvider {
 public:
  EarlyPointTo(const std::vector<dataset::LabelRow>& labels, std::int64_t until)
      : labels_(labels), until_(until) {}
  std::string_view name() const override { return "early"; }
  PhaseEstimate Step(const dataset::TrackRow& row) override {
    PhaseEstimate e = labels_.Step(row);
    if (row.frame < until_) {
      e.phase = Phase::kPointTo;
      e.pointing_hand = Hand::kRight;
    }
    return e;
  }

 private:
  LabelPhaseProvider labels_;
  std::int64_t until_;
};

TEST(EvaluateTake, GuidanceAndSelectionsOutsideTheirGesturesAreSpurious) {
  const auto scene = ExampleScene();
  const auto take = ToTake(Take({-2.2, -0.5, 2.0}, Task::kTargetSelection, "picture_frame"), "s");
  const auto early = [](std::int64_t until) -> ProviderFactory {
    return [until](const dataset::Take& t, const dataset::Scene&) {
      return std::make_unique<EarlyPointTo>(*t.labels, until);
    };
  };
  // Frames 0-4, both hands hanging: a guidance onto the floor, unless it is the person's feet
  // (events.min_guidance_reach_m) or the Point_To is taken for none (min_point_to_arm_deg).
  EvaluationOptions off;
  off.recognizer.events.min_guidance_reach_m = 0.0;
  off.recognizer.min_point_to_arm_deg = 0.0;
  EvaluationReport a;
  ASSERT_TRUE(EvaluateTake(take, scene, early(5), off, a));
  EXPECT_EQ(a.gestures.spurious_guidance, 1);
  EXPECT_EQ(a.gestures.selections_outside_gestures, 0);
  EXPECT_EQ(a.ToJson()["gestures"]["spurious_guidance"].get<int>(), 1);
  for (const bool feet : {true, false}) {
    EvaluationOptions one = off;
    if (feet) one.recognizer.events = EventGeneratorOptions{};
    if (!feet) one.recognizer.min_point_to_arm_deg = RecognizerOptions{}.min_point_to_arm_deg;
    EvaluationReport b;
    ASSERT_TRUE(EvaluateTake(take, scene, early(5), one, b));
    EXPECT_EQ(b.gestures.spurious_guidance, 0) << feet;
    EXPECT_EQ(b.gestures.selection_correct, 1) << feet;
  }
  // The hand already aimed at the picture frame on frames 0-9 (labelled non_gesture) and Point_To
  // there: the selection comes before the labelled gesture (frame 10), in no gesture; the
  // labelled gesture continues the same one and selects nothing more.
  auto aimed = take;
  for (int i = 0; i < 10; ++i) aimed.tracks[i].right_hand = aimed.tracks[20].right_hand;
  EvaluationReport c;
  ASSERT_TRUE(EvaluateTake(aimed, scene, early(10), {}, c));
  EXPECT_EQ(c.gestures.selections_outside_gestures, 1);
  EXPECT_EQ(c.gestures.selection_correct, 0);
  EXPECT_EQ(c.gestures.spurious_guidance, 0);
}

TEST(EvaluateTake, UnlabelledTakeIsSkipped) {
  EvaluationReport report;
  dataset::Take t = ToTake(Take({0, 1.3, 1}, Task::kRobotGuidance, ""), "u");
  t.labels.reset();
  EXPECT_FALSE(EvaluateTake(t, ExampleScene(), Labels(), {}, report));
  EXPECT_EQ(report.takes, 0);
}

}  // namespace
}  // namespace pointing::pipeline
