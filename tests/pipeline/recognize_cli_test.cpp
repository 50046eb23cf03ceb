// pointing-recognize as a user runs it on the shipped sample's tracks: --evaluate to a file and to
// stdout give the same scores, and bad arguments are one line with exit code 2 before any take is
// read.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "support/scratch_dir.h"

namespace pointing {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

CliRun Recognize(const std::string& arguments, const testing::ScratchDir& dir) {
  const std::string command = std::string(POINTING_RECOGNIZE_BIN) + " " + arguments + " > " +
                              (dir / "stdout.txt").string() + " 2> " +
                              (dir / "stderr.txt").string();
  const int status = std::system(command.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(dir / "stdout.txt"),
          Slurp(dir / "stderr.txt")};
}

const std::string kTake = std::string(POINTING_SOURCE_DIR) + "/data/sample/s01/take01";

TEST(PointingRecognize, EvaluateWritesTheSameScoresToAFileAsToStdout) {
  const testing::ScratchDir dir;
  const fs::path file = dir / "scores.json";
  const CliRun to_file =
      Recognize(kTake + " --evaluate " + file.string() + " --events /dev/null", dir);
  ASSERT_EQ(to_file.exit_code, 0) << to_file.err;
  const CliRun to_stdout = Recognize(kTake + " --evaluate -", dir);
  ASSERT_EQ(to_stdout.exit_code, 0) << to_stdout.err;
  const nlohmann::json scores = nlohmann::json::parse(Slurp(file));
  EXPECT_EQ(scores, nlohmann::json::parse(to_stdout.out));
  for (const char* e : {"head_hand", "shoulder_hand", "elbow_hand", "projection", "hmm",
                        "hmm_posterior", "forearm_projection"})
    EXPECT_TRUE(scores["estimators"].contains(e)) << e;
}

// The scores are written after the last take; before 2026-12-21 an unusable --evaluate path
// failed only then, after the whole dataset.
TEST(PointingRecognize, UnusableEvaluatePathFailsBeforeAnyTakeIsRead) {
  const testing::ScratchDir dir;
  const fs::path file = dir.Write("a_file", "x");
  const CliRun run = Recognize("/no/such/take --evaluate " + (file / "scores.json").string(), dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err.rfind("pointing-recognize: " + (file / "scores.json").string() +
                              ": cannot write: Not a directory",
                          0),
            0u)
      << run.err;
}

TEST(PointingRecognize, BadArgumentsAreOneLineAndExitTwo) {
  const testing::ScratchDir dir;
  const CliRun missing = Recognize("/no/such/take", dir);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(missing.err, "pointing-recognize: /no/such/take: not a take folder\n");
  const CliRun phases = Recognize(kTake + " --phases guess", dir);
  EXPECT_EQ(phases.exit_code, 2);
  EXPECT_NE(phases.err.find("--phases must be cascade, labels or auto"), std::string::npos)
      << phases.err;
}

}  // namespace
}  // namespace pointing
