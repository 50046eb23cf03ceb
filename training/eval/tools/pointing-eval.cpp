// pointing-eval --data DATASET --report DIR [--models MODELS_DIR]
//
// Without --models: leave-one-subject-out cross-validation (each fold trained with the code of
// pointing-train on the other subjects). With --models: those models scored on every subject.
// Writes DIR/report.json, CSVs, PNG plots and DIR/report.md; prints report.json on stdout.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <boost/program_options.hpp>
#include <iostream>

#include "common/atomic_file.h"
#include "common/check.h"
#include "common/cli.h"
#include "dataset/io.h"
#include "eval/evaluate.h"
#include "eval/report.h"
#include "eval/sepo.h"

namespace po = boost::program_options;

namespace {

int Run(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("pointing-eval"));
  std::string data, report, models, default_estimator, class_components, features;
  pointing::eval::EvalOptions options;
  bool no_plots = false, quiet = false;
  po::options_description desc(
      "pointing-eval --data DATASET --report DIR [--models MODELS_DIR]\n"
      "Leave-one-subject-out evaluation (or scoring of given models); see docs/evaluation.md");
  desc.add_options()("help,h", "this help")("data", po::value(&data), "dataset folder (required)")(
      "report", po::value(&report), "report folder to write (required)")(
      "models", po::value(&models),
      "models folder (hemisphere.yml, spotting.yml): score these instead of cross-validating")(
      "default-estimator", po::value(&default_estimator)->default_value(options.default_estimator),
      "estimator reported as `default` and used for target selection, cursor and guidance")(
      "threads", po::value(&options.threads)->default_value(options.threads), "folds run at once")(
      "no-plots", po::bool_switch(&no_plots), "do not run plots.py")(
      "decision-lag-s",
      po::value(&options.cascade.decision_lag_s)->default_value(options.cascade.decision_lag_s),
      "phase decided this long after the frame it is about (fixed-lag smoothing), seconds")(
      "class-components", po::value(&class_components),
      "cross-validation: stage-2 Gaussians per state of non_gesture,move_to,point_to, e.g. 4,2,2 "
      "(as pointing-train --class-components)")(
      "direction-radius",
      po::value(&options.training.hemisphere.direction_radius)
          ->default_value(options.training.hemisphere.direction_radius),
      "cross-validation: stage-1 direction sphere, arm lengths (pointing-train's flag)")(
      "jump-probability",
      po::value(&options.training.hemisphere.jump_probability)
          ->default_value(options.training.hemisphere.jump_probability),
      "cross-validation: stage-1 jump probability of A (pointing-train's flag)")(
      "observed-extension", po::bool_switch(&options.training.spotting.observed_extension),
      "cross-validation: stage-2 feature |observed hand - shoulder| (pointing-train's flag)")(
      "lookahead-frames",
      po::value(&options.training.spotting.lookahead_frames)
          ->default_value(options.training.spotting.lookahead_frames),
      "cross-validation: model frames observed_lookahead looks ahead (pointing-train's flag)")(
      "features",
      po::value(&features)->default_value(
          pointing::training::FeatureSetName(options.training.spotting)),
      "cross-validation: stage-2 features paper|observed_hand|observed_velocity|observed_speed|"
      "observed_lookahead "
      "(pointing-train's flag)")(
      "window-s",
      po::value(&options.training.spotting.window_s)
          ->default_value(options.training.spotting.window_s),
      "cross-validation: stage-2 window length, seconds (pointing-train's flag)")(
      "emission-weight",
      po::value(&options.training.spotting.network.emission_weight)
          ->default_value(options.training.spotting.network.emission_weight),
      "cross-validation: network decision's emission weight (pointing-train's flag)")(
      "switch-floor",
      po::value(&options.training.spotting.network.switch_floor)
          ->default_value(options.training.spotting.network.switch_floor),
      "cross-validation: network decision's class-switch floor (pointing-train's flag)")(
      "all-windows",
      "cross-validation: train stage 2 on every window labelled by its newest column's frame, not "
      "only whole segments (pointing-train's flag)")(
      "max-windows",
      po::value(&options.training.max_windows_per_class)
          ->default_value(options.training.max_windows_per_class),
      "cross-validation: stage-2 training windows per class at most (pointing-train's flag)")(
      "oracle-hand", po::bool_switch(&options.oracle_hand),
      "diagnostic: non-HMM estimators use the labelled hand, not the cascade's choice")(
      "python", po::value<std::string>(),
      "Python interpreter for plots.py (default /usr/bin/python3)")(
      "quiet,q", po::bool_switch(&quiet), "warnings and errors only on stderr");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, desc), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  if (data.empty() || report.empty()) {
    std::cerr << "pointing-eval: --data and --report are required (see --help)\n";
    return 2;
  }
  if (quiet) spdlog::set_level(spdlog::level::warn);
  if (vm.count("all-windows")) options.training.whole_windows_only = false;
  options.default_estimator = default_estimator;
  if (!pointing::training::SetFeatureSet(features, &options.training.spotting)) {
    std::cerr << "pointing-eval: --features must be paper, observed_hand, observed_velocity, "
                 "observed_speed or observed_lookahead\n";
    return 2;
  }
  if (!class_components.empty()) {
    const auto k = pointing::training::ParseClassComponents(class_components);
    if (!k) {
      std::cerr << "pointing-eval: --class-components must be three integers >= 0 such as 4,2,2\n";
      return 2;
    }
    options.training.spotting.class_components = *k;
  }
  std::string why;
  if (!options.IsValid(&why)) {
    std::cerr << "pointing-eval: " << why << "\n";
    return 2;
  }
  std::string command_line = "pointing-eval";
  for (int i = 1; i < argc; ++i) command_line += std::string(" ") + argv[i];

  // The report is written after the run: a folder that cannot take it fails now.
  pointing::CreateOutputFolder(report, "report");
  pointing::CheckWritable(std::filesystem::path(report) / "report.json");

  const pointing::dataset::Dataset dataset = pointing::dataset::ReadDataset(data);
  spdlog::info("read {} takes of {} subjects from {}", dataset.takes.size(),
               dataset.Subjects().size(), data);
  pointing::eval::EvalSummary summary;
  if (models.empty()) {
    summary = pointing::eval::CrossValidate(dataset, pointing::eval::MakeTrainer(options.training),
                                            options);
  } else {
    summary = pointing::eval::ScoreModels(dataset, pointing::training::LoadModels(models), options);
  }
  for (const auto& w : summary.warnings) spdlog::warn("{}", w);
  pointing::eval::ReportOptions report_options;
  report_options.plots = !no_plots;
  if (vm.count("python")) report_options.python = vm["python"].as<std::string>();
  pointing::eval::WriteReport(report, summary, options, command_line, report_options);
  // SEPO's accuracy study when the dataset has SEPO takes (docs/sepo.md); null otherwise.
  const auto sepo = pointing::eval::AddSepoToReport(report, dataset, summary, options);
  spdlog::info("{}", summary.BriefReport());
  spdlog::info("wrote {}/report.json and report.md", report);
  auto json = pointing::eval::ReportToJson(summary, options);
  if (!sepo.is_null()) json["sepo"] = sepo;
  std::cout << json.dump(2) << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return pointing::RunCli("pointing-eval", argc, argv, Run); }
