#include "training/training.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "../eval/synthetic_takes.h"

namespace pointing::training {
namespace {

dataset::TrackRow Row(std::int64_t frame, const Eigen::Vector3d& head,
                      const Eigen::Vector3d& hand) {
  dataset::TrackRow r;
  r.frame = frame;
  r.time_s = 0.1 * frame;
  r.head = head;
  r.right_hand = hand;
  r.left_hand = Eigen::Vector3d(head.x() + 0.2, head.y() + 0.75, head.z());
  r.right_shoulder = Eigen::Vector3d(head.x() - 0.2, head.y() + 0.2, head.z() + 0.05);
  r.left_shoulder = Eigen::Vector3d(head.x() + 0.2, head.y() + 0.2, head.z() + 0.05);
  return r;
}

TEST(Training, SelectTakesSkipsUnlabelledTakesAndHonoursSubjectFilters) {
  dataset::Dataset d;
  for (const char* s : {"a", "b", "c"}) {
    dataset::Take t;
    t.subject = s;
    t.name = "take";
    if (std::string(s) != "b") t.labels = std::vector<dataset::LabelRow>{};
    d.takes.push_back(t);
  }
  TrainOptions o;
  o.exclude_subjects = {"c"};
  std::vector<std::string> skipped;
  const auto takes = SelectTakes(d, o, &skipped);
  ASSERT_EQ(takes.size(), 1u);
  EXPECT_EQ(takes[0]->subject, "a");
  ASSERT_EQ(skipped.size(), 1u);
  EXPECT_NE(skipped[0].find("b/take"), std::string::npos);
  o.exclude_subjects.clear();
  o.subjects = {"c"};
  EXPECT_EQ(SelectTakes(d, o, nullptr).size(), 1u);
}

// A misspelt subject is an error, not an empty selection or an exclusion that does nothing.
TEST(Training, SelectTakesRefusesASubjectNotInTheDataset) {
  dataset::Dataset d;
  for (const char* s : {"s01", "s02"}) {
    dataset::Take t;
    t.subject = s;
    t.labels = std::vector<dataset::LabelRow>{};
    d.takes.push_back(t);
  }
  TrainOptions o;
  o.exclude_subjects = {"s1"};
  try {
    SelectTakes(d, o, nullptr);
    FAIL() << "no error for an unknown excluded subject";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("exclude_subjects: no subject 's1'"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("s01, s02"), std::string::npos) << e.what();
  }
  o.exclude_subjects.clear();
  o.subjects = {"s01", "s03"};
  EXPECT_THROW(SelectTakes(d, o, nullptr), std::invalid_argument);
}

TEST(Training, HemisphereSampleStateIsWhereTheHeadTargetLineLeavesTheSphere) {
  const Eigen::Vector3d head(0.3, -0.35, 3.0);
  hmm::BodyOptions body;
  body.height_m = 1.7;
  const double arm = body.arm_length_ratio * 1.7;
  const hmm::HemisphereGrid grid;
  // Facing the camera with shoulders given: arm frame = (camera -x, -y, -z) for the right arm.
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(-1, 0, 0);
  r.col(1) = Eigen::Vector3d(0, -1, 0);
  r.col(2) = Eigen::Vector3d(0, 0, -1);
  // direction_radius (arm lengths) is the sphere the line leaves; the observation stays scaled by
  // one arm length.
  for (const double radius : {1.0, 3.0})
    for (int j : {5, 30, 47, 64, 77, 88}) {
      const dataset::TrackRow row = Row(0, head, head + Eigen::Vector3d(-0.3, 0.1, -0.3));
      const Eigen::Vector3d on_sphere =
          *row.right_shoulder + radius * arm * (r * grid.state(j).direction_arm);
      dataset::Take take;
      take.tracks = {row};
      dataset::LabelRow label;
      label.frame = 0;
      label.phase = dataset::Phase::kPointTo;
      label.hand = dataset::Hand::kRight;
      label.scale = dataset::Scale::kLarge;
      label.target_point = head + 8.0 * (on_sphere - head);  // the line passes through on_sphere
      take.labels = std::vector<dataset::LabelRow>{label};
      hmm::HemisphereOptions options;
      options.direction_radius = radius;
      const auto samples = HemisphereSamples(take, body, options);
      ASSERT_EQ(samples.size(), 1u);
      EXPECT_EQ(samples[0].state, j) << "radius " << radius;
      const Eigen::Vector3d expected_obs =
          r.transpose() * (*row.right_hand - *row.right_shoulder) / arm;
      EXPECT_TRUE(samples[0].observation_arm.isApprox(expected_obs, 1e-12));
    }
}

TEST(Training, TakesWithoutLabelsOrHandsGiveNoSamples) {
  dataset::Take take;
  take.tracks = {Row(0, Eigen::Vector3d(0, -0.3, 3), Eigen::Vector3d(-0.3, -0.2, 2.6))};
  EXPECT_TRUE(HemisphereSamples(take, hmm::BodyOptions{}, hmm::HemisphereOptions{}).empty());
  dataset::LabelRow label;
  label.phase = dataset::Phase::kPointTo;
  label.hand = dataset::Hand::kRight;
  label.target_point = Eigen::Vector3d(-2, 0, 0);
  take.labels = std::vector<dataset::LabelRow>{label};
  take.tracks[0].right_hand.reset();
  EXPECT_TRUE(HemisphereSamples(take, hmm::BodyOptions{}, hmm::HemisphereOptions{}).empty());
}

// The models say whether their rows had shoulder columns, so that the cascade later takes the
// same body frame (hmm::HemisphereModel::shoulder_columns).
TEST(Training, TheModelsRecordWhetherTheRowsHadShoulders) {
  dataset::Dataset data = eval::testing::MakeDataset(2, 1);
  TrainOptions options;
  options.max_windows_per_class = 50;
  options.spotting.max_iterations = 2;
  TrainingSummary summary;
  EXPECT_FALSE(Train(data, options, &summary).hemisphere->shoulder_columns());
  EXPECT_FALSE(summary.shoulder_columns);
  EXPECT_NE(summary.Report().find("shoulders from the head"), std::string::npos);
  // One row of one take with a shoulder is enough: the body estimate uses it where it is.
  auto& row = data.takes.front().tracks.at(3);
  row.right_shoulder = *row.head + Eigen::Vector3d(-0.17, 0.22, 0.08);
  EXPECT_TRUE(Train(data, options, &summary).hemisphere->shoulder_columns());
  EXPECT_TRUE(summary.shoulder_columns);
  EXPECT_NE(summary.Report().find("shoulders from the rows"), std::string::npos);
  row.right_shoulder = Eigen::Vector3d(NAN, NAN, NAN);  // not finite: no shoulder
  EXPECT_FALSE(Train(data, options, &summary).hemisphere->shoulder_columns());
}

}  // namespace
}  // namespace pointing::training
