// pointing-train --data DATASET --out MODELS_DIR [--subjects a,b] [--exclude-subjects c]
//
// Trains the cascade's two stages from a dataset in the recording format and writes
// MODELS_DIR/hemisphere.yml and MODELS_DIR/spotting.yml. Summary on stdout, logs and the progress
// bar on stderr; exit 2 with one line on stderr for bad input.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <boost/program_options.hpp>
#include <boost/timer/progress_display.hpp>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "common/atomic_file.h"
#include "common/check.h"
#include "common/cli.h"
#include "dataset/io.h"
#include "hmm/model_io.h"
#include "training/training.h"

namespace po = boost::program_options;

namespace {

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

int Run(int argc, char** argv) {
  auto logger = spdlog::stderr_color_mt("pointing-train");
  spdlog::set_default_logger(logger);
  std::string data_dir, out_dir, subjects, exclude, input, decision, features, class_components;
  pointing::training::TrainOptions options;
  po::options_description desc("pointing-train: train the cascade HMMs from a dataset");
  desc.add_options()("help,h", "show this help")(
      "data", po::value<std::string>(&data_dir)->required(), "dataset folder (scene.yml + takes)")(
      "out", po::value<std::string>(&out_dir)->required(), "models folder to write")(
      "subjects", po::value<std::string>(&subjects)->default_value(""),
      "comma-separated subjects to use (default: all)")(
      "exclude-subjects", po::value<std::string>(&exclude)->default_value(""),
      "comma-separated subjects to leave out")(
      "window-s",
      po::value<double>(&options.spotting.window_s)->default_value(options.spotting.window_s),
      "stage-2 window length, seconds")(
      "stage2-input",
      po::value<std::string>(&input)->default_value(
          pointing::hmm::SpottingInputName(options.spotting.input)),
      "stage-1 output stage 2 is trained on: state_mean (eq. 3, the paper) or posterior")(
      "all-windows",
      "train stage 2 on every window labelled by its last frame, not only whole segments")(
      "features",
      po::value<std::string>(&features)->default_value(
          pointing::training::FeatureSetName(options.spotting)),
      "stage-2 features: paper (6: the mapped hand and its velocity), observed_hand (9: and the "
      "tracked hand), observed_velocity (12: and the tracked hand's velocity), observed_speed "
      "(13: and its speed) or observed_lookahead (16: and its velocity one model frame ahead)")(
      "observed-extension", po::bool_switch(&options.spotting.observed_extension),
      "stage-2 feature: append |observed hand - shoulder| (1 row, metres)")(
      "lookahead-frames",
      po::value<int>(&options.spotting.lookahead_frames)
          ->default_value(options.spotting.lookahead_frames),
      "observed_lookahead: model frames the window looks ahead, 1..3 (3 rows each; part of the "
      "decision lag)")(
      "direction-radius",
      po::value<double>(&options.hemisphere.direction_radius)
          ->default_value(options.hemisphere.direction_radius),
      "stage 1: radius of the sphere that places the states for pointing (labels and the "
      "mapped hand), arm lengths (paper: 1)")(
      "jump-probability",
      po::value<double>(&options.hemisphere.jump_probability)
          ->default_value(options.hemisphere.jump_probability),
      "stage 1: probability p of a jump to any state in A, [0, 1) (paper: 0)")(
      "class-components", po::value<std::string>(&class_components)->default_value(""),
      "stage-2 Gaussians per state of non_gesture,move_to,point_to (default 8,4,2; 0 = 2, the "
      "paper's; 0,0,0 = the paper's model)")(
      "decision",
      po::value<std::string>(&decision)->default_value(
          pointing::hmm::SpottingDecisionName(options.spotting.decision)),
      "phase decision: window (eq. 6, the paper) or network (the three HMMs joined and filtered)")(
      "emission-weight",
      po::value<double>(&options.spotting.network.emission_weight)
          ->default_value(options.spotting.network.emission_weight),
      "network decision: weight of the per-frame emission log-densities")(
      "switch-floor",
      po::value<double>(&options.spotting.network.switch_floor)
          ->default_value(options.spotting.network.switch_floor),
      "network decision: floor added to every class switch probability, [0, 1)")(
      "max-windows",
      po::value<int>(&options.max_windows_per_class)->default_value(options.max_windows_per_class),
      "stage-2 training windows per class at most (0 = all)")(
      "max-iterations",
      po::value<int>(&options.spotting.max_iterations)
          ->default_value(options.spotting.max_iterations),
      "stage-2 Baum-Welch iterations at most")("no-progress", "do not draw the progress bar");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, desc), vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  po::notify(vm);
  if (const auto i = pointing::hmm::ParseSpottingInput(input)) {
    options.spotting.input = *i;
  } else {
    throw po::error("--stage2-input must be state_mean or posterior, not '" + input + "'");
  }
  if (const auto d = pointing::hmm::ParseSpottingDecision(decision)) {
    options.spotting.decision = *d;
  } else {
    throw po::error("--decision must be window or network, not '" + decision + "'");
  }
  if (vm.count("all-windows")) options.whole_windows_only = false;
  if (!pointing::training::SetFeatureSet(features, &options.spotting))
    throw po::error(
        "--features must be paper, observed_hand, observed_velocity, observed_speed or "
        "observed_lookahead, not '" +
        features + "'");
  if (!class_components.empty()) {
    if (const auto k = pointing::training::ParseClassComponents(class_components)) {
      options.spotting.class_components = *k;
    } else {
      throw po::error("--class-components must be three integers >= 0 such as 4,2,2, not '" +
                      class_components + "'");
    }
  }
  if (options.spotting.observed_extension && !options.spotting.observed_hand)
    throw po::error("--observed-extension needs --features observed_hand or observed_velocity");
  options.spotting.Validate();
  if (std::string why; !options.hemisphere.IsValid(&why)) throw po::error("stage 1: " + why);
  options.subjects = SplitList(subjects);
  options.exclude_subjects = SplitList(exclude);

  // The models are written after training: a folder that cannot take them fails now.
  pointing::CreateOutputFolder(out_dir, "models");
  pointing::CheckWritable(std::filesystem::path(out_dir) / pointing::hmm::kHemisphereFile);
  pointing::CheckWritable(std::filesystem::path(out_dir) / pointing::hmm::kSpottingFile);

  const pointing::dataset::Dataset data = pointing::dataset::ReadDataset(data_dir);
  if (data.takes.empty()) throw pointing::FileError(data_dir, "", "dataset has no takes");
  std::unique_ptr<boost::timer::progress_display> bar;
  pointing::training::TrainingSummary summary;
  const bool show = !vm.count("no-progress");
  const auto models = pointing::training::Train(data, options, &summary, [&](int done, int total) {
    if (!show) return;
    if (!bar) bar = std::make_unique<boost::timer::progress_display>(total, std::cerr);
    while (static_cast<int>(bar->count()) < done) ++(*bar);
  });
  for (const auto& s : summary.skipped) spdlog::warn("skipped {}", s);
  pointing::training::SaveModels(out_dir, models);
  std::cout << summary.Report() << "\nmodels written to " << out_dir << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return pointing::RunCli("pointing-train", argc, argv, Run); }
