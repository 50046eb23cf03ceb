// The `tracker:` section of a config file (track/config.h).
#include "track/config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/check.h"
#include "support/scratch_dir.h"

namespace pointing::track {
namespace {

class TrackerConfig : public ::testing::Test {
 protected:
  std::filesystem::path Write(const std::string& text) { return dir_.Write("config.yml", text); }

  // The FileError of loading `text`: its key (where) and message.
  FileError ErrorOf(const std::string& text) {
    const auto path = Write(text);
    try {
      LoadBodyTrackerOptions(path);
    } catch (const FileError& e) {
      EXPECT_EQ(e.file(), path.string());
      return e;
    }
    ADD_FAILURE() << "no FileError for:\n" << text;
    return FileError("", "", "");
  }

  testing::ScratchDir dir_;
};

// At least one field of every section, and of every field type, away from its default.
BodyTrackerOptions NonDefault() {
  BodyTrackerOptions o;
  o.reference_fps = 15.0;
  o.max_diffusion_scale = 2.5;
  o.hand_redetect_interval = 3;
  o.seed = 12345678901234ull;
  o.depth.block_size = 11;
  o.depth.match_left_border = true;
  o.depth.max_depth_m = 6.25;
  o.person.floor_point = {0.1, 1.45, -0.2};
  o.person.keep_cut_by_band = true;
  o.face.cascade_path = "/tmp/my cascades/face: 1.xml";  // needs quoting
  o.face.search_dirs = {"/opt/cascades"};
  o.face.min_neighbors = 5;
  o.skin.max_distance = 2.75;
  o.skin.min_luma = 20;
  o.skin.face_luma_share = 0.4;
  o.person.floor_normal = {0.0, -0.8, -0.6};
  o.hands.floor_margin_m = 0.07;
  o.hands.person_faces_camera = false;
  o.face_filter.num_particles = 200;
  o.hand_filter.diffusion_sigma_m = 0.045;
  o.likelihood.grid = 8;
  o.likelihood.floor = 1e-5;
  o.repulsion.enabled = false;
  o.similarity.failure_frames = 4;
  o.shoulders.drop_m = 0.26;
  o.elbows.candidates = 48;
  o.torso.enabled = true;
  o.torso.band_height_m = 0.4;
  o.redetection.memory_frames = 12;
  o.redetection.ambiguity_distance_m = -1.0;
  return o;
}

TEST_F(TrackerConfig, PrintedOptionsReadBackUnchanged) {
  const BodyTrackerOptions o = NonDefault();
  const std::string yaml = ToYaml(o);
  ASSERT_NE(yaml, ToYaml(BodyTrackerOptions{}));
  const BodyTrackerOptions back = LoadBodyTrackerOptions(Write(yaml));
  EXPECT_EQ(ToYaml(back), yaml);
  EXPECT_DOUBLE_EQ(back.reference_fps, 15.0);
  EXPECT_DOUBLE_EQ(back.max_diffusion_scale, 2.5);
  EXPECT_EQ(back.hand_redetect_interval, 3);
  EXPECT_EQ(back.seed, 12345678901234ull);
  EXPECT_EQ(back.depth.block_size, 11);
  EXPECT_TRUE(back.depth.match_left_border);
  EXPECT_DOUBLE_EQ(back.depth.max_depth_m, 6.25);
  EXPECT_EQ(back.person.floor_point, Eigen::Vector3d(0.1, 1.45, -0.2));
  EXPECT_TRUE(back.person.keep_cut_by_band);
  EXPECT_EQ(back.face.cascade_path, "/tmp/my cascades/face: 1.xml");
  EXPECT_EQ(back.face.search_dirs, std::vector<std::string>{"/opt/cascades"});
  EXPECT_EQ(back.face.min_neighbors, 5);
  EXPECT_DOUBLE_EQ(back.skin.max_distance, 2.75);
  EXPECT_EQ(back.skin.min_luma, 20);
  EXPECT_DOUBLE_EQ(back.skin.face_luma_share, 0.4);
  EXPECT_EQ(back.person.floor_normal, Eigen::Vector3d(0.0, -0.8, -0.6));
  EXPECT_DOUBLE_EQ(back.hands.floor_margin_m, 0.07);
  EXPECT_FALSE(back.hands.person_faces_camera);
  EXPECT_EQ(back.face_filter.num_particles, 200);
  EXPECT_EQ(back.hand_filter.num_particles, 150);  // the two filters are separate sections
  EXPECT_DOUBLE_EQ(back.hand_filter.diffusion_sigma_m, 0.045);
  EXPECT_EQ(back.likelihood.grid, 8);
  EXPECT_DOUBLE_EQ(back.likelihood.floor, 1e-5);
  EXPECT_FALSE(back.repulsion.enabled);
  EXPECT_EQ(back.similarity.failure_frames, 4);
  EXPECT_DOUBLE_EQ(back.shoulders.drop_m, 0.26);
  EXPECT_EQ(back.elbows.candidates, 48);
  EXPECT_TRUE(back.torso.enabled);
  EXPECT_DOUBLE_EQ(back.torso.band_height_m, 0.4);
  EXPECT_EQ(back.redetection.memory_frames, 12);
  EXPECT_DOUBLE_EQ(back.redetection.ambiguity_distance_m, -1.0);
}

TEST_F(TrackerConfig, DefaultsReadBackExactly) {
  const BodyTrackerOptions back = LoadBodyTrackerOptions(Write(ToYaml(BodyTrackerOptions{})));
  EXPECT_EQ(ToYaml(back), ToYaml(BodyTrackerOptions{}));
  EXPECT_EQ(back.likelihood.disparity_sigma_px, 0.27);  // exactly, not to 15 digits
  EXPECT_EQ(back.elbows.upper_arm_ratio, 0.186);
}

TEST_F(TrackerConfig, FileWithoutTrackerKeepsTheBase) {
  BodyTrackerOptions base;
  base.seed = 7;
  base.torso.enabled = true;
  base.depth.block_size = 7;
  const std::string expected = ToYaml(base);
  EXPECT_EQ(ToYaml(LoadBodyTrackerOptions(
                Write("estimator: projection\nevents: {stable_frames: 4}\nsim: [1, 2]\n"), base)),
            expected);
  EXPECT_EQ(ToYaml(LoadBodyTrackerOptions(Write(""), base)), expected);
  EXPECT_EQ(ToYaml(LoadBodyTrackerOptions(Write("tracker:\nestimator: hmm\n"), base)), expected);
  EXPECT_EQ(ToYaml(LoadBodyTrackerOptions(Write("tracker: {}\n"), base)), expected);
}

TEST_F(TrackerConfig, PartialFileChangesOnlyItsKeys) {
  BodyTrackerOptions base;
  base.seed = 7;
  const BodyTrackerOptions o = LoadBodyTrackerOptions(
      Write("estimator: projection\ntracker:\n  torso: {enabled: true}\n  seed: 9\n"), base);
  EXPECT_TRUE(o.torso.enabled);
  EXPECT_EQ(o.seed, 9u);
  BodyTrackerOptions expected = base;
  expected.torso.enabled = true;
  expected.seed = 9;
  EXPECT_EQ(ToYaml(o), ToYaml(expected));
}

TEST_F(TrackerConfig, UnknownKeysNameTheDottedKey) {
  FileError e = ErrorOf("tracker:\n  torso: {band_heigth_m: 0.4}\n");
  EXPECT_EQ(e.where(), "tracker.torso.band_heigth_m");
  EXPECT_NE(std::string(e.what()).find("unknown key (known: "), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("band_height_m"), std::string::npos) << e.what();
  EXPECT_EQ(ErrorOf("tracker: {tors: {enabled: true}}\n").where(), "tracker.tors");
  EXPECT_EQ(ErrorOf("tracker: {particles: 100}\n").where(), "tracker.particles");
  // Each filter's seed comes from tracker.seed: not a key of its own.
  EXPECT_EQ(ErrorOf("tracker: {face_filter: {seed: 3}}\n").where(), "tracker.face_filter.seed");
}

TEST_F(TrackerConfig, WrongTypesNameTheKeyAndTheExpectedType) {
  FileError e = ErrorOf("tracker: {depth: {block_size: abc}}\n");
  EXPECT_EQ(e.where(), "tracker.depth.block_size");
  EXPECT_NE(std::string(e.what()).find("expected an integer, got 'abc'"), std::string::npos)
      << e.what();
  e = ErrorOf("tracker: {torso: {band_height_m: [1]}}\n");
  EXPECT_EQ(e.where(), "tracker.torso.band_height_m");
  EXPECT_NE(std::string(e.what()).find("expected a number, got a list"), std::string::npos)
      << e.what();
  e = ErrorOf("tracker: {torso: {enabled: 3}}\n");
  EXPECT_NE(std::string(e.what()).find("expected true or false"), std::string::npos) << e.what();
  EXPECT_EQ(ErrorOf("tracker: {likelihood: {grid: 6.5}}\n").where(), "tracker.likelihood.grid");
  EXPECT_EQ(ErrorOf("tracker: {seed: -1}\n").where(), "tracker.seed");
  EXPECT_EQ(ErrorOf("tracker: {person: {floor_point: [0, 1]}}\n").where(),
            "tracker.person.floor_point");
  EXPECT_EQ(ErrorOf("tracker: {person: {floor_point: [0, x, 0]}}\n").where(),
            "tracker.person.floor_point[1]");
  EXPECT_EQ(ErrorOf("tracker: {face: {search_dirs: /usr/share}}\n").where(),
            "tracker.face.search_dirs");
  e = ErrorOf("tracker: {torso: true}\n");
  EXPECT_EQ(e.where(), "tracker.torso");
  EXPECT_NE(std::string(e.what()).find("expected a mapping"), std::string::npos) << e.what();
  EXPECT_EQ(ErrorOf("tracker: [1, 2]\n").where(), "tracker");
  EXPECT_EQ(ErrorOf("tracker: {{a: 1}: 2}\n").where(), "tracker");  // a complex key
}

TEST_F(TrackerConfig, InvalidValuesNameTheSection) {
  FileError e = ErrorOf("tracker: {torso: {band_height_m: -1}}\n");
  EXPECT_EQ(e.where(), "tracker.torso");
  EXPECT_NE(std::string(e.what()).find("band_height_m"), std::string::npos) << e.what();
  EXPECT_EQ(ErrorOf("tracker: {hand_filter: {num_particles: 1}}\n").where(), "tracker.hand_filter");
  EXPECT_EQ(ErrorOf("tracker: {elbows: {candidates: 2}}\n").where(), "tracker.elbows");
}

TEST_F(TrackerConfig, MalformedYamlNamesTheLine) {
  const FileError e = ErrorOf("estimator: projection\ntracker:\n  seed: [1, 2\n  torso: {}\n");
  EXPECT_EQ(e.where().rfind("line ", 0), 0u) << e.where();
  EXPECT_NE(std::string(e.what()).find("malformed YAML"), std::string::npos) << e.what();
  EXPECT_EQ(
      ErrorOf("tracker:\n  seed: 1\n   torso: {}\nz: 1\n").where().rfind("line 3, column ", 0), 0u);
  EXPECT_THROW(LoadBodyTrackerOptions("/nonexistent/config.yml"), FileError);
}

// fuzz_config's seed with a tracker section stays valid (else the fuzzer explores errors only).
TEST_F(TrackerConfig, TheFuzzSeedLoads) {
  const BodyTrackerOptions o = LoadBodyTrackerOptions(std::filesystem::path(POINTING_SOURCE_DIR) /
                                                      "fuzz/corpus/config/tracker.yml");
  EXPECT_EQ(o.seed, 3u);
  EXPECT_TRUE(o.torso.enabled);
  EXPECT_EQ(o.person.floor_point, Eigen::Vector3d(0.0, 1.2, 0.1));
}

}  // namespace
}  // namespace pointing::track
