// Issue 8: the cascade allocates nothing per frame in the steady state. Eigen's dynamic matrices
// take their memory from malloc, which the pipeline's counting operator new does not see, so this
// test counts malloc itself: the executable's malloc interposes glibc's (not built with the
// sanitizers, whose own allocator replaces malloc).
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <memory>

#include "hmm/cascade.h"
#include "hmm/model_io.h"

extern "C" void* __libc_malloc(std::size_t size);  // glibc

namespace {
thread_local bool counting = false;
thread_local long mallocs = 0;
}  // namespace

extern "C" void* malloc(std::size_t size) {
  if (counting) ++mallocs;
  return __libc_malloc(size);
}

namespace pointing::hmm {
namespace {

BodyFrame Frame(int k) {
  const double t = 0.1 * k;
  BodyFrame f;
  f.time_s = t;
  f.head_camera = Eigen::Vector3d(0.0, -0.3, 3.0);
  f.left_hand_camera = Eigen::Vector3d(0.2, 0.45, 3.05);
  f.right_hand_camera =
      Eigen::Vector3d(-0.3, 0.3 - 0.4 * std::sin(0.3 * t), 2.9 - 0.2 * std::sin(0.2 * t));
  return f;
}

long SteadyStateMallocs(const CascadeOptions& options) {
  auto stage1 = std::make_shared<const HemisphereModel>(
      LoadHemisphereModel(POINTING_SOURCE_DIR "/models/hemisphere.yml"));
  auto stage2 = std::make_shared<const SpottingModel>(
      LoadSpottingModel(POINTING_SOURCE_DIR "/models/spotting.yml"));
  Cascade cascade(stage1, stage2, options);
  for (int k = 0; k < 50; ++k) cascade.Process(Frame(k));  // warm-up: buffers sized
  int windows = 0;
  mallocs = 0;
  counting = true;
  for (int k = 50; k < 250; ++k) windows += cascade.Process(Frame(k)).log_likelihoods.has_value();
  counting = false;
  EXPECT_EQ(windows, 200);  // stage 2 scored every frame
  return mallocs;
}

TEST(CascadeMalloc, SteadyStateAllocatesNothingOnline) {
  CascadeOptions online;
  online.output_window = false;  // as pointing::CascadePhaseProvider runs it
  EXPECT_EQ(SteadyStateMallocs(online), 0);
}

// The counter sees Eigen's allocations: with the window copied out (training), one per frame.
TEST(CascadeMalloc, CountsTheWindowCopyOfTraining) {
  EXPECT_EQ(SteadyStateMallocs(CascadeOptions{}), 200);
}

}  // namespace
}  // namespace pointing::hmm
