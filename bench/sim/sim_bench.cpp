// Speed goals of issue 3: >= 50 rendered stereo frames/s at 320x240 on one core, and the
// 12-subject track-level corpus in <= 60 s.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <opencv2/core.hpp>

#include "sim/renderer.h"
#include "sim/simulator.h"

namespace pointing::sim {
namespace {

void BM_RenderStereoFrame(benchmark::State& state) {
  cv::setNumThreads(1);
  const int width = static_cast<int>(state.range(0));
  const StereoCameraModel camera = StereoCameraModel::ForResolution(width, width * 3 / 4);
  const World world = MakeDefaultWorld();
  const auto subjects = MakeSubjects(12, 1);
  const TakeScript script = MakeCascadeTake(world, subjects[0], "bench", 4, 5);
  Renderer renderer(world, camera, RenderOptions{}, 9);
  renderer.SetSubject(script.subject);
  std::vector<BodyPose> poses;
  for (double t = 0; t < script.duration_s; t += 0.1) poses.push_back(EvaluatePose(script, t));
  RenderedFrame frame;
  std::size_t k = 0;
  for (auto _ : state) {
    renderer.Render(poses[k++ % poses.size()], &frame);
    benchmark::DoNotOptimize(frame.left.data);
  }
  state.counters["stereo_frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderStereoFrame)->Arg(320)->Arg(640)->Unit(benchmark::kMillisecond);

void BM_TrackLevelCorpus(benchmark::State& state) {
  const auto root = std::filesystem::temp_directory_path() / "pointing_sim_bench_corpus";
  SimulatorOptions options;  // 12 subjects, marker sessions, 2 cascade takes each
  for (auto _ : state) {
    std::filesystem::remove_all(root);
    const SimulationSummary summary = Simulator(options).Write(root);
    state.counters["gestures"] = static_cast<double>(summary.gestures);
    state.counters["frames"] = static_cast<double>(summary.frames);
  }
  std::filesystem::remove_all(root);
}
BENCHMARK(BM_TrackLevelCorpus)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
}  // namespace pointing::sim
