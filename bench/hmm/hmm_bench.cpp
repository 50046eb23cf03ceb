// Targets (issue 4, one core): stage-1 online step <= 20 us, a spotting decision <= 10 us,
// Baum-Welch on 240 gesture segments <= 1 s. Models are the shipped ones in models/.
#include <benchmark/benchmark.h>

#include <array>
#include <cstdlib>
#include <random>
#include <string>

#include "hmm/cascade.h"
#include "hmm/hemisphere.h"
#include "hmm/model_io.h"
#include "hmm/spotting.h"

namespace pointing::hmm {
namespace {

// POINTING_BENCH_MODELS=DIR/ scores other models (e.g. pointing-train --class-components 8,4,2).
const std::string kModels = std::getenv("POINTING_BENCH_MODELS") != nullptr
                                ? std::string(std::getenv("POINTING_BENCH_MODELS")) + "/"
                                : std::string(POINTING_SOURCE_DIR) + "/models/";

void BM_Stage1OnlineStep(benchmark::State& state) {
  const HemisphereModel model = LoadHemisphereModel(kModels + kHemisphereFile);
  HemisphereFilter filter(&model);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 0.05);
  const Eigen::Vector3d base(0.2, -0.1, 0.8);
  for (auto _ : state) {
    const HemisphereFilter::Step s = filter.Update(base + Eigen::Vector3d(n(rng), n(rng), n(rng)));
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_Stage1OnlineStep)->Unit(benchmark::kMicrosecond);

void BM_SpottingDecision(benchmark::State& state) {
  const SpottingModel model = LoadSpottingModel(kModels + kSpottingFile);
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 0.1);
  const Sequence window = Sequence::NullaryExpr(
      model.options().feature_dim(), model.options().window_frames(), [&] { return n(rng); });
  for (auto _ : state) {
    const auto ll = model.LogLikelihoods(window);
    benchmark::DoNotOptimize(model.Classify(ll));
  }
}
BENCHMARK(BM_SpottingDecision)->Unit(benchmark::kMicrosecond);

// Windows as the cascade scores them: one per model tick, slid on by one frame over a random
// feature stream, scored in workspaces that keep the emissions of the columns already seen.
class SlidingWindows {
 public:
  explicit SlidingWindows(const SpottingModel& model) : model_(model) {
    std::mt19937_64 rng(2);
    std::normal_distribution<double> n(0.0, 0.1);
    stream_ =
        Sequence::NullaryExpr(model.options().feature_dim(),
                              kStream + model.options().window_frames(), [&] { return n(rng); });
    window_.resize(stream_.rows(), model.options().window_frames());
  }
  // The next window's three log-likelihoods.
  std::array<double, kPhaseCount> Next() {
    window_ = stream_.middleCols(start_, window_.cols());
    start_ = (start_ + 1) % kStream;
    return model_.LogLikelihoods(window_, &workspaces_);
  }
  const std::array<Hmm::Workspace, kPhaseCount>& workspaces() const { return workspaces_; }

 private:
  static constexpr int kStream = 1000;
  const SpottingModel& model_;
  Sequence stream_, window_;
  std::array<Hmm::Workspace, kPhaseCount> workspaces_;
  int start_ = 0;
};

void BM_SpottingDecisionSliding(benchmark::State& state) {
  const SpottingModel model = LoadSpottingModel(kModels + kSpottingFile);
  SlidingWindows windows(model);
  for (auto _ : state) benchmark::DoNotOptimize(model.Classify(windows.Next()));
}
BENCHMARK(BM_SpottingDecisionSliding)->Unit(benchmark::kMicrosecond);

// The network decision as the cascade runs it per model tick: the three window likelihoods
// (still reported, Fig. 16) of a sliding window plus one PhaseFilter step on the newest column,
// whose log densities the window scoring has just computed.
void BM_SpottingNetworkDecision(benchmark::State& state) {
  const SpottingModel model = LoadSpottingModel(kModels + kSpottingFile);
  PhaseFilter filter(&model);
  SlidingWindows windows(model);
  for (auto _ : state) {
    benchmark::DoNotOptimize(windows.Next());
    benchmark::DoNotOptimize(filter.UpdateFromScored(windows.workspaces()));
  }
}
BENCHMARK(BM_SpottingNetworkDecision)->Unit(benchmark::kMicrosecond);

void BM_CascadeFrame(benchmark::State& state) {
  auto stage1 =
      std::make_shared<const HemisphereModel>(LoadHemisphereModel(kModels + kHemisphereFile));
  auto stage2 = std::make_shared<const SpottingModel>(LoadSpottingModel(kModels + kSpottingFile));
  Cascade cascade(stage1, stage2);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.02);
  double t = 0;
  for (auto _ : state) {
    BodyFrame f;
    f.time_s = t;
    t += 0.1;
    f.head_camera = Eigen::Vector3d(0.0, -0.3, 3.0);
    f.left_hand_camera = Eigen::Vector3d(0.2, 0.45, 3.05);
    f.right_hand_camera = Eigen::Vector3d(-0.3 + n(rng), -0.2 + n(rng), 2.5 + n(rng));
    benchmark::DoNotOptimize(cascade.Process(f));
  }
}
BENCHMARK(BM_CascadeFrame)->Unit(benchmark::kMicrosecond);

void BM_BaumWelch240Segments(benchmark::State& state) {
  // 240 isolated segments of 5 frames x 9 features (the paper's 240 stage-2 gestures), 3-state
  // left-right model with 2 Gaussians per state, trained to convergence (at most 50 iterations).
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Sequence> segments;
  for (int i = 0; i < 240; ++i) {
    Sequence s(9, 5);
    for (int t = 0; t < 5; ++t)
      for (int d = 0; d < 9; ++d) s(d, t) = 0.3 * t + (i % 2) * 0.5 + 0.1 * n(rng);
    segments.push_back(s);
  }
  int iterations = 0;
  for (auto _ : state) {
    Hmm model = InitializeLeftRight(segments, LeftRightInitOptions{});
    BaumWelchOptions o;
    o.max_iterations = 50;
    o.tolerance = 1e-5;
    o.covariance_floor = 1e-4;
    iterations = BaumWelch(segments, o, &model).iterations;
  }
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_BaumWelch240Segments)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace pointing::hmm
