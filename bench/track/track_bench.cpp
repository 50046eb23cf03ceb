// BodyTracker per frame on one core (cv::setNumThreads(1)): the steady state (three filters, no
// detection) and a full (re)start, at 640x480 and 320x240, on painted stereo frames of a person
// 2.5 m away whose hands move (tests/track/synthetic_scene.h).
#include <benchmark/benchmark.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "synthetic_scene.h"
#include "track/body_tracker.h"

namespace {

using namespace pointing;

std::vector<track::testing::SceneFrame> Frames(const detect::StereoCamera& camera, int n) {
  const auto photo = track::testing::LoadFacePhoto();
  std::vector<track::testing::SceneFrame> frames;
  for (int i = 0; i < n; ++i) {
    track::testing::Pose pose;
    pose.head = Eigen::Vector3d(0.0, -0.3, 2.5);
    const double a = 0.05 * std::sin(0.3 * i);
    pose.left_hand = Eigen::Vector3d(0.28 + a, 0.30 - a, 2.35);
    pose.right_hand = Eigen::Vector3d(-0.28 - a, 0.30 + a, 2.35);
    frames.push_back(track::testing::MakeFrame(camera, photo, pose, i + 1));
  }
  return frames;
}

detect::StereoCamera Camera(int width) {
  const double s = width / 640.0;
  return detect::StereoCamera{800.0, 319.5, 239.5, 0.09, 640, 480}.Scaled(s);
}

void BM_SteadyState(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto camera = Camera(static_cast<int>(state.range(0)));
  const auto frames = Frames(camera, 32);
  track::BodyTracker tracker(camera);
  std::int64_t i = 0, detections = 0;
  auto input = [&](std::int64_t k) {
    track::FrameInput in;
    in.frame = k;
    in.left = frames[k % frames.size()].left;
    in.right = frames[k % frames.size()].right;
    return in;
  };
  for (; i < 5; ++i) tracker.Process(input(i));  // start: detection, then tracking
  const auto before = tracker.summary();
  for (auto _ : state) {
    const auto s = tracker.Process(input(i++));
    detections += s.detection_ran || s.hand_detection_ran;
    benchmark::DoNotOptimize(s.head.p_camera);
  }
  state.counters["detections"] = static_cast<double>(detections);
  state.counters["failures"] = static_cast<double>(tracker.summary().failures - before.failures);
}
BENCHMARK(BM_SteadyState)->Arg(640)->Arg(320)->Unit(benchmark::kMillisecond);

void BM_FullDetection(benchmark::State& state) {
  cv::setNumThreads(1);
  const auto camera = Camera(static_cast<int>(state.range(0)));
  const auto frames = Frames(camera, 1);
  track::BodyTracker tracker(camera);
  track::FrameInput in;
  in.left = frames[0].left;
  in.right = frames[0].right;
  for (auto _ : state) {
    tracker.Reset();
    benchmark::DoNotOptimize(tracker.Process(in).head.p_camera);
  }
}
BENCHMARK(BM_FullDetection)->Arg(640)->Arg(320)->Unit(benchmark::kMillisecond);

}  // namespace
