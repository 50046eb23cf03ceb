// Issue 5 acceptance on the simulator's crossing fault take rendered in memory at 640x480: no
// left/right swap where the hands cross in front of the body (--scenario crossing).
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "rendered_take.h"

namespace pointing::track {
namespace {

using testing::Part;
using testing::Track;
using testing::TrackedTake;
using testing::Truth;

// Where the hands cross in front of the body an observed hand is never the other one: while the
// true hands are more than 0.2 m apart, an estimate nearer the other hand's truth (by 0.1 m) is a
// swap.
TEST(RenderedTakes, CrossingHandsDoNotSwap) {
  const TrackedTake t = Track(sim::Scenario::kCrossing, 1, 0, 2);
  int crossing_frames = 0, swaps = 0, checked = 0;
  for (std::size_t k = 0; k < t.states.size(); ++k) {
    const dataset::TrackRow& truth = t.take.truth[k];
    bool crossing = false;
    for (const auto& f : t.take.script.faults) {
      crossing |= f.kind == "crossing" && truth.time_s >= f.start_s && truth.time_s <= f.end_s;
    }
    crossing_frames += crossing;
    if (!truth.left_hand || !truth.right_hand) continue;
    if ((*truth.left_hand - *truth.right_hand).norm() < 0.2) continue;
    for (int i : {1, 2}) {
      const PartState& part = Part(t.states[k], i);
      if (!part.observed()) continue;
      ++checked;
      const double own = (part.p_camera - *Truth(truth, i)).norm();
      const double other = (part.p_camera - *Truth(truth, 3 - i)).norm();
      if (other + 0.1 < own) {
        ++swaps;
        std::printf("swap: frame %zu hand %d own %.2f other %.2f\n", k, i, own, other);
      }
    }
  }
  std::printf("%zu frames, %d in crossing episodes, %d hand estimates checked, %d swaps\n",
              t.states.size(), crossing_frames, checked, swaps);
  ASSERT_GT(crossing_frames, 10);
  EXPECT_GT(checked, static_cast<int>(t.states.size()));  // both hands observed most of the time
  EXPECT_EQ(swaps, 0);
}

}  // namespace
}  // namespace pointing::track
