// pointing-track as a user runs it on the shipped sample: a few frames to tracks.csv, and bad
// arguments refused with exit code 2 before the first frame.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "dataset/io.h"
#include "support/scratch_dir.h"

namespace pointing {
namespace {

namespace fs = std::filesystem;

int RunTrack(const std::string& arguments, const fs::path& err) {
  const std::string take = std::string(POINTING_SOURCE_DIR) + "/data/sample/s01/take01";
  const std::string command = std::string(POINTING_TRACK_BIN) + " --source recording:" + take +
                              " " + arguments + " > /dev/null 2> " + err.string();
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(PointingTrack, WritesOneRowPerFrame) {
  const testing::ScratchDir dir;
  ASSERT_EQ(RunTrack("--frames 5 --out " + (dir / "out").string(), dir / "err.txt"), 0);
  EXPECT_EQ(dataset::ReadTracks(dir / "out" / "tracks.csv").size(), 5u);
}

TEST(PointingTrack, BadArgumentsExitWithTwoBeforeTracking) {
  // Before 2026-12-21 --frames -3 tracked the whole sample.
  const testing::ScratchDir dir;
  EXPECT_EQ(RunTrack("--frames -3 --out " + (dir / "out").string(), dir / "err.txt"), 2);
  EXPECT_FALSE(fs::exists(dir / "out" / "tracks.csv"));
  // --out naming a file, not a folder.
  const fs::path file = dir.Write("a_file", "x");
  EXPECT_EQ(RunTrack("--frames 5 --out " + file.string(), dir / "err.txt"), 2);
}

TEST(PointingTrack, ConfigReachesTheTrackerAndSeedOverridesIt) {
  // The particle filters' seed from the config gives the rows of --seed; --seed beats the config.
  const testing::ScratchDir dir;
  const fs::path config = dir.Write("config.yml", "tracker:\n  seed: 7\n");
  const auto run = [&](const std::string& args, const std::string& out) {
    EXPECT_EQ(RunTrack("--frames 12 " + args + " --out " + (dir / out).string(), dir / "err.txt"),
              0);
    return ReadFile(dir / out / "tracks.csv");
  };
  const std::string seed1 = run("", "a"), seed7 = run("--seed 7", "b");
  ASSERT_NE(seed1, seed7);
  EXPECT_EQ(run("--config " + config.string(), "c"), seed7);
  EXPECT_EQ(run("--config " + config.string() + " --seed 1", "d"), seed1);
}

TEST(PointingTrack, BadConfigExitsWithTwoNamingTheKey) {
  const testing::ScratchDir dir;
  const fs::path config = dir.Write("config.yml", "tracker:\n  skin:\n    min_lumaa: 20\n");
  EXPECT_EQ(RunTrack("--frames 5 --config " + config.string() + " --out " + (dir / "out").string(),
                     dir / "err.txt"),
            2);
  const std::string err = ReadFile(dir / "err.txt");
  EXPECT_NE(err.find("tracker.skin.min_lumaa"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "out" / "tracks.csv"));
}

}  // namespace
}  // namespace pointing
