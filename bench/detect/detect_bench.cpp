// Detection stages on one core (cv::setNumThreads(1)) on a painted 640x480 stereo frame of a
// person 2.5 m away (tests/track/synthetic_scene.h).
#include <benchmark/benchmark.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "detect/depth.h"
#include "detect/face.h"
#include "detect/hands.h"
#include "detect/person.h"
#include "detect/skin.h"
#include "synthetic_scene.h"

namespace {

using namespace pointing;

struct Fixture {
  detect::StereoCamera camera{800.0, 319.5, 239.5, 0.09, 640, 480};
  track::testing::SceneFrame frame;
  cv::Mat gray;
  Fixture() {
    cv::setNumThreads(1);
    track::testing::Pose pose;
    pose.head = Eigen::Vector3d(0.0, -0.3, 2.5);
    pose.left_hand = Eigen::Vector3d(0.28, 0.30, 2.35);
    pose.right_hand = Eigen::Vector3d(-0.28, 0.30, 2.35);
    frame = track::testing::MakeFrame(camera, track::testing::LoadFacePhoto(), pose);
    cv::cvtColor(frame.left, gray, cv::COLOR_BGR2GRAY);
  }
};

Fixture& Get() {
  static Fixture f;
  return f;
}

void BM_DepthRoi80(benchmark::State& state) {
  auto& f = Get();
  detect::DepthProvider depth(f.camera);
  depth.SetStereo(f.frame.left, f.frame.right);
  cv::Mat z;
  for (auto _ : state) {
    depth.Roi(cv::Rect(380, 300, 80, 80), 2.0, 2.8, &z);
    benchmark::DoNotOptimize(z.data);
  }
}
BENCHMARK(BM_DepthRoi80)->Unit(benchmark::kMicrosecond);

void BM_CoarseDepthAndPersons(benchmark::State& state) {
  auto& f = Get();
  detect::DepthProvider depth(f.camera);
  depth.SetStereo(f.frame.left, f.frame.right);
  cv::Mat z;
  detect::StereoCamera coarse;
  for (auto _ : state) {
    depth.Coarse(&z, &coarse);
    auto people = detect::SegmentPersons(z, coarse, f.camera);
    benchmark::DoNotOptimize(people.data());
  }
}
BENCHMARK(BM_CoarseDepthAndPersons)->Unit(benchmark::kMillisecond);

void BM_FaceInPersonRegion(benchmark::State& state) {
  auto& f = Get();
  detect::DepthProvider depth(f.camera);
  depth.SetStereo(f.frame.left, f.frame.right);
  cv::Mat z;
  detect::StereoCamera coarse;
  depth.Coarse(&z, &coarse);
  const auto people = detect::SegmentPersons(z, coarse, f.camera);
  if (people.empty()) {
    state.SkipWithError("no person");
    return;
  }
  detect::FaceDetector face;
  for (auto _ : state) benchmark::DoNotOptimize(face.Detect(f.gray, people[0], f.camera));
}
BENCHMARK(BM_FaceInPersonRegion)->Unit(benchmark::kMillisecond);

void BM_FaceFullFrame(benchmark::State& state) {
  auto& f = Get();
  detect::FaceDetector face;
  for (auto _ : state) {
    benchmark::DoNotOptimize(face.DetectIn(f.gray, cv::Rect(0, 0, 640, 480), 0, 0));
  }
}
BENCHMARK(BM_FaceFullFrame)->Unit(benchmark::kMillisecond);

void BM_SkinClassifyPersonRegion(benchmark::State& state) {
  auto& f = Get();
  const auto model = detect::SkinModel::FromFace(f.frame.left, cv::Rect(289, 112, 62, 62));
  cv::Mat scores;
  for (auto _ : state) {
    model->Classify(f.frame.left, cv::Rect(200, 100, 240, 380), &scores);
    benchmark::DoNotOptimize(scores.data);
  }
  state.SetItemsProcessed(state.iterations() * 240 * 380);
}
BENCHMARK(BM_SkinClassifyPersonRegion)->Unit(benchmark::kMicrosecond);

}  // namespace
