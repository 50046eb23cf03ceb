// The onboard chain's per-frame pieces above the tracker (one core): the cascade adapter with the
// shipped models, the recognizer (direction + task + events), the event generator alone and an
// event's JSON line. The tracker's pieces are in bench/track and bench/detect, the HMM steps in
// bench/hmm, task resolution in bench/direction; the whole chain is pointing-bench.
// Run: build/bin/pipeline_bench
#include <benchmark/benchmark.h>

#include <filesystem>

#include "dataset/io.h"
#include "pipeline/cascade_provider.h"
#include "pipeline/events.h"
#include "pipeline/recognizer.h"

namespace pointing::pipeline {
namespace {

const std::filesystem::path kSample =
    std::filesystem::path(POINTING_SOURCE_DIR) / "data/sample/s01/take01";
const std::filesystem::path kModels = std::filesystem::path(POINTING_SOURCE_DIR) / "models";

// The shipped sample's tracks.csv (262 frames, 3 gestures) and its scene.
struct Sample {
  dataset::Take take = dataset::ReadTake(kSample);
  dataset::Scene scene = dataset::ReadScene(kSample.parent_path().parent_path() / "scene.yml");
};
const Sample& TheSample() {
  static const Sample sample;
  return sample;
}

// One frame of the cascade (body estimate, stage 1, stage 2 on the 10 frames/s grid).
void BM_CascadeStep(benchmark::State& state) {
  const Sample& s = TheSample();
  CascadePhaseProvider cascade(kModels, s.scene);
  std::size_t i = 0;
  double t_offset = 0.0;
  for (auto _ : state) {
    dataset::TrackRow row = s.take.tracks[i];
    row.time_s += t_offset;
    benchmark::DoNotOptimize(cascade.Step(row));
    if (++i == s.take.tracks.size()) i = 0, t_offset += 100.0;
  }
}
BENCHMARK(BM_CascadeStep);

// One frame of the recognizer with the cascade's estimate given: direction, task, events.
void BM_RecognizerProcess(benchmark::State& state) {
  const Sample& s = TheSample();
  CascadePhaseProvider cascade(kModels, s.scene);
  std::vector<PhaseEstimate> estimates;
  for (const auto& row : s.take.tracks) estimates.push_back(cascade.Step(row));
  Recognizer recognizer(s.scene, nullptr);
  std::size_t i = 0;
  double t_offset = 0.0;
  for (auto _ : state) {
    dataset::TrackRow row = s.take.tracks[i];
    row.time_s += t_offset;
    benchmark::DoNotOptimize(recognizer.Process(row, estimates[i]).events.size());
    if (++i == s.take.tracks.size()) i = 0, t_offset += 100.0;
  }
}
BENCHMARK(BM_RecognizerProcess);

// The event generator alone on a Point_To frame whose ray meets the screen (a cursor event).
void BM_EventGeneratorCursorFrame(benchmark::State& state) {
  const Sample& s = TheSample();
  const direction::Ray ray =
      direction::Ray::FromDirection({0.3, -0.3, 2.9}, Eigen::Vector3d(1.2, 0.25, -2.275));
  direction::TaskResolution task;
  direction::ResolveTask(ray, s.scene, {}, &task);
  EventGenerator events;
  std::vector<Event> out;
  std::int64_t frame = 0;
  for (auto _ : state) {
    out.clear();
    events.Update(frame, 0.1 * frame, dataset::Phase::kPointTo, &ray, &task, &out);
    ++frame;
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_EventGeneratorCursorFrame);

// One event as its JSON line (what every sink writes).
void BM_EventToJsonLine(benchmark::State& state) {
  const Sample& s = TheSample();
  const direction::Ray ray =
      direction::Ray::FromDirection({0.3, -0.3, 2.9}, Eigen::Vector3d(1.2, 0.25, -2.275));
  const auto task = direction::ResolveTask(ray, s.scene);
  Event e{52, 5.2, 1, CursorEvent{*task.cursor}};
  const auto X = std::optional<Eigen::Isometry3d>(Eigen::Isometry3d::Identity());
  for (auto _ : state) benchmark::DoNotOptimize(ToJson(e, X).dump());
}
BENCHMARK(BM_EventToJsonLine);

}  // namespace
}  // namespace pointing::pipeline
