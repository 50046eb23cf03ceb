// The runner and the report on hand-made takes (synthetic_takes.h): folds leave their subject
// out, the wiring from cascade to rays and task resolution gives the known answers, and
// report.json has exactly the issue's keys.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>

#include "eval/evaluate.h"
#include "eval/report.h"
#include "support/scratch_dir.h"
#include "synthetic_takes.h"
#include "training/training.h"

namespace pointing::eval {
namespace {

namespace fs = std::filesystem;

TEST(CrossValidate, EachSubjectIsTestedOnceByModelsTrainedWithoutIt) {
  const dataset::Dataset data = testing::MakeDataset(3);
  std::mutex mutex;
  std::vector<std::vector<std::string>> trained_on;
  const Trainer real = MakeTrainer();
  const Trainer recording = [&](const dataset::Dataset& d, const std::vector<std::string>& s) {
    {
      std::lock_guard lock(mutex);
      trained_on.push_back(s);
    }
    return real(d, s);
  };
  EvalOptions options;
  options.threads = 2;
  const EvalSummary summary = CrossValidate(data, recording, options);
  ASSERT_EQ(summary.folds.size(), 3u);
  ASSERT_EQ(trained_on.size(), 3u);
  std::set<std::string> tested;
  std::int64_t frames = 0;
  for (const auto& fold : summary.folds) {
    tested.insert(fold.subject);
    frames += fold.metrics.frames;
    for (const auto& take : fold.takes) EXPECT_EQ(take.subject, fold.subject);
  }
  EXPECT_EQ(tested, (std::set<std::string>{"s1", "s2", "s3"}));
  for (const auto& subjects : trained_on) {
    EXPECT_EQ(subjects.size(), 2u);  // everyone but the held-out subject
  }
  std::set<std::string> left_out;
  for (const auto& subjects : trained_on) {
    for (const std::string s : {"s1", "s2", "s3"}) {
      if (std::find(subjects.begin(), subjects.end(), s) == subjects.end()) left_out.insert(s);
    }
  }
  EXPECT_EQ(left_out, tested);
  std::int64_t labelled = 0;
  for (const auto& take : data.takes) labelled += static_cast<std::int64_t>(take.labels->size());
  EXPECT_EQ(summary.overall.frames, labelled);
  EXPECT_EQ(frames, labelled);
}

TEST(CrossValidate, NeedsTwoSubjects) {
  const dataset::Dataset data = testing::MakeDataset(1);
  EXPECT_THROW(CrossValidate(data, MakeTrainer()), std::invalid_argument);
}

TEST(EvaluateTake, HeadHandRayOnTheTargetLineHasNoErrorAndSelectsTheTarget) {
  const dataset::Dataset data = testing::MakeDataset(2);
  const Models models = MakeTrainer()(data, {"s1", "s2"});
  EvalOptions options;
  options.default_estimator = "head_hand";
  const TakeRecord record = EvaluateTake(data, data.takes[0], models, options);
  ASSERT_EQ(record.frames.size(), data.takes[0].labels->size());
  const std::vector<TakeRecord> takes = {record};
  MetricsOptions mo;
  mo.default_estimator = EstimatorIndex("head_hand");
  const Metrics m = ComputeMetrics(takes, mo);
  ASSERT_TRUE(m.direction_error_deg.at("large").at("head_hand"));
  EXPECT_LT(*m.direction_error_deg.at("large").at("head_hand"), 1e-6);
  EXPECT_LT(*m.direction_error_eq10_deg.at("large").at("head_hand"), 1e-6);
  ASSERT_TRUE(m.tsr);
  EXPECT_DOUBLE_EQ(*m.tsr, 1.0);
  EXPECT_EQ(m.tsr_frames, 3 * 12);  // 3 gestures x 1.2 s x 10 frames/s
  EXPECT_DOUBLE_EQ(*m.hand_accuracy, 1.0);
  EXPECT_FALSE(m.cursor_error_cm);  // no virtual-mouse gesture in these takes
  EXPECT_FALSE(m.guidance_error_m);
  EXPECT_EQ(m.onsets, 3);
}

TEST(EvaluateTake, RejectsAnUnlabelledTake) {
  dataset::Dataset data = testing::MakeDataset(2);
  const Models models = MakeTrainer()(data, {"s1", "s2"});
  data.takes[0].labels.reset();
  EXPECT_THROW(EvaluateTake(data, data.takes[0], models), std::invalid_argument);
}

TEST(CheckDataset, WarnsAboutUnlabelledTakesAndSingleTakeSubjects) {
  dataset::Dataset data = testing::MakeDataset(3);
  data.takes[0].labels.reset();  // s1 keeps one labelled take
  const auto warnings = CheckDataset(data);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_NE(warnings[0].find("synthetic/s1/take_1"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[0].find("no labels"), std::string::npos) << warnings[0];
  EXPECT_NE(warnings[1].find("subject s1"), std::string::npos) << warnings[1];
  for (auto& take : data.takes) take.labels.reset();
  EXPECT_THROW(CheckDataset(data), std::invalid_argument);
}

TEST(Report, JsonHasExactlyTheIssueKeys) {
  const dataset::Dataset data = testing::MakeDataset(2);
  const Models models = MakeTrainer()(data, {"s1", "s2"});
  const EvalSummary summary = ScoreModels(data, models);
  const nlohmann::json j = ReportToJson(summary, EvalOptions{});
  const std::set<std::string> metric_keys = {"prr",
                                             "confusion",
                                             "tsr",
                                             "tsr_end_to_end",
                                             "direction_error_deg",
                                             "direction_error_eq10_deg",
                                             "cursor_error_cm",
                                             "guidance_error_m",
                                             "delay_s",
                                             "frames"};
  std::set<std::string> top;
  for (const auto& [key, value] : j.items()) top.insert(key);
  std::set<std::string> expected = metric_keys;
  expected.insert({"subjects", "default_estimator", "folds"});
  EXPECT_EQ(top, expected);
  EXPECT_EQ(j["default_estimator"], "hmm_posterior");
  EXPECT_EQ(j["subjects"], nlohmann::json({"s1", "s2"}));
  ASSERT_EQ(j["folds"].size(), 2u);
  for (const auto& fold : j["folds"]) {
    std::set<std::string> keys;
    for (const auto& [key, value] : fold.items()) keys.insert(key);
    std::set<std::string> want = metric_keys;
    want.insert("subject");
    EXPECT_EQ(keys, want);
  }
  ASSERT_EQ(j["confusion"].size(), 3u);
  for (const auto& row : j["confusion"]) EXPECT_EQ(row.size(), 3u);
  const std::set<std::string> estimators = {
      "hmm",        "hmm_posterior", "head_hand",          "shoulder_hand",
      "elbow_hand", "projection",    "forearm_projection", "default"};
  for (const char* key : {"direction_error_deg", "direction_error_eq10_deg"}) {
    std::set<std::string> scales;
    for (const auto& [scale, per] : j[key].items()) {
      scales.insert(scale);
      std::set<std::string> names;
      for (const auto& [name, v] : per.items()) names.insert(name);
      EXPECT_EQ(names, estimators);
    }
    EXPECT_EQ(scales, (std::set<std::string>{"large", "small"}));
  }
  // No sample -> null, never 0: no elbows, no small gestures, no screen, no floor target.
  EXPECT_TRUE(j["direction_error_deg"]["large"]["elbow_hand"].is_null());
  EXPECT_TRUE(j["direction_error_deg"]["small"]["hmm"].is_null());
  EXPECT_TRUE(j["cursor_error_cm"].is_null());
  EXPECT_TRUE(j["guidance_error_m"].is_null());
  EXPECT_TRUE(j["prr"].is_number());
  EXPECT_GE(j["prr"].get<double>(), 0.0);
  EXPECT_LE(j["prr"].get<double>(), 1.0);
}

TEST(Report, WritesEveryFile) {
  const dataset::Dataset data = testing::MakeDataset(2);
  const Models models = MakeTrainer()(data, {"s1", "s2"});
  const EvalSummary summary = ScoreModels(data, models);
  const pointing::testing::ScratchDir scratch_dir("report");
  const fs::path dir = scratch_dir.path();
  ReportOptions ro;
  ro.plots = false;
  const ReportSummary written = WriteReport(dir, summary, EvalOptions{}, "pointing-eval test", ro);
  EXPECT_FALSE(written.plots_drawn);
  for (const char* f : {"report.json", "report.md", "folds.csv", "confusion.csv",
                        "per_direction.csv", "trace.csv"}) {
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(dir / "report.json"));
  EXPECT_EQ(j["folds"].size(), 2u);
  std::ifstream trace(dir / "trace.csv");
  std::string header;
  std::getline(trace, header);
  EXPECT_EQ(header,
            "subject,take,session,frame,time_s,truth,phase,carried,ll_non_gesture,ll_move_to,"
            "ll_point_to");
  std::int64_t rows = 0;
  for (std::string line; std::getline(trace, line);) ++rows;
  EXPECT_EQ(rows, summary.overall.frames);
  // report.md's per-session table covers every scored frame once.
  std::ifstream md(dir / "report.md");
  bool in_sessions = false;
  std::int64_t session_frames = 0, sessions = 0;
  for (std::string line; std::getline(md, line);) {
    if (line.rfind("## ", 0) == 0) in_sessions = line == "## Per session";
    if (!in_sessions || line.rfind("| ", 0) != 0 || line.rfind("| session", 0) == 0) continue;
    const auto first = line.find(" | ");
    session_frames += std::stoll(line.substr(first + 3));
    ++sessions;
  }
  EXPECT_GE(sessions, 1);
  EXPECT_EQ(session_frames, summary.overall.frames);
}

}  // namespace
}  // namespace pointing::eval
