// Per-frame costs of the capture stack on one core (issue 8 budget: 10 ms per 640x480 frame for
// the whole chain). Images: the real Middlebury Aloe pair resized (data/stereo-aloe).
#include <benchmark/benchmark.h>

#include <filesystem>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "capture/calibration.h"
#include "capture/depth.h"
#include "capture/stereo_source.h"
#include "capture/take_writer.h"

namespace {

using namespace pointing::capture;

struct Pair {
  cv::Mat left, right;
};

Pair AloeAt(int width, int height) {
  const std::filesystem::path dir = std::filesystem::path(POINTING_SOURCE_DIR) / "data/stereo-aloe";
  Pair p;
  cv::resize(cv::imread((dir / "aloeL.jpg").string()), p.left, {width, height}, 0, 0,
             cv::INTER_AREA);
  cv::resize(cv::imread((dir / "aloeR.jpg").string()), p.right, {width, height}, 0, 0,
             cv::INTER_AREA);
  cv::cvtColor(p.left, p.left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(p.right, p.right, cv::COLOR_BGR2GRAY);
  return p;
}

/// Args: width, height, algorithm (0 BM, 1 SGBM), roi side (0 = whole image).
void BM_Disparity(benchmark::State& state) {
  cv::setNumThreads(1);
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const Pair p = AloeAt(w, h);
  DisparityOptions options;
  options.algorithm =
      state.range(2) ? DisparityAlgorithm::kSemiGlobal : DisparityAlgorithm::kBlockMatching;
  options.num_disparities = 64;
  options.block_size = state.range(2) ? 5 : 11;
  DisparityEstimator estimator(options);
  const int side = static_cast<int>(state.range(3));
  const cv::Rect roi = side ? cv::Rect((w - side) / 2, (h - side) / 2, side, side) : cv::Rect();
  cv::Mat disparity;
  double density = 0;
  for (auto _ : state) {
    density = estimator.Compute(p.left, p.right, &disparity, roi).density;
    benchmark::DoNotOptimize(disparity.data);
  }
  state.counters["density"] = density;
}
BENCHMARK(BM_Disparity)
    ->ArgNames({"w", "h", "sgbm", "roi"})
    ->Args({640, 480, 0, 0})
    ->Args({640, 480, 1, 0})
    ->Args({320, 240, 0, 0})
    ->Args({320, 240, 1, 0})
    ->Args({640, 480, 1, 128})
    ->Args({640, 480, 0, 128})
    ->Unit(benchmark::kMillisecond);

void BM_Rectify(benchmark::State& state) {
  cv::setNumThreads(1);
  StereoCalibration c;  // a distorted, slightly rotated pair: the maps do real work
  c.image_width = 640;
  c.image_height = 480;
  c.K1 = cv::Matx33d(532.8, 0, 342.5, 0, 532.9, 233.9, 0, 0, 1);
  c.K2 = cv::Matx33d(537.4, 0, 327.7, 0, 536.7, 250.5, 0, 0, 1);
  c.D1 = (cv::Mat_<double>(1, 5) << -0.28, 0.09, 0.001, -0.0002, 0.0);
  c.D2 = (cv::Mat_<double>(1, 5) << -0.29, 0.11, -0.0005, 0.0003, 0.0);
  c.T = cv::Vec3d(-0.1, 0.001, 0.0);
  const Rectification r = ComputeRectification(c);
  Pair p = AloeAt(640, 480);
  if (state.range(0)) {
    cv::resize(cv::imread(std::string(POINTING_SOURCE_DIR) + "/data/stereo-aloe/aloeL.jpg"), p.left,
               {640, 480});
    p.right = p.left.clone();
  }
  cv::Mat a, b;
  for (auto _ : state) {
    Rectify(r, p.left, p.right, &a, &b);
    benchmark::DoNotOptimize(a.data);
  }
}
BENCHMARK(BM_Rectify)->ArgName("bgr")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_DisparityToDepth(benchmark::State& state) {
  StereoCalibration c;
  c.image_width = 640;
  c.image_height = 480;
  c.K1 = c.K2 = cv::Matx33d(500, 0, 320, 0, 500, 240, 0, 0, 1);
  c.T = cv::Vec3d(-0.1, 0, 0);
  c.rectified = true;
  const Rectification r = ComputeRectification(c);
  cv::Mat disparity(480, 640, CV_32FC1, cv::Scalar(20.0f)), depth;
  for (auto _ : state) {
    DisparityToDepth(r, disparity, &depth);
    benchmark::DoNotOptimize(depth.data);
  }
}
BENCHMARK(BM_DisparityToDepth)->Unit(benchmark::kMillisecond);

/// recording: replay as fast as possible of a 640x480 grey take (PNG level 1): the decode cost
/// per stereo frame.
void BM_RecordingReplay(benchmark::State& state) {
  cv::setNumThreads(1);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / "pointing_capture_bench_take";
  std::filesystem::remove_all(dir);
  const Pair p = AloeAt(640, 480);
  {
    TakeWriter writer(dir);
    for (int i = 0; i < 20; ++i) {
      StereoFrame f;
      f.left = p.left;
      f.right = p.right;
      f.left_time_s = f.right_time_s = i / 30.0;
      writer.Write(f);
    }
    writer.Finish(std::nullopt);
  }
  auto source = OpenSource("recording:" + dir.string() + "?realtime=0");
  StereoFrame frame;
  for (auto _ : state) {
    if (source->Next(&frame) != SourceStatus::kFrame) {
      state.PauseTiming();
      source = OpenSource("recording:" + dir.string() + "?realtime=0");
      state.ResumeTiming();
      source->Next(&frame);
    }
    benchmark::DoNotOptimize(frame.left.data);
  }
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_RecordingReplay)->Unit(benchmark::kMillisecond);

}  // namespace
