// End to end on SEPO's moved-object take through the onboard chain (issue 10 acceptance), as
// `pointing-robot --confirm raise-other-hand` runs it: the rendered stereo frames ->
// track::BodyTracker -> pipeline::Recognizer with the cascade and the shipped models/ (SEPO's
// confirming-hand rule on) -> SepoInterface on the left and right images. Unlike
// moved_object_test.cpp nothing comes from the simulator's labels or tracks. Label pending: it
// does not pass yet (docs/sepo.md says why, measured).
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>

#include "hmm/body.h"
#include "moved_take.h"
#include "pipeline/cascade_provider.h"
#include "pipeline/config.h"
#include "pipeline/recognizer.h"
#include "pipeline/tools/sepo_frame.h"
#include "sepo/interface.h"
#include "track/body_tracker.h"

namespace pointing::sepo {
namespace {

TEST(SepoMovedObjectChain, OnboardChainConfirmsTracksAndLosesTheCarriedObject) {
  const MovedTake moved;
  ASSERT_TRUE(moved.take.motion);

  const detect::StereoCamera tracker_camera{moved.camera.focal_px, moved.camera.cx_px,
                                            moved.camera.cy_px,    moved.camera.baseline_m,
                                            moved.camera.width_px, moved.camera.height_px};
  track::BodyTrackerOptions tracker_options;  // as pointing-robot --confirm raise-other-hand
  tracker_options.depth.match_left_border = true;
  tracker_options.person.keep_cut_by_band = true;
  track::BodyTracker tracker(tracker_camera, tracker_options);
  hmm::CascadeOptions cascade_options;
  cascade_options.body.confirming_raise_deg = hmm::kSepoConfirmingRaiseDeg;
  const dataset::Scene& scene = moved.take.script.scene;
  pipeline::Recognizer recognizer(
      scene,
      std::make_unique<pipeline::CascadePhaseProvider>(
          std::filesystem::path(POINTING_SOURCE_DIR) / "models", scene, cascade_options),
      pipeline::ToolRecognizerOptions("", "", pipeline::OnboardRecognizerOptions()));
  SepoInterface sepo(StereoGeometry{moved.camera.focal_px, moved.camera.cx_px, moved.camera.cy_px,
                                    moved.camera.baseline_m});

  std::vector<SepoEvent> events;
  int initial_pixels = 0, checked = 0, lost_visible = -1;
  int head_frames = 0, hand_frames[2] = {0, 0}, raised_frames = 0, point_to_frames = 0;
  int other_raised = 0, other_raised_in_view = 0;
  // Tracked hand errors against the truth on labelled point_to frames: sum (m), frames.
  double hand_error_m[2] = {0, 0};
  int hand_error_frames[2] = {0, 0};
  double max_error_m = 0.0, sum_error_m = 0.0;
  sim::RenderSepoTake(
      moved.take, moved.simulated, moved.camera, moved.render_options, moved.render_seed,
      [&](std::size_t k, const sim::RenderedFrame& frame, const sim::SepoObjectTruth& truth) {
        if (k == 0) initial_pixels = truth.visible_pixels;
        track::FrameInput input;
        input.frame = static_cast<std::int64_t>(k);
        input.time_s = moved.simulated.take.tracks[k].time_s;
        input.left = frame.left;
        input.right = frame.right;
        const dataset::TrackRow row = track::ToTrackRow(tracker.Process(input));
        const pipeline::RecognizedFrame& recognized = recognizer.Process(row);
        SepoFrame f = pipeline::ToSepoFrame(recognized, row);
        f.images.left_bgr = frame.left;
        f.images.right_bgr = frame.right;
        const SepoOutput out = sepo.Step(f);
        // Where the chain stands (printed below, to say why when it fails).
        head_frames += row.head.has_value();
        hand_frames[0] += row.left_hand.has_value();
        hand_frames[1] += row.right_hand.has_value();
        point_to_frames += recognized.estimate.phase == dataset::Phase::kPointTo;
        raised_frames += out.selection.other_hand_raised;
        // The confirming hand's truth: over its shoulder, and at least 8 px inside the image.
        const dataset::TrackRow& t = moved.simulated.truth[k];
        if ((*moved.simulated.take.labels)[k].phase == dataset::Phase::kPointTo) {
          const std::optional<Eigen::Vector3d>* tracked[2] = {&row.left_hand, &row.right_hand};
          const std::optional<Eigen::Vector3d>* truth_hand[2] = {&t.left_hand, &t.right_hand};
          for (int h = 0; h < 2; ++h) {
            if (!*tracked[h] || !*truth_hand[h]) continue;
            hand_error_m[h] += (**tracked[h] - **truth_hand[h]).norm();
            ++hand_error_frames[h];
          }
        }
        const bool left_confirms = moved.subject.handedness != dataset::Hand::kLeft;
        const auto& hand = left_confirms ? t.left_hand : t.right_hand;
        const auto& shoulder = left_confirms ? t.left_shoulder : t.right_shoulder;
        if (hand && shoulder && hand->y() < shoulder->y()) {
          ++other_raised;
          const Eigen::Vector2d uv = moved.camera.Project(*hand);
          other_raised_in_view += uv.x() >= 8 && uv.x() < moved.camera.width_px - 8 &&
                                  uv.y() >= 8 && uv.y() < moved.camera.height_px - 8;
        }
        for (const SepoEvent& e : out.events) {
          events.push_back(e);
          if (e.type == SepoEventType::kTracking && e.p_camera && truth.visible_center_camera &&
              truth.visible_pixels >= initial_pixels / 2) {
            const double error = (*e.p_camera - *truth.visible_center_camera).norm();
            max_error_m = std::max(max_error_m, error);
            sum_error_m += error;
            ++checked;
          }
          if (e.type == SepoEventType::kTrackingLost && lost_visible < 0)
            lost_visible = truth.visible_pixels;
        }
      });
  std::map<SepoEventType, int> count;
  for (const auto& e : events) ++count[e.type];
  std::printf(
      "%zu frames: tracked head %d, left hand %d, right hand %d (on labelled point_to frames "
      "%d and %d, mean error %.0f / %.0f cm); cascade point_to %d; the "
      "confirming hand over its shoulder %d frames (truth), %d of them 8 px inside the image; "
      "seen raised by the state machine %d; events: %d selection_confirmed, %d tracking (%d "
      "checked, mean error %.1f cm, max %.1f cm), %d tracking_lost\n",
      moved.simulated.take.tracks.size(), head_frames, hand_frames[0], hand_frames[1],
      hand_error_frames[0], hand_error_frames[1],
      hand_error_frames[0] ? 100 * hand_error_m[0] / hand_error_frames[0] : 0.0,
      hand_error_frames[1] ? 100 * hand_error_m[1] / hand_error_frames[1] : 0.0, point_to_frames,
      other_raised, other_raised_in_view, raised_frames, count[SepoEventType::kSelectionConfirmed],
      count[SepoEventType::kTracking], checked, checked ? 100 * sum_error_m / checked : 0.0,
      100 * max_error_m, count[SepoEventType::kTrackingLost]);
  ASSERT_EQ(count[SepoEventType::kSelectionConfirmed], 1);
  ASSERT_EQ(events.front().type, SepoEventType::kSelectionConfirmed);
  ASSERT_TRUE(events.front().p_camera) << "the confirmed ray met no depth";
  // The object moves for object_travel_m / speed (48 frames): most of it is tracked.
  EXPECT_GE(checked, 30);
  EXPECT_LE(max_error_m, 0.05);  // issue 10: <= 5 cm at 2 m
  ASSERT_EQ(count[SepoEventType::kTrackingLost], 1);
  EXPECT_LT(lost_visible, initial_pixels / 2);  // lost only as it leaves the view
  EXPECT_EQ(events.back().type, SepoEventType::kTrackingLost);
}

}  // namespace
}  // namespace pointing::sepo
