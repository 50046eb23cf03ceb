// pointing-eval on bad input (issue 7, "Bad input"): a missing column, an unknown phase name and
// non-monotonic time stop it with exit code 2 and one line naming the file; a take without labels
// and a subject with one take are warnings naming what was skipped.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dataset/io.h"
#include "eval/evaluate.h"
#include "support/scratch_dir.h"
#include "synthetic_takes.h"
#include "training/training.h"

namespace pointing::eval {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string stderr_text;
};

CliRun RunEval(const std::string& args, const fs::path& work) {
  const fs::path err = work / "stderr.txt";
  const std::string cmd = std::string(POINTING_EVAL_BINARY) + " " + args + " > " +
                          (work / "stdout.txt").string() + " 2> " + err.string();
  const int status = std::system(cmd.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  run.stderr_text = s.str();
  return run;
}

class EvalCli : public ::testing::Test {
 protected:
  void SetUp() override {
    data_ = work_ / "data";
    dataset::Dataset d = testing::MakeDataset(2);
    fs::create_directories(data_);
    dataset::WriteScene(data_ / "scene.yml", d.scene);
    for (auto& take : d.takes) {
      take.dir = data_ / take.subject / take.name;
      dataset::WriteTake(take);
    }
    training::SaveModels(work_ / "models", MakeTrainer()(d, {"s1", "s2"}));
  }

  // Replaces line `line` (0 = the header) of `file` with `with`.
  void EditLine(const fs::path& file, int line, const std::string& with) {
    std::ifstream in(file);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    in.close();
    lines.at(line) = with;
    std::ofstream out(file);
    for (const auto& l : lines) out << l << "\n";
  }
  std::string ReadLine(const fs::path& file, int line) {
    std::ifstream in(file);
    std::string l;
    for (int i = 0; i <= line; ++i) std::getline(in, l);
    return l;
  }
  std::string Args() const {
    return "--data " + data_.string() + " --report " + (work_ / "report").string() + " --models " +
           (work_ / "models").string() + " --no-plots";
  }

  const pointing::testing::ScratchDir scratch_;  // per process and test, gone with the fixture
  const fs::path work_ = scratch_.path();
  fs::path data_;
};

TEST_F(EvalCli, ScoresAGoodDataset) {
  const CliRun run = RunEval(Args(), work_);
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  EXPECT_TRUE(fs::exists(work_ / "report" / "report.json"));
}

TEST_F(EvalCli, MissingColumnIsAnErrorNamingTheFile) {
  const fs::path tracks = data_ / "s1" / "take_1" / "tracks.csv";
  std::string header = ReadLine(tracks, 0);
  header.replace(header.find("head_z"), 6, "head_q");
  EditLine(tracks, 0, header);
  const CliRun run = RunEval(Args(), work_);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.stderr_text.find(tracks.string()), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("head_z"), std::string::npos) << run.stderr_text;
}

TEST_F(EvalCli, UnknownPhaseIsAnErrorNamingTheFile) {
  const fs::path labels = data_ / "s2" / "take_2" / "labels.csv";
  std::string row = ReadLine(labels, 5);
  row.replace(row.find("non_gesture"), 11, "pointing");
  EditLine(labels, 5, row);
  const CliRun run = RunEval(Args(), work_);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.stderr_text.find(labels.string()), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("pointing"), std::string::npos) << run.stderr_text;
}

TEST_F(EvalCli, NonMonotonicTimeIsAnErrorNamingTheFile) {
  const fs::path tracks = data_ / "s1" / "take_2" / "tracks.csv";
  std::string row = ReadLine(tracks, 10);  // frame 9 at t = 0.9 s -> t = 0.1 s
  const auto comma = row.find(',');
  const auto comma2 = row.find(',', comma + 1);
  std::string edited = row.substr(0, comma + 1);
  edited.append("0.1").append(row.substr(comma2));
  row = edited;
  EditLine(tracks, 10, row);
  const CliRun run = RunEval(Args(), work_);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.stderr_text.find(tracks.string()), std::string::npos) << run.stderr_text;
}

TEST_F(EvalCli, UnlabelledTakeAndSingleTakeSubjectAreWarnings) {
  const fs::path take = data_ / "s2" / "take_1";
  fs::remove(take / "labels.csv");
  const CliRun run = RunEval(Args(), work_);
  EXPECT_EQ(run.exit_code, 0) << run.stderr_text;
  std::string skipped = "skipping ";
  skipped.append(take.string());
  EXPECT_NE(run.stderr_text.find(skipped), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("subject s2 has a single labelled take"), std::string::npos)
      << run.stderr_text;
}

TEST_F(EvalCli, BadOptionsExitWithTwo) {
  EXPECT_EQ(RunEval("--data " + data_.string(), work_).exit_code, 2);  // no --report
  const CliRun run = RunEval(Args() + " --default-estimator laser", work_);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.stderr_text.find("laser"), std::string::npos) << run.stderr_text;
  EXPECT_EQ(RunEval(Args() + " --bogus", work_).exit_code, 2);
  const CliRun missing =
      RunEval("--data " + data_.string() + " --report " + (work_ / "r").string() + " --models " +
                  (work_ / "nowhere").string(),
              work_);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.stderr_text.find("nowhere"), std::string::npos) << missing.stderr_text;
}

// The report is written after the run: a --report that cannot take it fails first, before the
// dataset and the models are read (until 2026-12-21 only after the whole evaluation).
TEST_F(EvalCli, UnusableReportFailsBeforeTheRun) {
  std::ofstream(work_ / "a_file") << "x";
  const fs::path report = work_ / "a_file" / "report";
  const CliRun run = RunEval("--data " + (work_ / "no_dataset").string() + " --report " +
                                 report.string() + " --models " + (work_ / "nowhere").string(),
                             work_);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.stderr_text.rfind(
                "pointing-eval: " + report.string() + ": cannot create the report folder", 0),
            0u)
      << run.stderr_text;
}

}  // namespace
}  // namespace pointing::eval
