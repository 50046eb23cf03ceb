// SEPO's accuracy study (training/eval/sepo.h) on simulated SEPO takes with known answers: an
// oracle ray from the true face through the labelled target must hit the grid target.
#include "eval/sepo.h"

#include <gtest/gtest.h>

#include "sim/sepo_scenes.h"
#include "sim/simulator.h"

namespace pointing::eval {
namespace {

// A dataset of one subject's SEPO table take (no tracker noise) and an evaluation summary whose
// `default` ray is the oracle ray face -> labelled target.
struct Fixture {
  dataset::Dataset dataset;
  EvalSummary summary;
  EvalOptions options;
};

Fixture Make(bool with_scenario_key) {
  Fixture f;
  sim::SimulatorOptions so;
  so.subjects = 1;
  so.markers = false;
  so.joints = true;
  so.noise = false;
  const sim::Simulator simulator(so);
  const sim::Subject& subject = simulator.subjects().front();
  const sim::SepoTake sepo =
      sim::MakeSepoTakes(sim::SepoScenario::kTable, subject, sim::SepoSceneOptions{}).at(0);
  sim::SimulatedTake simulated = simulator.Simulate(sepo.script);
  dataset::Take take = simulated.take;
  if (with_scenario_key) take.meta->extra["sepo_scenario"] = "table";
  f.dataset.scene = sepo.script.scene;
  f.dataset.takes.push_back(take);
  const int d = EstimatorIndex(f.options.default_estimator);
  TakeRecord record;
  record.subject = take.subject;
  record.take = take.name;
  for (std::size_t k = 0; k < take.tracks.size(); ++k) {
    const dataset::LabelRow& label = (*take.labels)[k];
    FrameRecord r;
    r.frame = label.frame;
    r.label = label;
    r.phase = label.phase;
    r.pointing_hand = subject.handedness;
    if (label.target_point && take.tracks[k].head) {
      direction::Ray ray = direction::Ray::FromDirection(
          *take.tracks[k].head, *label.target_point - *take.tracks[k].head);
      ray.reach_m = 0.5;  // the sweep starts 0.65 m out, beyond the hand
      r.rays[d] = ray;
    }
    record.frames.push_back(r);
  }
  FoldResult fold;
  fold.subject = take.subject;
  fold.takes.push_back(record);
  f.summary.folds.push_back(fold);
  return f;
}

TEST(SepoEval, OracleRayHitsTheGridTargets) {
  const Fixture f = Make(true);
  const SepoReport report = EvaluateSepo(f.dataset, f.summary, f.options);
  ASSERT_TRUE(report.count("table"));
  ASSERT_TRUE(report.count("overall"));
  const SepoFigures& oracle = report.at("table").at("default");
  // 4 targets x 2 + 8 objects (sim::SepoSceneOptions defaults), each confirmed once.
  EXPECT_EQ(oracle.gestures, 16);
  EXPECT_EQ(oracle.selections, 16);
  EXPECT_EQ(oracle.object_gestures, 8);
  EXPECT_EQ(oracle.grid_hits, 8);
  ASSERT_TRUE(oracle.accuracy_cm);
  // The hit is a cloud point within one 3 cm sphere of the line where it meets the table top.
  EXPECT_LT(*oracle.accuracy_cm, 3.0);
  ASSERT_TRUE(oracle.precision_cm);
  EXPECT_LT(*oracle.precision_cm, 2.0);
  ASSERT_TRUE(oracle.hit_rate);
  EXPECT_GT(*oracle.hit_rate, 0.0);
  EXPECT_EQ(oracle.hit_rate_by_size.size(), 3u);
  // The real estimators on the noise-free body are worse than the oracle.
  const SepoFigures& lhh = report.at("table").at("head_hand");
  ASSERT_TRUE(lhh.accuracy_cm);
  EXPECT_GT(*lhh.accuracy_cm, *oracle.accuracy_cm);
  const nlohmann::json j = SepoToJson(report);
  EXPECT_TRUE(j["table"]["elbow_hand"].contains("accuracy_cm"));
  EXPECT_TRUE(j["table"]["default"]["hit_rate_by_size"].contains("small"));
}

TEST(SepoEval, NoSepoTakesGiveNoReport) {
  const Fixture f = Make(false);
  const SepoReport report = EvaluateSepo(f.dataset, f.summary, f.options);
  EXPECT_TRUE(report.empty());
  EXPECT_TRUE(SepoToJson(report).is_null());
}

}  // namespace
}  // namespace pointing::eval
