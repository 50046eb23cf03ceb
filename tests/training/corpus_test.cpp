// Trains on the simulator's corpus and checks the cascade on subjects it did not see.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>

#include "dataset/io.h"
#include "sim/simulator.h"
#include "support/scratch_dir.h"
#include "training/training.h"

namespace pointing::training {
namespace {

namespace fs = std::filesystem;

double AngleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180.0 / std::numbers::pi;
}

class Corpus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ =
        new pointing::testing::ScratchDir("Corpus");  // the suite's: <temp>/pointing_<pid>/no_test
    // fps10: the default corpus (training, direction). common10 / common30: the same people
    // with their tracker noise drawn on a 30 Hz grid, so the two rates share it (frame rate test).
    struct CorpusSpec {
      const char* name;
      double fps, noise_base_rate_hz;
    };
    for (const CorpusSpec& c : {CorpusSpec{"fps10", 10.0, 0.0}, CorpusSpec{"common10", 10.0, 30.0},
                                CorpusSpec{"common30", 30.0, 30.0}}) {
      sim::SimulatorOptions o;
      o.subjects = 12;
      o.seed = 1;
      o.fps = c.fps;
      o.tracking.base_rate_hz = c.noise_base_rate_hz;
      sim::Simulator(o).Write(*root_ / c.name);
    }
    data10_ = new dataset::Dataset(dataset::ReadDataset(*root_ / "fps10"));
    common10_ = new dataset::Dataset(dataset::ReadDataset(*root_ / "common10"));
    common30_ = new dataset::Dataset(dataset::ReadDataset(*root_ / "common30"));
    TrainOptions t;
    t.exclude_subjects = {"s01", "s02"};
    TrainingSummary summary;
    models_ = new Models(Train(*data10_, t, &summary));
  }
  static void TearDownTestSuite() {
    delete models_;
    delete common30_;
    delete common10_;
    delete data10_;
    delete root_;
  }
  static pointing::testing::ScratchDir* root_;
  static dataset::Dataset* data10_;
  static dataset::Dataset* common10_;
  static dataset::Dataset* common30_;
  static Models* models_;
};
pointing::testing::ScratchDir* Corpus::root_ = nullptr;
dataset::Dataset* Corpus::data10_ = nullptr;
dataset::Dataset* Corpus::common10_ = nullptr;
dataset::Dataset* Corpus::common30_ = nullptr;
Models* Corpus::models_ = nullptr;

TEST_F(Corpus, PosteriorHmmBeatsTheHeadHandLineOnUnseenSubjects) {
  // Mean angle to the labelled target over point_to frames of s01 and s02 (not trained on).
  std::map<dataset::Scale, std::array<double, 3>> sum;  // hmm_posterior, head_hand, count
  for (const auto& take : data10_->takes) {
    if (take.subject != "s01" && take.subject != "s02") continue;
    const auto outs = RunCascade(*data10_, take, *models_);
    std::map<std::int64_t, const dataset::LabelRow*> labels;
    for (const auto& l : *take.labels) labels[l.frame] = &l;
    for (size_t i = 0; i < take.tracks.size(); ++i) {
      const auto& row = take.tracks[i];
      const auto it = labels.find(row.frame);
      if (it == labels.end() || it->second->phase != dataset::Phase::kPointTo) continue;
      const auto& l = *it->second;
      const auto& hand = l.hand == dataset::Hand::kLeft ? row.left_hand : row.right_hand;
      if (!l.target_point || !row.head || !hand || !outs[i].ray_posterior_camera) continue;
      const Eigen::Vector3d truth = *l.target_point - *row.head;
      auto& s = sum[l.scale];
      s[0] += AngleDeg(outs[i].ray_posterior_camera->direction_camera, truth);
      s[1] += AngleDeg(*hand - *row.head, truth);
      s[2] += 1;
    }
  }
  for (auto scale : {dataset::Scale::kLarge, dataset::Scale::kSmall}) {
    const auto& s = sum[scale];
    ASSERT_GT(s[2], 100);
    EXPECT_LT(s[0] / s[2], s[1] / s[2]) << dataset::ToString(scale) << ": hmm_posterior "
                                        << s[0] / s[2] << " deg, head_hand " << s[1] / s[2];
  }
}

// Issue 4 acceptance: the same simulated people at 10 and 30 frames/s give the same phase on
// >= 98 % of frames. "The same people" includes what their tracker sees: both corpora draw the
// noise on one 30 Hz grid (TrackingNoiseOptions::base_rate_hz), so the frame rate is the only
// difference. With independent noise draws agreement is bounded by the phase decision's noise
// sensitivity instead (docs/results.md: two noise draws at the same 10 frames/s disagree as much).
TEST_F(Corpus, SamePhaseAtTenAndThirtyFramesPerSecond) {
  long same = 0, total = 0;
  for (const auto& a : common10_->takes) {
    const dataset::Take* b = nullptr;
    for (const auto& t : common30_->takes)
      if (t.subject == a.subject && t.name == a.name) b = &t;
    ASSERT_NE(b, nullptr);
    const auto oa = RunCascade(*common10_, a, *models_);
    const auto ob = RunCascade(*common30_, *b, *models_);
    std::map<long, hmm::Phase> at10;
    for (size_t i = 0; i < a.tracks.size(); ++i)
      at10[std::lround(a.tracks[i].time_s * 1000)] = oa[i].phase;
    for (size_t i = 0; i < b->tracks.size(); ++i) {
      const auto it = at10.find(std::lround(b->tracks[i].time_s * 1000));
      if (it == at10.end()) continue;
      ++total;
      same += it->second == ob[i].phase;
    }
  }
  ASSERT_GT(total, 10000);
  EXPECT_GE(static_cast<double>(same) / total, 0.98);
}

}  // namespace
}  // namespace pointing::training
