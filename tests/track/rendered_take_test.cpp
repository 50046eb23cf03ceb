// Issue 5 acceptance on plain cascade takes rendered in memory at 640x480 (src/sim): 3D errors
// against the renderer's truth. Label slow: each take renders and tracks 200-350 frames. The
// figures for all twelve subjects are in docs/tracking.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "rendered_take.h"

namespace pointing::track {
namespace {

using testing::InView;
using testing::Median;
using testing::Part;
using testing::Track;
using testing::TrackedTake;
using testing::Truth;

// Issue 5: face median <= 5 cm, hands median <= 8 cm on rendered 640x480 takes at 2-3.5 m.
// Subjects s03 and s06 of the seed-1 corpus (indexes 2 and 5).
TEST(RenderedTakes, MediansMeetTheAcceptanceAt640) {
  for (int subject : {2, 5}) {
    const TrackedTake t = Track(sim::Scenario::kNone, 12, subject, 1);
    std::vector<double> errors[3];
    int observed[3] = {0, 0, 0}, in_view[3] = {0, 0, 0};
    for (std::size_t k = 0; k < t.states.size(); ++k) {
      for (int i = 0; i < 3; ++i) {
        const auto& truth = Truth(t.take.truth[k], i);
        in_view[i] += InView(t.camera, truth, 4);
        if (!Part(t.states[k], i).observed() || !truth) continue;
        ++observed[i];
        errors[i].push_back((Part(t.states[k], i).p_camera - *truth).norm());
      }
    }
    std::printf(
        "subject %d: %zu frames; median head %.3f left %.3f right %.3f m; observed %d/%d "
        "%d/%d %d/%d\n",
        subject, t.states.size(), Median(errors[0]), Median(errors[1]), Median(errors[2]),
        observed[0], in_view[0], observed[1], in_view[1], observed[2], in_view[2]);
    EXPECT_LE(Median(errors[0]), 0.05) << "subject " << subject;
    EXPECT_LE(Median(errors[1]), 0.08) << "subject " << subject;
    EXPECT_LE(Median(errors[2]), 0.08) << "subject " << subject;
    // Most frames observed: a tracker that reports nothing must not pass.
    for (int i = 0; i < 3; ++i) EXPECT_GE(observed[i], in_view[i] / 2) << "part " << i;
  }
}

}  // namespace
}  // namespace pointing::track
