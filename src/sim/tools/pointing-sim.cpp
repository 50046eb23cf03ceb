// pointing-sim: writes a synthetic pointing dataset (recording format) and optionally checks it.
//
//   pointing-sim --subjects 12 --seed 1 --out DATASET [--fps 10] [--render]
//                [--resolution 320x240|640x480] [--takes N] [--joints] [--check]
//                [--scenario crossing|leave_view|two_people|no_person|face_covered|depth_missing]
//   pointing-sim --check-only DATASET
//   pointing-sim --ceiling [generation options]   (no --out needed)
//
// stdout: one JSON object {"summary": {...}, "check": {...}, "check_truth": {...}}, or
// {"ceiling": {...}} (sim/ceiling.h).
// stderr: logs. Exit code 2 on bad options or unwritable output.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <boost/program_options.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common/cli.h"
#include "dataset/io.h"
#include "sim/ceiling.h"
#include "sim/check.h"
#include "sim/sepo_scenes.h"
#include "sim/simulator.h"

namespace po = boost::program_options;
using pointing::sim::SimulatorOptions;

namespace {

int Run(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("pointing-sim");
  spdlog::set_default_logger(logger);
  SimulatorOptions options;
  std::string out, check_only, scenario = "none", sepo;
  bool check = false, ceiling = false, no_markers = false, no_noise = false, verbose = false;
  long long seed = 1, noise_seed = -1;
  po::options_description desc("pointing-sim options");
  desc.add_options()("help,h", "show this help")(
      "out", po::value(&out), "dataset folder to write (scene.yml + <subject>/<take>/)")(
      "subjects", po::value(&options.subjects)->default_value(12), "number of people")(
      "seed", po::value(&seed)->default_value(1), "seed: fixes people and gestures")(
      "fps", po::value(&options.fps)->default_value(10.0), "sampling rate, frames/s")(
      "render", po::bool_switch(&options.render), "also render stereo images and skin masks")(
      "resolution", po::value(&options.resolution)->default_value("320x240"),
      "camera: 320x240 (f=400 px) or 640x480 (f=800 px)")(
      "takes", po::value(&options.cascade_takes)->default_value(2),
      "stage-2 (cascade) takes per subject")(
      "gestures-per-take", po::value(&options.gestures_per_take)->default_value(10),
      "gestures per stage-2 take")("take-prefix",
                                   po::value(&options.take_prefix)->default_value("cascade_"),
                                   "stage-2 take folder prefix (<prefix>01, ...)")(
      "no-markers", po::bool_switch(&no_markers), "skip the stage-1 marker sessions")(
      "scenario", po::value(&scenario)->default_value("none"),
      "runtime-fault takes: crossing, leave_view, two_people, no_person, face_covered, "
      "depth_missing (stage-2 takes get fault episodes; take prefix <scenario>_)")(
      "joints", po::bool_switch(&options.joints),
      "tracks.csv also gets noisy shoulders/elbows (skeleton tracker)")(
      "no-noise", po::bool_switch(&no_noise), "tracks.csv = truth (no tracker noise)")(
      "disparity-sigma", po::value(&options.tracking.disparity_sigma_px)->default_value(0.4),
      "tracker disparity noise, px")(
      "lateral-sigma", po::value(&options.tracking.lateral_sigma_px)->default_value(1.0),
      "tracker image jitter, px")(
      "noise-seed", po::value(&noise_seed),
      "tracker noise from this seed: same people and gestures, another noise draw")(
      "noise-base-rate", po::value(&options.tracking.base_rate_hz)->default_value(0.0),
      "draw the tracker noise on this time grid, Hz (a multiple of --fps; 0 = per frame): "
      "takes at 10 and 30 frames/s with 30 share their noise")(
      "image-format", po::value(&options.image_format)->default_value("png"), "png or jpg")(
      "check", po::bool_switch(&check), "score head-hand / shoulder-hand lines of the output")(
      "check-only", po::value(&check_only), "score an existing dataset and exit")(
      "ceiling", po::bool_switch(&ceiling),
      "score the simulated people's own aim lines (the best any estimator can do) and exit; "
      "writes nothing")(
      "tolerance-deg", po::value<double>()->default_value(5.0),
      "--ceiling: the target tolerance, deg (the recognizer's angular_tolerance_deg)")(
      "sepo", po::value(&sepo),
      "SEPO's scenes instead (docs/sepo.md): all or a list of wall,table,floor,moved")(
      "verbose,v", po::bool_switch(&verbose), "debug logs");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, desc), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  if (verbose) spdlog::set_level(spdlog::level::debug);
  nlohmann::ordered_json result;
  auto run_check = [&](const std::string& root) {
    const pointing::dataset::Dataset dataset = pointing::dataset::ReadDataset(root);
    pointing::sim::CheckOptions check_options;
    result["check"] =
        nlohmann::json::parse(pointing::sim::CheckPointing(dataset, check_options).ToJson());
    check_options.use_truth = true;
    result["check_truth"] =
        nlohmann::json::parse(pointing::sim::CheckPointing(dataset, check_options).ToJson());
  };
  if (!check_only.empty()) {
    run_check(check_only);
    std::cout << result.dump() << std::endl;
    return 0;
  }
  if (out.empty() && !ceiling) throw std::invalid_argument("--out DATASET is required");
  if (seed < 0) throw std::invalid_argument("--seed must be >= 0");
  options.seed = static_cast<std::uint64_t>(seed);
  if (vm.count("noise-seed")) {
    if (noise_seed < 0) throw std::invalid_argument("--noise-seed must be >= 0");
    options.noise_seed = static_cast<std::uint64_t>(noise_seed);
  }
  options.markers = !no_markers;
  options.scenario = pointing::sim::ParseScenario(scenario);
  if (options.scenario != pointing::sim::Scenario::kNone && vm["take-prefix"].defaulted())
    options.take_prefix = scenario + "_";
  options.noise = !no_noise;
  if (!sepo.empty()) {  // SEPO's set-ups (sim/sepo_scenes.h); same options as pointing-sepo-sim
    pointing::sim::SepoSceneOptions sepo_options;
    sepo_options.subjects = options.subjects;
    sepo_options.seed = options.seed;
    sepo_options.fps = options.fps;
    sepo_options.resolution = options.resolution;
    sepo_options.render = options.render;
    sepo_options.image_format = options.image_format;
    sepo_options.noise = options.noise;
    sepo_options.tracking = options.tracking;
    const auto summary =
        pointing::sim::WriteSepoDataset(out, pointing::sim::ParseSepoScenarios(sepo), sepo_options);
    std::cout << "{\"summary\":" << summary.ToJson() << "}" << std::endl;
    return 0;
  }
  const pointing::sim::Simulator simulator(options);
  if (ceiling) {
    pointing::sim::CeilingOptions ceiling_options;
    ceiling_options.task.angular_tolerance_deg = vm["tolerance-deg"].as<double>();
    result["ceiling"] =
        nlohmann::json::parse(pointing::sim::AimCeiling(simulator, ceiling_options).ToJson());
    std::cout << result.dump() << std::endl;
    return 0;
  }
  const pointing::sim::SimulationSummary summary = simulator.Write(out);
  spdlog::info("{}", summary.BriefReport());
  result["summary"] = nlohmann::json::parse(summary.ToJson());
  if (check) run_check(out);
  std::cout << result.dump() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return pointing::RunCli("pointing-sim", argc, argv, Run); }
