// Issue 5 acceptance on the simulator's crossing fault take rendered in memory at 640x480: no
// left/right swap where the hands cross in front of the body (--scenario crossing).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

#include "rendered_take.h"

namespace pointing::track {
namespace {

using testing::Part;
using testing::Track;
using testing::TrackedTake;
using testing::Truth;

struct CrossingCount {
  int crossing_frames = 0, checked = 0, swaps = 0;
};

// Where the hands cross in front of the body an observed hand is never the other one: while the
// true hands are more than 0.2 m apart, an estimate nearer the other hand's truth (by 0.1 m) is a
// swap.
CrossingCount CountSwaps(const TrackedTake& t) {
  CrossingCount c;
  for (std::size_t k = 0; k < t.states.size(); ++k) {
    const dataset::TrackRow& truth = t.take.truth[k];
    bool crossing = false;
    for (const auto& f : t.take.script.faults) {
      crossing |= f.kind == "crossing" && truth.time_s >= f.start_s && truth.time_s <= f.end_s;
    }
    c.crossing_frames += crossing;
    if (!truth.left_hand || !truth.right_hand) continue;
    if ((*truth.left_hand - *truth.right_hand).norm() < 0.2) continue;
    for (int i : {1, 2}) {
      const PartState& part = Part(t.states[k], i);
      if (!part.observed()) continue;
      ++c.checked;
      const double own = (part.p_camera - *Truth(truth, i)).norm();
      const double other = (part.p_camera - *Truth(truth, 3 - i)).norm();
      if (other + 0.1 < own) {
        ++c.swaps;
        if (std::getenv("POINTING_TEST_VERBOSE"))
          std::printf("swap: frame %zu hand %d own %.2f other %.2f\n", k, i, own, other);
      }
    }
  }
  return c;
}

// The particle filters are chaotic: one tracker seed passing is luck (before the hands'
// ambiguity rule, seeds 1-4 gave 0 / 131 / 458 / 152 swaps), so the take is tracked with eight.
// POINTING_TRACKER_SEED=N tracks with seed N only.
TEST(RenderedTakes, CrossingHandsDoNotSwap) {
  std::vector<std::uint64_t> seeds{1, 2, 3, 4, 5, 6, 7, 8};
  if (const char* env = std::getenv("POINTING_TRACKER_SEED"))
    seeds = {std::strtoull(env, nullptr, 10)};
  for (const std::uint64_t seed : seeds) {
    const TrackedTake t = Track(sim::Scenario::kCrossing, 1, 0, 2, seed);
    const CrossingCount c = CountSwaps(t);
    std::printf(
        "tracker seed %llu: %zu frames, %d in crossing episodes, %d hand estimates checked, %d "
        "swaps\n",
        static_cast<unsigned long long>(seed), t.states.size(), c.crossing_frames, c.checked,
        c.swaps);
    ASSERT_GT(c.crossing_frames, 10);
    // Both hands observed most of the time.
    EXPECT_GT(c.checked, static_cast<int>(t.states.size())) << "tracker seed " << seed;
    EXPECT_EQ(c.swaps, 0) << "tracker seed " << seed;
  }
}

}  // namespace
}  // namespace pointing::track
