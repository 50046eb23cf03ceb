// Task resolution and SEPO hit-point timings (one core). Run: build/bin/direction_bench
#include <benchmark/benchmark.h>

#include <random>

#include "direction/estimators.h"
#include "direction/hit_point.h"
#include "direction/task.h"

namespace pointing::direction {
namespace {

dataset::Scene RoomScene(int objects) {
  dataset::Scene scene;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  dataset::SceneObject tv;
  tv.id = "tv";
  tv.kind = dataset::SceneObject::Kind::kScreen;
  tv.center = {1.6, 0.0, 0.8};
  tv.size = {0.9, 0.55, 0.05};
  scene.objects.push_back(tv);
  for (int k = 0; k < objects; ++k) {
    dataset::SceneObject o;
    o.id = "object_" + std::to_string(k);
    o.center = {3 * u(rng), 0.6 * u(rng), 2.5 + 1.5 * u(rng)};
    o.size = {0.2, 0.3, 0.2};
    scene.objects.push_back(o);
  }
  return scene;
}

void BM_ResolveTask(benchmark::State& state) {
  const dataset::Scene scene = RoomScene(static_cast<int>(state.range(0)));
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Ray> rays;
  for (int i = 0; i < 256; ++i)
    rays.push_back(Ray::FromDirection({0, -0.4, 3}, {u(rng), 0.5 * u(rng), -1}));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ResolveTask(rays[i++ % rays.size()], scene));
}
BENCHMARK(BM_ResolveTask)->Arg(2)->Arg(10)->Arg(50);

// A 320x240 stereo-like cloud of a room corner: back wall at z = 5 m, floor at y = 1.3 m.
std::vector<Eigen::Vector3f> RoomCloud() {
  std::vector<Eigen::Vector3f> cloud;
  const double f = 300.0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const Eigen::Vector3d ray((u - 160) / f, (v - 120) / f, 1.0);
      double t = 5.0;
      if (ray.y() > 0) t = std::min(t, 1.3 / ray.y());
      cloud.push_back((t * ray).cast<float>());
    }
  return cloud;
}

void BM_VoxelGridBuild(benchmark::State& state) {
  const auto cloud = RoomCloud();
  for (auto _ : state) benchmark::DoNotOptimize(VoxelGrid(cloud, 0.03).occupied_voxels());
  state.counters["points"] = static_cast<double>(cloud.size());
}
BENCHMARK(BM_VoxelGridBuild)->Unit(benchmark::kMillisecond);

void BM_FindHitPoint(benchmark::State& state) {
  const VoxelGrid grid(RoomCloud(), 0.03);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Ray> rays;
  for (int i = 0; i < 256; ++i) {
    Ray r = Ray::FromDirection({0.2 * u(rng), -0.4, 1.5}, {0.5 * u(rng), 0.3 * u(rng), 1});
    r.reach_m = 0.6;
    rays.push_back(r);
  }
  std::size_t i = 0, hits = 0;
  for (auto _ : state) {
    const auto hit = FindHitPoint(grid, rays[i++ % rays.size()]);
    hits += hit.has_value();
    benchmark::DoNotOptimize(hit);
  }
  state.counters["hit_rate"] = static_cast<double>(hits) / static_cast<double>(i);
}
BENCHMARK(BM_FindHitPoint)->Unit(benchmark::kMicrosecond);

void BM_EstimateAll(benchmark::State& state) {
  DirectionInput in;
  in.parts.head = Eigen::Vector3d(0, -0.4, 2.5);
  in.parts.right_hand = Eigen::Vector3d(-0.4, -0.3, 2.0);
  in.parts.right_elbow = Eigen::Vector3d(-0.25, -0.2, 2.3);
  in.mapped_hand = in.mapped_hand_posterior = Eigen::Vector3d(-0.42, -0.3, 2.0);
  std::vector<std::unique_ptr<DirectionEstimator>> all;
  for (auto name : EstimatorNames()) all.push_back(MakeEstimator(name));
  for (auto _ : state)
    for (const auto& e : all) benchmark::DoNotOptimize(e->Estimate(in));
}
BENCHMARK(BM_EstimateAll);

}  // namespace
}  // namespace pointing::direction
