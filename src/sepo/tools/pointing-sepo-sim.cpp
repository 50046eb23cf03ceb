// pointing-sepo-sim: writes SEPO's scenes (src/sim/sepo_scenes.h, docs/sepo.md) as a labelled
// dataset in the recording format.
//
//   pointing-sepo-sim --out DATASET [--scenario all|wall,table,floor,moved] [--subjects 9]
//                     [--seed 1] [--fps 10] [--render] [--resolution 320x240] [--no-noise]
//                     [--large-fraction 0.7]
//
// stdout: one JSON object {"summary": {...}}. stderr: logs. Exit code 2 on bad options.
// pointing-sim --sepo does the same with pointing-sim's options (and its --subjects default 12).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <boost/program_options.hpp>
#include <iostream>
#include <nlohmann/json.hpp>

#include "common/cli.h"
#include "sim/sepo_scenes.h"

namespace po = boost::program_options;
using pointing::sim::SepoScenario;

namespace {

int Run(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("pointing-sepo-sim");
  spdlog::set_default_logger(logger);
  pointing::sim::SepoSceneOptions options;
  std::string out, scenario = "all";
  long long seed = 1;
  bool no_noise = false;
  po::options_description desc("pointing-sepo-sim options");
  desc.add_options()("help,h", "show this help")("out", po::value(&out),
                                                 "dataset folder to write (required)")(
      "scenario", po::value(&scenario)->default_value("all"),
      "wall, table, floor, moved, a comma-separated list, or all")(
      "subjects", po::value(&options.subjects)->default_value(9), "people (SEPO: nine)")(
      "seed", po::value(&seed)->default_value(1), "fixes people, targets and gestures")(
      "fps", po::value(&options.fps)->default_value(10.0), "sampling rate, frames/s")(
      "render", po::bool_switch(&options.render),
      "render every take (the moved take is always rendered)")(
      "resolution", po::value(&options.resolution)->default_value("320x240"), "320x240 or 640x480")(
      "image-format", po::value(&options.image_format)->default_value("png"), "png or jpg")(
      "no-noise", po::bool_switch(&no_noise), "tracks.csv = truth")(
      "large-fraction", po::value(&options.motion.large_fraction)->default_value(0.7),
      "share of large (stretched-arm) gestures; the simulator's default 0.7");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, desc), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  if (out.empty()) throw std::invalid_argument("--out DATASET is required");
  if (seed < 0) throw std::invalid_argument("--seed must be >= 0");
  if (!(options.motion.large_fraction >= 0 && options.motion.large_fraction <= 1))
    throw std::invalid_argument("--large-fraction must be in [0, 1]");
  options.seed = static_cast<std::uint64_t>(seed);
  options.noise = !no_noise;
  const std::vector<SepoScenario> scenarios = pointing::sim::ParseSepoScenarios(scenario);
  const auto summary = pointing::sim::WriteSepoDataset(out, scenarios, options);
  spdlog::info("{}", summary.BriefReport());
  nlohmann::ordered_json result;
  result["summary"] = nlohmann::json::parse(summary.ToJson());
  std::cout << result.dump() << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return pointing::RunCli("pointing-sepo-sim", argc, argv, Run); }
