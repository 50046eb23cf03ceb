// Corpus-sized checks (labelled slow): the 12-subject corpus's counts and difficulty.
#include <gtest/gtest.h>

#include <filesystem>

#include "dataset/io.h"
#include "sim/check.h"
#include "sim/simulator.h"
#include "support/scratch_dir.h"

namespace pointing::sim {
namespace {

namespace fs = std::filesystem;

// The difficulty the issue asks for: with tracker noise at 320x240, the plain head-hand line is
// within +-30 % of the paper's errors (Sec. 6.2: 14.6 deg large, 37.2 deg small).
TEST(Check, HeadHandErrorsMatchThePaper) {
  const testing::ScratchDir scratch_root("corpus");
  const fs::path root = scratch_root.path();
  SimulatorOptions o;  // 12 subjects, markers + 2 cascade takes
  const SimulationSummary summary = Simulator(o).Write(root);
  EXPECT_GE(summary.stage1_gestures, 2000);
  EXPECT_GE(summary.stage2_gestures, 240);
  const CheckResult r = CheckPointing(dataset::ReadDataset(root));
  const LineErrors large = r.per_scale.at("large"), small = r.per_scale.at("small");
  EXPECT_NEAR(large.head_hand_deg, 14.6, 0.3 * 14.6);
  EXPECT_NEAR(small.head_hand_deg, 37.2, 0.3 * 37.2);
  EXPECT_GT(large.gestures, 1000);
  EXPECT_GT(small.gestures, 400);
}

}  // namespace
}  // namespace pointing::sim
