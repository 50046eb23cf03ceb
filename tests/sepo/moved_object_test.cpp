// End to end on SEPO's moved-object take (issue 10 acceptance): a simulated person points at a
// cereal box on a table 2.4 m from the camera, confirms by raising the other hand and lowers it;
// the box is then carried out of the view. The interface runs on the rendered stereo pair (SGBM
// for depth), the tracker-level body (tracks.csv with its noise) for the confirmation and the
// labelled phase as a stand-in for the cascade's. The pointing ray goes from the true face
// through the labelled target (an oracle ray), so the test isolates the tracker: with this
// take's noisy head-hand ray the hit point lands on the table 20 cm from the box, and a
// tracker started there follows the table (measured; docs/sepo.md). Pointing accuracy is
// pointing-eval's `sepo` figure (docs/sepo.md).
#include <gtest/gtest.h>

#include <map>

#include "direction/estimators.h"
#include "moved_take.h"
#include "sepo/interface.h"

namespace pointing::sepo {
namespace {

TEST(SepoMovedObject, TrackerFollowsTheCarriedObjectAndReportsLossWhenItLeavesTheView) {
  const MovedTake moved;
  ASSERT_TRUE(moved.take.motion);

  const StereoGeometry geometry{moved.camera.focal_px, moved.camera.cx_px, moved.camera.cy_px,
                                moved.camera.baseline_m};
  SepoInterface sepo(geometry);
  const auto& labels = *moved.simulated.take.labels;

  std::vector<SepoEvent> events;
  int initial_pixels = 0, checked = 0, lost_frame = -1, lost_visible = -1;
  double max_error_m = 0.0, sum_error_m = 0.0;
  sim::RenderSepoTake(
      moved.take, moved.simulated, moved.camera, moved.render_options, moved.render_seed,
      [&](std::size_t k, const sim::RenderedFrame& frame, const sim::SepoObjectTruth& truth) {
        if (k == 0) initial_pixels = truth.visible_pixels;
        SepoFrame f;
        f.frame = static_cast<std::int64_t>(k);
        f.time_s = moved.simulated.take.tracks[k].time_s;
        f.body.parts = direction::BodyParts::FromTrackRow(moved.simulated.take.tracks[k]);
        f.body.phase = labels[k].phase;  // stand-in for the cascade's phase
        f.body.pointing_hand = moved.subject.handedness;
        const dataset::TrackRow& truth_row = moved.simulated.truth[k];
        if (labels[k].target_point && truth_row.head) {
          direction::Ray ray = direction::Ray::FromDirection(
              *truth_row.head, *labels[k].target_point - *truth_row.head);
          const auto& hand = moved.subject.handedness == dataset::Hand::kLeft
                                 ? truth_row.left_hand
                                 : truth_row.right_hand;
          ray.reach_m = hand ? (*hand - *truth_row.head).norm() : 0.0;
          f.ray_camera = ray;
        }
        f.images.left_bgr = frame.left;
        f.images.right_bgr = frame.right;  // depth by SGBM inside the interface
        const SepoOutput out = sepo.Step(f);
        for (const SepoEvent& e : out.events) {
          events.push_back(e);
          if (e.type == SepoEventType::kTracking && truth.visible_center_camera &&
              truth.visible_pixels >= initial_pixels / 2) {
            const double error = (*e.p_camera - *truth.visible_center_camera).norm();
            max_error_m = std::max(max_error_m, error);
            sum_error_m += error;
            ++checked;
          }
          if (e.type == SepoEventType::kTrackingLost && lost_frame < 0) {
            lost_frame = static_cast<int>(k);
            lost_visible = truth.visible_pixels;
          }
        }
      });
  std::map<SepoEventType, int> count;
  for (const auto& e : events) ++count[e.type];
  ASSERT_EQ(count[SepoEventType::kSelectionConfirmed], 1);
  const SepoEvent& confirmed = events.front();
  ASSERT_EQ(confirmed.type, SepoEventType::kSelectionConfirmed);
  ASSERT_TRUE(confirmed.ray_camera)
      << "no pointing ray at the confirmation (frame " << confirmed.frame << ")";
  ASSERT_TRUE(confirmed.p_camera) << "the confirmed ray met no depth: origin "
                                  << confirmed.ray_camera->origin.transpose() << " direction "
                                  << confirmed.ray_camera->direction.transpose() << " frame "
                                  << confirmed.frame;
  // The object moves for object_travel_m / speed = 4.8 s (48 frames): most of it is tracked.
  EXPECT_GE(checked, 30);
  RecordProperty("max_error_cm", std::to_string(100 * max_error_m));
  RecordProperty("mean_error_cm", std::to_string(checked ? 100 * sum_error_m / checked : 0));
  std::printf(
      "tracked %d frames with >= half the box visible: mean error %.1f cm, max %.1f cm; "
      "hit point %.3f %.3f %.3f; lost at frame %d (%d of %d box pixels visible)\n",
      checked, checked ? 100 * sum_error_m / checked : 0.0, 100 * max_error_m,
      confirmed.p_camera->x(), confirmed.p_camera->y(), confirmed.p_camera->z(), lost_frame,
      lost_visible, initial_pixels);
  EXPECT_LE(max_error_m, 0.05);  // issue 10: <= 5 cm at 2 m
  ASSERT_EQ(count[SepoEventType::kTrackingLost], 1);
  // Lost only once the box is leaving the view (less than half of it visible).
  EXPECT_LT(lost_visible, initial_pixels / 2);
  EXPECT_EQ(events.back().type, SepoEventType::kTrackingLost);
}

}  // namespace
}  // namespace pointing::sepo
