// pointing-train's options as they reach the model files: --decision and --stage2-input are
// written to spotting.yml under the names hmm/model_io.h reads; a bad name is one line, exit 2.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "../eval/synthetic_takes.h"
#include "dataset/io.h"
#include "hmm/model_io.h"
#include "support/scratch_dir.h"

namespace pointing::training {
namespace {

namespace fs = std::filesystem;

class TrainCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const fs::path data = work_ / "data";
    dataset::Dataset d = eval::testing::MakeDataset(2);
    fs::create_directories(data);
    dataset::WriteScene(data / "scene.yml", d.scene);
    for (auto& take : d.takes) {
      take.dir = data / take.subject / take.name;
      dataset::WriteTake(take);
    }
  }

  // Exit code of pointing-train on the dataset with `args`, models into work_/models.
  int Train(const std::string& args) {
    const std::string cmd =
        std::string(POINTING_TRAIN_BINARY) + " --data " + (work_ / "data").string() + " --out " +
        (work_ / "models").string() + " --no-progress --max-windows 50 --max-iterations 2 " + args +
        " > " + (work_ / "stdout.txt").string() + " 2> " + (work_ / "stderr.txt").string();
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  std::string Stderr() const {
    std::ifstream in(work_ / "stderr.txt");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  hmm::SpottingOptions Written() const {
    return hmm::LoadSpottingModel(work_ / "models" / hmm::kSpottingFile).options();
  }

  const pointing::testing::ScratchDir scratch_;  // per process and test, gone with the fixture
  const fs::path work_ = scratch_.path();
};

TEST_F(TrainCli, DecisionWindowIsWritten) {
  ASSERT_EQ(Train("--decision window"), 0) << Stderr();
  EXPECT_EQ(Written().decision, hmm::SpottingDecision::kWindow);
}

TEST_F(TrainCli, DecisionNetworkAndPosteriorInputAreWritten) {
  ASSERT_EQ(Train("--decision network --stage2-input posterior"), 0) << Stderr();
  EXPECT_EQ(Written().decision, hmm::SpottingDecision::kNetwork);
  EXPECT_EQ(Written().input, hmm::SpottingInput::kPosterior);
}

TEST_F(TrainCli, FeatureSetsAreWritten) {
  ASSERT_EQ(Train(""), 0) << Stderr();
  EXPECT_EQ(Written().feature_dim(), 16);  // one model frame ahead since the ninth session
  EXPECT_TRUE(Written().observed_lookahead);
  ASSERT_EQ(Train("--features observed_speed"), 0) << Stderr();
  EXPECT_EQ(Written().feature_dim(), 13);
  EXPECT_TRUE(Written().observed_speed);
  EXPECT_FALSE(Written().observed_lookahead);
  ASSERT_EQ(Train("--features observed_velocity --observed-extension"), 0) << Stderr();
  EXPECT_FALSE(Written().observed_speed);
  EXPECT_TRUE(Written().observed_extension);
  EXPECT_EQ(Written().feature_dim(), 13);
  ASSERT_EQ(Train("--features observed_hand"), 0) << Stderr();
  EXPECT_TRUE(Written().observed_hand);
  EXPECT_FALSE(Written().observed_velocity);
  ASSERT_EQ(Train("--features paper"), 0) << Stderr();
  EXPECT_EQ(Written().feature_dim(), 6);
}

TEST_F(TrainCli, ClassComponentsAreWritten) {
  ASSERT_EQ(Train("--class-components 3,0,1"), 0) << Stderr();
  const hmm::SpottingOptions o = Written();
  EXPECT_EQ(o.components_of(hmm::Phase::kNonGesture), 3);
  EXPECT_EQ(o.components_of(hmm::Phase::kMoveTo), hmm::SpottingOptions{}.components);
  EXPECT_EQ(o.components_of(hmm::Phase::kPointTo), 1);
}

TEST_F(TrainCli, DirectionRadiusIsWritten) {
  ASSERT_EQ(Train("--direction-radius 2.5"), 0) << Stderr();
  EXPECT_EQ(
      hmm::LoadHemisphereModel(work_ / "models" / hmm::kHemisphereFile).options().direction_radius,
      2.5);
  EXPECT_EQ(Train("--direction-radius 0.2"), 2);
}

TEST_F(TrainCli, LookaheadFramesAndSwitchFloorAreWritten) {
  ASSERT_EQ(Train("--lookahead-frames 2 --switch-floor 0.05"), 0) << Stderr();
  const hmm::SpottingOptions o = Written();
  EXPECT_EQ(o.lookahead_frames, 2);
  EXPECT_EQ(o.feature_dim(), 19);
  EXPECT_DOUBLE_EQ(o.network.switch_floor, 0.05);
  EXPECT_EQ(Train("--lookahead-frames 4"), 2);
  EXPECT_NE(Stderr().find("lookahead_frames must be in 1..3"), std::string::npos) << Stderr();
  EXPECT_EQ(Train("--switch-floor 1"), 2);
}

TEST_F(TrainCli, UnknownNamesAreOneLineAndExitTwo) {
  EXPECT_EQ(Train("--features all"), 2);
  EXPECT_EQ(Stderr(),
            "pointing-train: --features must be paper, observed_hand, observed_velocity, "
            "observed_speed or observed_lookahead, not 'all' (see --help)\n");
  EXPECT_EQ(Train("--class-components 4,2"), 2);
  EXPECT_EQ(Stderr(),
            "pointing-train: --class-components must be three integers >= 0 such as 4,2,2, not "
            "'4,2' (see --help)\n");
  EXPECT_EQ(Train("--decision vote"), 2);
  EXPECT_EQ(Stderr(),
            "pointing-train: --decision must be window or network, not 'vote' (see --help)\n");
  EXPECT_EQ(Train("--stage2-input mean"), 2);
  EXPECT_EQ(Stderr(),
            "pointing-train: --stage2-input must be state_mean or posterior, not 'mean' (see "
            "--help)\n");
}

// The models are written after training: an --out that cannot take them fails first, before the
// dataset is read (until 2026-12-21 it failed after the whole training, with a raw
// std::filesystem message).
TEST_F(TrainCli, UnusableOutFailsBeforeTraining) {
  std::ofstream(work_ / "a_file") << "x";
  const fs::path out = work_ / "a_file" / "models";
  const std::string cmd = std::string(POINTING_TRAIN_BINARY) + " --data " +
                          (work_ / "no_dataset").string() + " --out " + out.string() +
                          " --no-progress 2> " + (work_ / "stderr.txt").string();
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  EXPECT_EQ(
      Stderr().rfind("pointing-train: " + out.string() + ": cannot create the models folder", 0),
      0u)
      << Stderr();
}

}  // namespace
}  // namespace pointing::training
