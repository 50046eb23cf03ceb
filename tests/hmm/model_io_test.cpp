#include "hmm/model_io.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "common/atomic_file.h"
#include "common/check.h"
#include "support/scratch_dir.h"
#include "test_models.h"

namespace pointing::hmm {
namespace {

namespace fs = std::filesystem;

// 20 windows of 5 frames per class, `dim` features, unit noise around the class index.
std::array<std::vector<Sequence>, kPhaseCount> RandomWindows(int dim, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::array<std::vector<Sequence>, kPhaseCount> windows;
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 20; ++i)
      windows[c].push_back(Sequence::NullaryExpr(dim, 5, [&] { return n(rng) + c; }));
  return windows;
}

// The FileError key `load(path)` names, or "(no error)" when it loads.
template <typename Load>
std::string WhereLoadFails(Load load, const fs::path& path) {
  try {
    load(path);
  } catch (const FileError& e) {
    return e.where();
  }
  return "(no error)";
}

class ModelIo : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = scratch_.path(); }

  // Writes `text` to a file and expects LoadHmm to throw a FileError naming `key`.
  void ExpectHmmError(const std::string& text, const std::string& key) {
    const fs::path p = dir_ / "bad.yml";
    WriteFileAtomically(p, text);
    try {
      LoadHmm(p);
      ADD_FAILURE() << "no error for key " << key;
    } catch (const FileError& e) {
      EXPECT_EQ(e.file(), p.string());
      if (key == "line") {
        EXPECT_EQ(e.where().rfind("line ", 0), 0u) << e.what();
      } else {
        EXPECT_EQ(e.where(), key) << e.what();
      }
    }
  }

  const pointing::testing::ScratchDir scratch_;  // per process and test, gone with the fixture
  fs::path dir_;
};

TEST_F(ModelIo, HmmRoundTripsExactly) {
  std::mt19937_64 rng(2);
  const Hmm m = testing::RandomHmm(3, 2, rng);
  SaveHmm(dir_ / "m.yml", m);
  const Hmm back = LoadHmm(dir_ / "m.yml");
  EXPECT_EQ(back.transition(), m.transition());
  EXPECT_EQ(back.initial(), m.initial());
  const Sequence o = testing::SampleSequence(m, 20, rng);
  EXPECT_DOUBLE_EQ(back.LogLikelihood(o), m.LogLikelihood(o));
}

const char* kGood = R"(format_version: 1
kind: hmm
states: 2
dim: 1
components: 1
covariance_type: full
initial: [0.5, 0.5]
transition: [[0.9, 0.1], [0.2, 0.8]]
emissions:
  - {weights: [1.0], means: [[0.0]], covariances: [[[1.0]]]}
  - {weights: [1.0], means: [[2.0]], covariances: [[[0.5]]]}
)";

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST_F(ModelIo, BadFilesNameTheKey) {
  WriteFileAtomically(dir_ / "good.yml", kGood);
  EXPECT_NO_THROW(LoadHmm(dir_ / "good.yml"));
  ExpectHmmError(Replace(kGood, "format_version: 1", "format_version: 7"), "format_version");
  ExpectHmmError(Replace(kGood, "initial: [0.5, 0.5]\n", ""), "initial");
  ExpectHmmError(Replace(kGood, "[[0.9, 0.1], [0.2, 0.8]]", "[[0.9, 0.1], [0.2, 0.7]]"),
                 "transition[1]");
  ExpectHmmError(Replace(kGood, "[[0.9, 0.1], [0.2, 0.8]]", "[[0.9, 0.1]]"), "transition");
  ExpectHmmError(Replace(kGood, "covariances: [[[0.5]]]", "covariances: [[[-0.5]]]"),
                 "emissions[1].covariances[0]");
  ExpectHmmError(Replace(kGood, "means: [[2.0]]", "means: [[2.0, 1.0]]"), "emissions[1].means[0]");
  ExpectHmmError(Replace(kGood, "kind: hmm", "kind: spotting_hmms"), "kind");
  ExpectHmmError("format_version: 1\nkind: hmm\nstates: [oops\n", "line");  // line and column
}

TEST_F(ModelIo, HemisphereAndSpottingRoundTrip) {
  const HemisphereModel h = HemisphereModel::Prior();
  SaveHemisphereModel(dir_ / kHemisphereFile, h);
  const HemisphereModel h2 = LoadHemisphereModel(dir_ / kHemisphereFile);
  EXPECT_EQ(h2.hmm().transition(), h.hmm().transition());
  const Eigen::Vector3d o(0.1, -0.5, 0.6);
  for (int j = 0; j < 101; ++j)
    EXPECT_DOUBLE_EQ(h2.hmm().emissions()[j].LogDensity(o), h.hmm().emissions()[j].LogDensity(o));

  const auto windows = RandomWindows(13, 5);
  SpottingOptions so;  // 13 features: the observed hand, its velocity and its speed
  so.observed_lookahead = false;
  so.log_prior = {-0.5, -1.5, -1.0};
  so.max_iterations = 3;
  const SpottingModel s = SpottingModel::Train(windows, so);
  SaveSpottingModel(dir_ / kSpottingFile, s);
  const SpottingModel s2 = LoadSpottingModel(dir_ / kSpottingFile);
  EXPECT_EQ(s2.options().window_frames(), 5);
  EXPECT_EQ(s2.options().feature_dim(), 13);
  EXPECT_TRUE(s2.options().observed_velocity);
  EXPECT_TRUE(s2.options().observed_speed);
  EXPECT_EQ(s2.options().log_prior, so.log_prior);
  const auto a = s.LogLikelihoods(windows[1][0]);
  const auto b = s2.LogLikelihoods(windows[1][0]);
  for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(a[c], b[c]);

  // The network decision and its statistics round-trip.
  so.decision = SpottingDecision::kNetwork;
  so.network.mean_segment_s = {2.5, 0.4, 1.2};
  so.network.switch_probability = {{{0.0, 0.9, 0.1}, {0.2, 0.0, 0.8}, {0.95, 0.05, 0.0}}};
  so.network.emission_weight = 0.7;
  const SpottingModel sn = SpottingModel::Train(windows, so);
  SaveSpottingModel(dir_ / "net.yml", sn);
  const SpottingModel sn2 = LoadSpottingModel(dir_ / "net.yml");
  EXPECT_EQ(sn2.options().decision, SpottingDecision::kNetwork);
  EXPECT_EQ(sn2.options().network.mean_segment_s, so.network.mean_segment_s);
  EXPECT_EQ(sn2.options().network.switch_probability, so.network.switch_probability);
  EXPECT_EQ(sn2.options().network.emission_weight, 0.7);
  // A switch row that does not sum to 1 names its key.
  std::string net_text = ReadTextFile(dir_ / "net.yml");
  net_text = std::regex_replace(net_text, std::regex("- \\[0\\.2[^\\]]*\\]"), "- [0.2, 0, 0.9]");
  WriteFileAtomically(dir_ / "badnet.yml", net_text);
  EXPECT_EQ(WhereLoadFails(LoadSpottingModel, dir_ / "badnet.yml"),
            "network.switch_probability[1]");

  // A spotting file with a broken class names the class path.
  std::string text = ReadTextFile(dir_ / kSpottingFile);
  text = std::regex_replace(text, std::regex("move_to:"), "moveto:");
  WriteFileAtomically(dir_ / "bad.yml", text);
  EXPECT_EQ(WhereLoadFails(LoadSpottingModel, dir_ / "bad.yml"), "classes.move_to");
}

// direction_radius round-trips; files without it are the paper's sphere (1); a bad value is
// refused by key.
TEST_F(ModelIo, HemisphereDirectionRadius) {
  const fs::path p = dir_ / kHemisphereFile;
  SaveHemisphereModel(p, HemisphereModel::Prior());
  EXPECT_EQ(ReadTextFile(p).find("direction_radius"), std::string::npos);
  EXPECT_EQ(LoadHemisphereModel(p).options().direction_radius, 1.0);
  HemisphereOptions o;
  o.direction_radius = 3.0;
  SaveHemisphereModel(p, HemisphereModel::Prior(o));
  EXPECT_EQ(LoadHemisphereModel(p).options().direction_radius, 3.0);
  std::string text = ReadTextFile(p);
  text = std::regex_replace(text, std::regex("direction_radius: 3"), "direction_radius: 0.1");
  WriteFileAtomically(dir_ / "bad.yml", text);
  EXPECT_EQ(WhereLoadFails(LoadHemisphereModel, dir_ / "bad.yml"), "options.direction_radius");
  o.direction_radius = 0.1;
  EXPECT_THROW(HemisphereModel::Prior(o), std::invalid_argument);
}

// shoulder_columns round-trips; a file without it (every model before the twentieth session) was
// trained on rows without shoulders; anything but a boolean is refused by key.
TEST_F(ModelIo, HemisphereShoulderColumns) {
  const fs::path p = dir_ / kHemisphereFile;
  HemisphereModel h = HemisphereModel::Prior();
  EXPECT_FALSE(h.shoulder_columns());
  h.set_shoulder_columns(true);
  SaveHemisphereModel(p, h);
  EXPECT_TRUE(LoadHemisphereModel(p).shoulder_columns());
  const std::string text = ReadTextFile(p);
  WriteFileAtomically(dir_ / "old.yml",
                      std::regex_replace(text, std::regex("shoulder_columns: true\n"), ""));
  ASSERT_EQ(ReadTextFile(dir_ / "old.yml").find("shoulder_columns"), std::string::npos);
  EXPECT_FALSE(LoadHemisphereModel(dir_ / "old.yml").shoulder_columns());
  WriteFileAtomically(dir_ / "bad.yml",
                      std::regex_replace(text, std::regex("shoulder_columns: true"),
                                         "shoulder_columns: sometimes"));
  EXPECT_EQ(WhereLoadFails(LoadHemisphereModel, dir_ / "bad.yml"), "shoulder_columns");
}

// The options are checked as the model checks them (HemisphereOptions::IsValid), so a bad one is
// a FileError naming its key, not the model's std::invalid_argument (the fuzzers' contract).
TEST_F(ModelIo, HemisphereOptionsTheModelRefusesAreFileErrorsNamingTheKey) {
  const fs::path p = dir_ / kHemisphereFile;
  SaveHemisphereModel(p, HemisphereModel::Prior());
  for (const char* key : {"prior_sigma", "covariance_floor", "small_gesture_radius",
                          "transition_sigma_deg", "jump_probability", "components"}) {
    const std::string bad = std::string(key) == "jump_probability" ? "1" : "0";
    const std::string text =
        std::regex_replace(ReadTextFile(p), std::regex(std::string(key) + ": [0-9.e-]+"),
                           std::string(key) + ": " + bad);
    ASSERT_NE(text, ReadTextFile(p)) << key;
    WriteFileAtomically(dir_ / "bad.yml", text);
    EXPECT_EQ(WhereLoadFails(LoadHemisphereModel, dir_ / "bad.yml"), std::string("options.") + key);
  }
}

// Files written before `observed_velocity` existed hold 9 features and load as such; a true flag
// without the observed hand is refused by key.
TEST_F(ModelIo, SpottingFileWithoutObservedVelocityIsTheNineFeatureModel) {
  const auto windows = RandomWindows(9, 7);
  SpottingOptions so;
  so.observed_velocity = false;
  so.observed_lookahead = false;
  so.observed_speed = false;
  so.max_iterations = 2;
  SaveSpottingModel(dir_ / "nine.yml", SpottingModel::Train(windows, so));
  std::string text = ReadTextFile(dir_ / "nine.yml");
  ASSERT_NE(text.find("observed_velocity: false\n"), std::string::npos);
  text = std::regex_replace(text, std::regex("observed_velocity: false\n"), "");
  WriteFileAtomically(dir_ / "old.yml", text);
  const SpottingModel old = LoadSpottingModel(dir_ / "old.yml");
  EXPECT_FALSE(old.options().observed_velocity);
  EXPECT_EQ(old.options().feature_dim(), 9);

  text = std::regex_replace(text, std::regex("observed_hand: true"),
                            "observed_hand: false\nobserved_velocity: true");
  WriteFileAtomically(dir_ / "contradiction.yml", text);
  EXPECT_EQ(WhereLoadFails(LoadSpottingModel, dir_ / "contradiction.yml"), "observed_velocity");
}

// Per-class Gaussians and the extension and speed rows round-trip; each class keeps its own
// number of components, and a class_components list that disagrees with a class is refused by key.
TEST_F(ModelIo, SpottingClassComponentsAndExtraRowsRoundTrip) {
  const auto windows = RandomWindows(14, 11);
  SpottingOptions so;
  so.observed_extension = true;
  so.observed_speed = true;
  so.observed_lookahead = false;
  so.class_components = {4, 0, 3};
  so.max_iterations = 2;
  ASSERT_EQ(so.feature_dim(), 14);
  const SpottingModel s = SpottingModel::Train(windows, so);
  EXPECT_EQ(s.models()[0].emissions()[0].components(), 4);
  EXPECT_EQ(s.models()[1].emissions()[0].components(), 2);
  EXPECT_EQ(s.models()[2].emissions()[0].components(), 3);
  SaveSpottingModel(dir_ / "k.yml", s);
  const std::string text = ReadTextFile(dir_ / "k.yml");
  EXPECT_NE(text.find("class_components: [4, 2, 3]\n"), std::string::npos) << text.substr(0, 600);
  EXPECT_NE(text.find("hand_extension_m, hand_speed_mps]"), std::string::npos);
  const SpottingModel s2 = LoadSpottingModel(dir_ / "k.yml");
  EXPECT_TRUE(s2.options().observed_extension);
  EXPECT_TRUE(s2.options().observed_speed);
  EXPECT_EQ(s2.options().feature_dim(), 14);
  for (Phase c : {Phase::kNonGesture, Phase::kMoveTo, Phase::kPointTo})
    EXPECT_EQ(s2.options().components_of(c), so.components_of(c));
  const auto a = s.LogLikelihoods(windows[0][3]);
  const auto b = s2.LogLikelihoods(windows[0][3]);
  for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(a[c], b[c]);

  WriteFileAtomically(dir_ / "bad.yml",
                      Replace(text, "class_components: [4, 2, 3]", "class_components: [4, 2, 2]"));
  EXPECT_EQ(WhereLoadFails(LoadSpottingModel, dir_ / "bad.yml"), "class_components");
  WriteFileAtomically(dir_ / "bad2.yml",
                      Replace(text, "observed_velocity: true", "observed_velocity: false"));
  EXPECT_THROW(LoadSpottingModel(dir_ / "bad2.yml"), FileError);  // speed without velocity
}

// Files written before class_components, observed_extension and observed_speed existed (the
// models shipped up to the sixth session) load as the 12-feature model with 2 Gaussians in every
// class, and score windows as before.
TEST_F(ModelIo, SpottingFileWithoutTheSeventhSessionKeysIsTheOldModel) {
  const auto windows = RandomWindows(12, 13);
  SpottingOptions so;  // the sixth session's defaults
  so.observed_speed = false;
  so.observed_lookahead = false;
  so.class_components = {0, 0, 0};
  so.max_iterations = 2;
  const SpottingModel s = SpottingModel::Train(windows, so);
  SaveSpottingModel(dir_ / "new.yml", s);
  std::string text = ReadTextFile(dir_ / "new.yml");
  for (const char* key : {"observed_extension: false\n", "observed_speed: false\n",
                          "observed_lookahead: false\n", "class_components: [2, 2, 2]\n"})
    text = Replace(text, key, "");
  WriteFileAtomically(dir_ / "old.yml", text);
  const SpottingModel old = LoadSpottingModel(dir_ / "old.yml");
  EXPECT_FALSE(old.options().observed_extension);
  EXPECT_FALSE(old.options().observed_speed);
  EXPECT_EQ(old.options().feature_dim(), 12);
  EXPECT_EQ(old.options().class_components, (std::array<int, kPhaseCount>{0, 0, 0}));
  EXPECT_EQ(old.options().components_of(Phase::kNonGesture), 2);
  const auto a = s.LogLikelihoods(windows[2][1]);
  const auto b = old.LogLikelihoods(windows[2][1]);
  for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(a[c], b[c]);
}

// The lookahead rows (ninth session) round-trip by name; the flag without the velocity rows is
// refused by key.
TEST_F(ModelIo, SpottingLookaheadRoundTrips) {
  const auto windows = RandomWindows(16, 17);
  SpottingOptions so;  // the ninth session's defaults: 16 features
  so.max_iterations = 2;
  ASSERT_EQ(so.feature_dim(), 16);
  const SpottingModel s = SpottingModel::Train(windows, so);
  SaveSpottingModel(dir_ / "la.yml", s);
  const std::string text = ReadTextFile(dir_ / "la.yml");
  EXPECT_NE(text.find("hand_speed_mps, hand_v_ahead_outward_mps, hand_v_ahead_up_mps, "
                      "hand_v_ahead_forward_mps]"),
            std::string::npos);
  const SpottingModel s2 = LoadSpottingModel(dir_ / "la.yml");
  EXPECT_TRUE(s2.options().observed_lookahead);
  EXPECT_EQ(s2.options().feature_dim(), 16);
  const auto a = s.LogLikelihoods(windows[1][2]);
  const auto b = s2.LogLikelihoods(windows[1][2]);
  for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(a[c], b[c]);
  WriteFileAtomically(dir_ / "bad.yml",
                      Replace(Replace(text, "observed_velocity: true", "observed_velocity: false"),
                              "observed_speed: true", "observed_speed: false"));
  EXPECT_EQ(WhereLoadFails(LoadSpottingModel, dir_ / "bad.yml"), "observed_lookahead");
}

// lookahead_frames is written only when it is not 1, names its rows, and is range-checked.
TEST_F(ModelIo, SpottingLookaheadFramesRoundTrip) {
  SpottingOptions so;
  so.max_iterations = 2;
  so.lookahead_frames = 2;
  ASSERT_EQ(so.feature_dim(), 19);
  const auto windows = RandomWindows(19, 23);
  const SpottingModel s = SpottingModel::Train(windows, so);
  SaveSpottingModel(dir_ / "la2.yml", s);
  const std::string text = ReadTextFile(dir_ / "la2.yml");
  EXPECT_NE(text.find("hand_v_ahead_forward_mps, hand_v_ahead2_outward_mps, hand_v_ahead2_up_mps, "
                      "hand_v_ahead2_forward_mps]"),
            std::string::npos);
  EXPECT_NE(text.find("lookahead_frames: 2"), std::string::npos);
  const SpottingModel s2 = LoadSpottingModel(dir_ / "la2.yml");
  EXPECT_EQ(s2.options().lookahead_frames, 2);
  EXPECT_EQ(s2.options().feature_dim(), 19);
  const auto a = s.LogLikelihoods(windows[2][1]);
  const auto b = s2.LogLikelihoods(windows[2][1]);
  for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(a[c], b[c]);
  WriteFileAtomically(dir_ / "bad.yml",
                      Replace(text, "lookahead_frames: 2", "lookahead_frames: 4"));
  EXPECT_EQ(WhereLoadFails(LoadSpottingModel, dir_ / "bad.yml"), "lookahead_frames");
  so.lookahead_frames = 1;
  SaveSpottingModel(dir_ / "la1.yml", SpottingModel::Train(RandomWindows(16, 23), so));
  EXPECT_EQ(ReadTextFile(dir_ / "la1.yml").find("lookahead_frames"), std::string::npos);
}

// The shipped models/spotting.yml (written before the seventh session's keys) still loads.
TEST_F(ModelIo, ShippedSpottingModelLoads) {
  const fs::path shipped = fs::path(POINTING_SOURCE_DIR) / "models" / kSpottingFile;
  if (!fs::exists(shipped)) GTEST_SKIP() << shipped;
  const SpottingModel m = LoadSpottingModel(shipped);
  EXPECT_GE(m.options().feature_dim(), 12);
  for (Phase c : {Phase::kNonGesture, Phase::kMoveTo, Phase::kPointTo})
    EXPECT_EQ(m.options().components_of(c),
              m.models()[static_cast<int>(c)].emissions()[0].components());
}

}  // namespace
}  // namespace pointing::hmm
