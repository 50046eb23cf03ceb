// SEPO's moved-object take for the end-to-end tests: subject s01 of seed 1, simulated with
// joints, and the render seed whose box paint is distinct (sim::ChooseSepoRenderSeed).
#pragma once

#include <cstdint>

#include "sim/sepo_scenes.h"
#include "sim/simulator.h"

namespace pointing::sepo {

inline sim::SimulatorOptions MovedTakeSimulatorOptions() {
  sim::SimulatorOptions so;
  so.subjects = 1;
  so.seed = 1;
  so.markers = false;
  so.joints = true;
  return so;
}

inline sim::SepoSceneOptions MovedTakeSceneOptions() {
  sim::SepoSceneOptions options;
  options.subjects = 1;
  return options;
}

struct MovedTake {
  MovedTake()
      : simulator(MovedTakeSimulatorOptions()),
        subject(simulator.subjects().front()),
        take(sim::MakeSepoTakes(sim::SepoScenario::kMoved, subject, MovedTakeSceneOptions()).at(0)),
        simulated(simulator.Simulate(take.script)),
        camera(simulator.camera()),
        render_seed(
            sim::ChooseSepoRenderSeed(take, simulated, camera, render_options, /*base_seed=*/7)) {}

  const sim::Simulator simulator;
  const sim::Subject& subject;
  const sim::SepoTake take;
  const sim::SimulatedTake simulated;
  const sim::StereoCameraModel& camera;
  const sim::RenderOptions render_options{};
  const std::uint64_t render_seed;
};

}  // namespace pointing::sepo
