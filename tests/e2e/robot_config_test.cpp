// `pointing-robot --config` and `--print-config` as a user runs them on the shipped sample: the
// printed options are a config file that runs exactly as no config, the tracker's floor comes
// from scene.yml unless the config's tracker.person sets it, and a bad tracker key exits with 2.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "support/scratch_dir.h"

namespace fs = std::filesystem;

namespace pointing {
namespace {

class RobotConfig : public ::testing::Test {
 protected:
  fs::path Path(const std::string& name) const { return dir_ / name; }

  fs::path Write(const std::string& name, const std::string& text) const {
    return dir_.Write(name, text);
  }

  // Runs the robot; stdout to `out`, stderr to `out` + ".err".
  int RunAll(const std::string& arguments, const fs::path& out) const {
    const std::string command = std::string(POINTING_ROBOT_BIN) + " " + arguments + " > " +
                                out.string() + " 2> " + out.string() + ".err";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  // The same on the first `kFrames` frames of the sample.
  int Run(const std::string& arguments, const fs::path& out) const {
    return RunAll("--frames " + std::to_string(kFrames) + " " + arguments, out);
  }

  static std::string Read(const fs::path& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  // 160 frames hold the first two gestures and the cursor events of the first (frames 58-70 at
  // seed 1).
  static constexpr int kFrames = 160;
  testing::ScratchDir dir_;
};

TEST_F(RobotConfig, PrintedConfigRunsLikeNoConfig) {
  ASSERT_EQ(Run("--print-config", Path("printed.yml")), 0);
  const std::string printed = Read(Path("printed.yml"));
  ASSERT_NE(printed.find("tracker:"), std::string::npos);
  ASSERT_NE(printed.find("torso:"), std::string::npos);
  ASSERT_EQ(Run("", Path("plain.jsonl")), 0);
  ASSERT_EQ(Run("--config " + Path("printed.yml").string(), Path("configured.jsonl")), 0);
  const std::string plain = Read(Path("plain.jsonl"));
  EXPECT_NE(plain.find("\"cursor\""), std::string::npos);  // the run has task events
  EXPECT_EQ(Read(Path("configured.jsonl")), plain);
  // A changed tracker key reaches the tracker: another seed of its particle filters changes the
  // events. (The trunk turn no longer does: it turns only the shoulders, which the shipped
  // models ignore, hmm::HemisphereModel::shoulder_columns.)
  Write("seed.yml", "tracker:\n  seed: 2\n");
  ASSERT_EQ(Run("--config " + Path("seed.yml").string(), Path("seed.jsonl")), 0);
  EXPECT_NE(Read(Path("seed.jsonl")), plain);
}

TEST_F(RobotConfig, TrackerFloorComesFromTheSceneUnlessConfigured) {
  // The sample's scene with its floor 0.3 m lower (the camera mounted higher).
  std::string scene = Read(fs::path(POINTING_SOURCE_DIR) / "data" / "sample" / "scene.yml");
  const std::string floor = "floor: {point: [0, 1.3, 0]";
  const auto at = scene.find(floor);
  ASSERT_NE(at, std::string::npos) << "the sample's floor line changed";
  scene.replace(at, floor.size(), "floor: {point: [0, 1.6, 0]");
  const fs::path low = Write("scene_low.yml", scene);
  const fs::path restore = Write("restore.yml", "tracker:\n  person: {floor_point: [0, 1.3, 0]}\n");

  ASSERT_EQ(Run("--tracks " + Path("default.csv").string(), Path("a.jsonl")), 0);
  ASSERT_EQ(
      Run("--scene " + low.string() + " --tracks " + Path("low.csv").string(), Path("b.jsonl")), 0);
  ASSERT_EQ(Run("--scene " + low.string() + " --config " + restore.string() + " --tracks " +
                    Path("restored.csv").string(),
                Path("c.jsonl")),
            0);
  const std::string rows = Read(Path("default.csv"));
  ASSERT_GT(rows.size(), 1000u);
  EXPECT_NE(Read(Path("low.csv")), rows);       // the scene's floor reached the tracker
  EXPECT_EQ(Read(Path("restored.csv")), rows);  // and the config's wins over it
}

TEST_F(RobotConfig, BadTrackerKeyExitsWithTwo) {
  const fs::path bad = Write("bad.yml", "tracker:\n  torso: {band_heigth_m: 0.4}\n");
  EXPECT_EQ(Run("--config " + bad.string(), Path("out.jsonl")), 2);
  EXPECT_EQ(Read(Path("out.jsonl")), "");  // no event before the error
  const std::string why = Read(Path("out.jsonl.err"));
  EXPECT_NE(why.find(bad.string()), std::string::npos) << why;
  EXPECT_NE(why.find("tracker.torso.band_heigth_m"), std::string::npos) << why;
  const fs::path wrong = Write("wrong.yml", "tracker:\n  depth: {block_size: abc}\n");
  EXPECT_EQ(Run("--config " + wrong.string(), Path("out.jsonl")), 2);
}

// Moved here from the pending e2e_test (twenty-eighth session), so that CI runs it.
TEST_F(RobotConfig, BadArgumentsExitWithCodeTwo) {
  const fs::path out = Path("bad.jsonl");
  EXPECT_EQ(Run("--no-such-option", out), 2);
  EXPECT_EQ(Run("--source nosuchscheme:/x", out), 2);
  EXPECT_EQ(Run("--scene /nonexistent/scene.yml", out), 2);
  EXPECT_EQ(Run("--models /nonexistent_models", out), 2);
  // Refused before the first frame: no event (before 2026-12-21 --frames -3 ran the whole
  // sample, and a --tracks path in a missing folder failed only on exit, after the run).
  EXPECT_EQ(RunAll("--frames -3", out), 2);
  EXPECT_EQ(Read(out), "");
  EXPECT_EQ(Run("--tracks /nonexistent_folder/tracks.csv", out), 2);
  EXPECT_EQ(Read(out), "");
  const fs::path bad = Write("negative.yml", "events: {min_guidance_reach_m: -1}\n");
  EXPECT_EQ(Run("--config " + bad.string(), out), 2);
  EXPECT_NE(Read(Path("bad.jsonl.err")).find("min_guidance_reach_m must be >= 0"),
            std::string::npos);
}

}  // namespace
}  // namespace pointing
