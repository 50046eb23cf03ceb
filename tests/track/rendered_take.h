// Takes of the simulator's renderer (src/sim) rendered in memory at 640x480 and tracked, for the
// issue 5 acceptance tests (rendered_take_test.cpp, rendered_fault_test.cpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string_view>
#include <vector>

#include <spdlog/spdlog.h>

#include "sim/renderer.h"
#include "sim/simulator.h"
#include "track/body_tracker.h"

namespace pointing::track::testing {

struct TrackedTake {
  sim::SimulatedTake take;
  std::vector<BodyState> states;  ///< one per frame
  detect::StereoCamera camera;
};

/// Simulates subject `subject` (0-based) of a 640x480 dataset of `subjects` people, renders every
/// frame and runs the tracker over it.
inline TrackedTake Track(sim::Scenario scenario, int subjects, int subject, std::uint64_t seed,
                         std::uint64_t tracker_seed = 1) {
  sim::SimulatorOptions so;
  so.subjects = subjects;
  so.seed = seed;
  so.resolution = "640x480";
  so.markers = false;
  so.cascade_takes = 1;
  so.gestures_per_take = 3;
  so.scenario = scenario;
  const sim::Simulator simulator(so);
  const std::vector<sim::TakeScript> scripts = simulator.Scripts();
  TrackedTake out;
  out.take = simulator.Simulate(scripts.at(subject));
  const sim::StereoCameraModel& c = simulator.camera();
  out.camera = {c.focal_px, c.cx_px, c.cy_px, c.baseline_m, c.width_px, c.height_px};
  sim::Renderer renderer(simulator.world(), c, sim::RenderOptions{}, seed + 17);
  renderer.SetSubject(out.take.script.subject);
  // POINTING_TEST_VERBOSE=2: the tracker's debug log too (its decisions, on stderr).
  const char* verbose = std::getenv("POINTING_TEST_VERBOSE");
  if (verbose && std::string_view(verbose) == "2") spdlog::set_level(spdlog::level::debug);
  BodyTrackerOptions tracker_options;
  tracker_options.seed = tracker_seed;
  BodyTracker tracker(out.camera, tracker_options);
  sim::RenderedFrame frame;
  for (std::size_t k = 0; k < out.take.poses.size(); ++k) {
    renderer.Render(out.take.poses[k], &frame);
    FrameInput in;
    in.frame = static_cast<std::int64_t>(k);
    in.time_s = out.take.truth[k].time_s;
    in.left = frame.left;
    in.right = frame.right;
    out.states.push_back(tracker.Process(in));
    if (std::getenv("POINTING_TEST_VERBOSE")) {
      const BodyState& b = out.states.back();
      const dataset::TrackRow& g = out.take.truth[k];
      std::printf("%zu%s", k, b.detection_ran ? " D" : (b.hand_detection_ran ? " h" : "  "));
      for (int i = 0; i < 3; ++i) {
        const PartState& p = i == 0 ? b.head : (i == 1 ? b.left_hand : b.right_hand);
        const auto& q = i == 0 ? g.head : (i == 1 ? g.left_hand : g.right_hand);
        if (q) std::printf(" T(%.2f %.2f %.2f)", q->x(), q->y(), q->z());
        if (p.observed())
          std::printf(" E(%.2f %.2f %.2f c%.2f)", p.p_camera.x(), p.p_camera.y(), p.p_camera.z(),
                      p.confidence);
      }
      std::printf("\n");
    }
  }
  return out;
}

inline double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::infinity();
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

inline const PartState& Part(const BodyState& s, int i) {
  return i == 0 ? s.head : (i == 1 ? s.left_hand : s.right_hand);
}
inline const dataset::OptionalPoint& Truth(const dataset::TrackRow& t, int i) {
  return i == 0 ? t.head : (i == 1 ? t.left_hand : t.right_hand);
}

/// Inside the image with a margin (parts at the border are half visible).
inline bool InView(const detect::StereoCamera& camera, const dataset::OptionalPoint& p,
                   double margin) {
  if (!p || p->z() <= 0.2) return false;
  const Eigen::Vector2d uv = camera.Project(*p);
  return uv.x() >= margin && uv.y() >= margin && uv.x() < camera.width - margin &&
         uv.y() < camera.height - margin;
}

}  // namespace pointing::track::testing
