// pointing-recognize: the track-level recognizer over recorded takes (tracks.csv), writing the
// events of `pointing-robot` and, with --evaluate, the per-estimator scores of
// pipeline/evaluate.h. Phases come from the cascade (--models) or from the takes' labels.
//
//   pointing-recognize --take data/sample/s01/take01 [--events udp://127.0.0.1:9000]
//   pointing-recognize --data corpus/ --evaluate report.json --events /dev/null
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <boost/program_options.hpp>
#include <csignal>
#include <filesystem>
#include <iostream>

#include "common/atomic_file.h"
#include "common/check.h"
#include "common/cli.h"
#include "dataset/io.h"
#include "pipeline/config.h"
#include "pipeline/evaluate.h"
#include "pipeline/recognizer.h"
#include "pipeline/sinks.h"
#include "pipeline/trace.h"
#ifdef POINTING_HAVE_CASCADE
#include "pipeline/cascade_provider.h"
#endif

namespace fs = std::filesystem;
namespace po = boost::program_options;
using namespace pointing;

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

struct Input {
  std::vector<dataset::Take> takes;
  std::vector<dataset::Scene> scenes;  // one per take
};

Input ReadInput(const po::variables_map& vm) {
  Input in;
  std::optional<dataset::Scene> scene_override;
  if (vm.count("scene")) scene_override = dataset::ReadScene(vm["scene"].as<std::string>());
  if (vm.count("data")) {
    dataset::Dataset d = dataset::ReadDataset(vm["data"].as<std::string>());
    for (auto& t : d.takes) {
      in.scenes.push_back(scene_override ? *scene_override : d.SceneOf(t));
      in.takes.push_back(std::move(t));
    }
  }
  if (vm.count("take")) {
    for (const auto& dir : vm["take"].as<std::vector<std::string>>()) {
      dataset::Take t = dataset::ReadTake(dir);
      dataset::Scene scene;
      if (scene_override) {
        scene = *scene_override;
      } else if (t.scene) {
        scene = *t.scene;
      } else if (fs::exists(fs::path(dir).parent_path().parent_path() / "scene.yml")) {
        scene = dataset::ReadScene(fs::path(dir).parent_path().parent_path() / "scene.yml");
      } else {
        throw FileError(dir, "scene.yml", "no scene for this take (give --scene)");
      }
      in.scenes.push_back(std::move(scene));
      in.takes.push_back(std::move(t));
    }
  }
  return in;
}

int Run(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("pointing-recognize"));
  po::options_description desc("pointing-recognize options");
  // clang-format off
  desc.add_options()
    ("help,h", "show this help")
    ("take", po::value<std::vector<std::string>>(), "take folder (repeatable, or bare arguments); its scene.yml, else ../../scene.yml")
    ("data", po::value<std::string>(), "dataset folder (scene.yml + <subject>/<take>/)")
    ("scene", po::value<std::string>(), "scene.yml overriding the takes' scenes")
    ("phases", po::value<std::string>()->default_value("auto"),
     "phase provider: cascade (needs --models), labels (labels.csv), auto (cascade when the models exist)")
    ("models", po::value<std::string>()->default_value(std::string(POINTING_SOURCE_DIR) + "/models"),
     "models folder (hemisphere.yml, spotting.yml)")
    ("config", po::value<std::string>(), "YAML onto the recognizer options (see --print-config)")
    ("estimator", po::value<std::string>(), "direction estimator, overrides the config")
    ("events", po::value<std::string>(), "stdout | FILE | udp://HOST:PORT (default stdout, none with --evaluate -)")
    ("evaluate", po::value<std::string>(), "write per-estimator scores (JSON) to FILE or - (stdout)")
    ("trace", po::value<std::string>(), "per-frame CSV trace (pipeline/trace.h) of a single take")
    ("print-config", "print the effective options as YAML and exit");
  // clang-format on
  po::variables_map vm;
  po::positional_options_description positional;
  positional.add("take", -1);  // bare arguments are take folders
  po::store(po::command_line_parser(argc, argv).options(desc).positional(positional).run(), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  const pipeline::RecognizerOptions options = pipeline::ToolRecognizerOptions(
      vm.count("config") ? vm["config"].as<std::string>() : "",
      vm.count("estimator") ? vm["estimator"].as<std::string>() : "");
  if (vm.count("print-config")) {
    std::cout << pipeline::ToYaml(options);
    return 0;
  }
  if (!vm.count("take") && !vm.count("data")) throw std::invalid_argument("give --take or --data");

  // Phase provider.
  std::string phases = vm["phases"].as<std::string>();
  const fs::path models = vm["models"].as<std::string>();
  if (phases == "auto") {
#ifdef POINTING_HAVE_CASCADE
    phases = fs::exists(models / "hemisphere.yml") ? "cascade" : "labels";
#else
    phases = "labels";
#endif
    if (phases == "labels")
      spdlog::warn("no models in {}: phases from the takes' labels", models.string());
  }
  pipeline::ProviderFactory factory;
  if (phases == "labels") {
    factory = [](const dataset::Take& take,
                 const dataset::Scene&) -> std::unique_ptr<pipeline::PhaseProvider> {
      if (!take.labels)
        throw FileError((take.dir / "labels.csv").string(), "", "missing (--phases labels)");
      return std::make_unique<pipeline::LabelPhaseProvider>(*take.labels);
    };
  } else if (phases == "cascade") {
#ifdef POINTING_HAVE_CASCADE
    pipeline::CascadePhaseProvider probe(models);  // fail early on bad model files
    factory = [models](const dataset::Take&,
                       const dataset::Scene& scene) -> std::unique_ptr<pipeline::PhaseProvider> {
      return std::make_unique<pipeline::CascadePhaseProvider>(models, scene);
    };
#else
    throw std::invalid_argument("--phases cascade: built without src/hmm");
#endif
  } else {
    throw std::invalid_argument("--phases must be cascade, labels or auto, not '" + phases + "'");
  }

  const bool evaluate_to_stdout = vm.count("evaluate") && vm["evaluate"].as<std::string>() == "-";
  // The scores are written after the last take: a path that cannot take them fails now.
  if (vm.count("evaluate") && !evaluate_to_stdout) CheckWritable(vm["evaluate"].as<std::string>());
  const Input input = ReadInput(vm);
  std::unique_ptr<pipeline::EventSink> sink;
  if (vm.count("events")) {
    sink = pipeline::OpenSink(vm["events"].as<std::string>());
  } else if (!evaluate_to_stdout) {
    sink = pipeline::OpenSink("stdout");
  }

  std::unique_ptr<pipeline::TraceWriter> trace;
  if (vm.count("trace")) {
    if (input.takes.size() != 1) throw std::invalid_argument("--trace needs exactly one take");
    trace = std::make_unique<pipeline::TraceWriter>(vm["trace"].as<std::string>());
  }

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  pipeline::EvaluationOptions eval_options;
  eval_options.recognizer = options;
  pipeline::EvaluationReport report;
  pipeline::EventCounts totals;
  std::int64_t frames = 0;
  const bool many = input.takes.size() > 1;
  for (std::size_t k = 0; k < input.takes.size() && !g_stop; ++k) {
    const dataset::Take& take = input.takes[k];
    const dataset::Scene& scene = input.scenes[k];
    if (phases == "labels" && !take.labels) {
      spdlog::warn("{}: no labels.csv, skipped (--phases labels)", take.dir.string());
      continue;
    }
    if (vm.count("evaluate") && !pipeline::EvaluateTake(take, scene, factory, eval_options, report))
      spdlog::warn("{}: no labels.csv, not evaluated", take.dir.string());
    pipeline::Recognizer recognizer(scene, factory(take, scene), options);
    for (const auto& row : take.tracks) {
      if (g_stop) break;
      const auto& frame = recognizer.Process(row);
      ++frames;
      if (trace) trace->Write(frame);
      if (!sink) continue;
      for (const auto& e : frame.events) {
        nlohmann::json j = pipeline::ToJson(e, recognizer.X_robot_camera());
        if (many) j["take"] = take.subject + "/" + take.name;
        sink->Write(j);
      }
    }
    const auto s = recognizer.summary();
    totals.phase += s.events.phase;
    totals.target_selected += s.events.target_selected;
    totals.guidance += s.events.guidance;
    totals.cursor += s.events.cursor;
    totals.gestures += s.events.gestures;
    spdlog::info("{}/{}: {}", take.subject, take.name, s.BriefReport());
  }
  spdlog::info(
      "{} takes, {} frames; events: {} phase, {} target_selected, {} guidance, {} cursor{}",
      input.takes.size(), frames, totals.phase, totals.target_selected, totals.guidance,
      totals.cursor, g_stop ? " (stopped by signal)" : "");
  if (sink)
    spdlog::info("sink {}: {} written, {} dropped", sink->destination(), sink->stats().written,
                 sink->stats().dropped);
  if (vm.count("evaluate")) {
    const std::string text = report.ToJson().dump(2) + "\n";
    if (evaluate_to_stdout) {
      std::cout << text;
    } else {
      WriteFileAtomically(vm["evaluate"].as<std::string>(), text);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return pointing::RunCli("pointing-recognize", argc, argv, Run); }
