// Issue 5 acceptance on the simulator's fault takes rendered in memory at 640x480: recovery within
// 10 frames after a hand leaves the view and comes back (--scenario leave_view). Label slow; run
// with `ctest -L slow -R track_fault` (docs/tracking.md has the measured figures).
// Crossing hands: rendered_crossing_test.cpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "rendered_take.h"

namespace pointing::track {
namespace {

using testing::InView;
using testing::Part;
using testing::Track;
using testing::TrackedTake;
using testing::Truth;

// A hand stretched out of the view (hand_out_of_view episodes) is tracked again, within 8 cm,
// at most 10 frames after it is back in the image.
TEST(RenderedTakes, HandRecoversWithinTenFramesAfterLeavingTheView) {
  const TrackedTake t = Track(sim::Scenario::kLeaveView, 1, 0, 2);
  int episodes = 0;
  for (const auto& f : t.take.script.faults) {
    if (f.kind != "hand_out_of_view") continue;
    // The hand that left: out of the image in the middle of the episode.
    std::size_t mid = 0;
    while (mid + 1 < t.states.size() && t.take.truth[mid].time_s < 0.5 * (f.start_s + f.end_s))
      ++mid;
    for (int i : {1, 2}) {
      if (InView(t.camera, Truth(t.take.truth[mid], i), 0)) continue;
      ++episodes;
      // Back: the first frame after mid with the hand well inside the image.
      std::size_t back = mid;
      while (back < t.states.size() && !InView(t.camera, Truth(t.take.truth[back], i), 20)) ++back;
      ASSERT_LT(back, t.states.size()) << "the hand never comes back";
      std::size_t recovered = back;
      while (recovered < t.states.size()) {
        const PartState& part = Part(t.states[recovered], i);
        const auto& truth = Truth(t.take.truth[recovered], i);
        if (part.observed() && truth && (part.p_camera - *truth).norm() < 0.08) break;
        ++recovered;
      }
      std::printf("hand %d out at frame %zu, back at %zu, recovered at %zu\n", i, mid, back,
                  recovered);
      EXPECT_LE(recovered - back, 10u) << "hand " << i << " back at frame " << back;
    }
  }
  EXPECT_GE(episodes, 1);
}

}  // namespace
}  // namespace pointing::track
