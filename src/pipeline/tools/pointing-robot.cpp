// pointing-robot: the onboard process. A stereo (or RGB-D) source -> BodyTracker -> cascade
// (stage 1 + stage 2) -> direction -> task -> JSON Lines events on stdout, a file or UDP.
//
//   pointing-robot                                   # replays the shipped sample data/sample/
//   pointing-robot --source aravis:ID1,ID2 --calibration calib.yml --scene room.yml
//                  --events udp://127.0.0.1:9000
//
// Logs go to stderr; the event sink gets the events only. SIGINT / SIGTERM stop it cleanly with
// a summary (frames, fps, events per type).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "capture/calibration.h"
#include "capture/depth.h"
#include "capture/stereo_source.h"
#include "common/atomic_file.h"
#include "common/check.h"
#include "common/cli.h"
#include "common/stats.h"
#include "common/yaml_reader.h"
#include "dataset/io.h"
#include "hmm/body.h"
#include "pipeline/cascade_provider.h"
#include "pipeline/config.h"
#include "pipeline/recognizer.h"
#include "pipeline/sinks.h"
#include "pipeline/tools/camera_of.h"
#include "pipeline/tools/sepo_frame.h"
#include "pipeline/trace.h"
#include "sepo/interface.h"
#include "track/body_tracker.h"
#include "track/config.h"

namespace fs = std::filesystem;
namespace po = boost::program_options;
using namespace pointing;

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

// The first take (a folder with frames.csv) under `root`, in name order.
std::optional<fs::path> FirstImageTake(const fs::path& root) {
  if (fs::exists(root / "frames.csv")) return root;
  std::vector<fs::path> takes;
  if (!fs::is_directory(root)) return std::nullopt;
  for (const auto& subject : fs::directory_iterator(root)) {
    if (!subject.is_directory()) continue;
    for (const auto& take : fs::directory_iterator(subject.path())) {
      if (fs::exists(take.path() / "frames.csv")) takes.push_back(take.path());
    }
  }
  if (takes.empty()) return std::nullopt;
  return *std::min_element(takes.begin(), takes.end());
}

// A recording's scene: its own scene.yml, else the dataset's two levels up.
std::optional<fs::path> SceneBeside(const fs::path& take) {
  for (const fs::path& p : {take / "scene.yml", take.parent_path().parent_path() / "scene.yml"}) {
    if (fs::exists(p)) return p;
  }
  return std::nullopt;
}

// Draws the tracked parts, the ray, the phase likelihoods and the task on the left image.
class Overlay {
 public:
  Overlay(const detect::StereoCamera& camera, const dataset::Scene& scene)
      : camera_(camera), scene_(scene) {}

  void Draw(const track::BodyState& body, const pipeline::RecognizedFrame& frame, cv::Mat* image) {
    auto pixel = [&](const Eigen::Vector3d& p) -> std::optional<cv::Point> {
      if (p.z() <= 0.05) return std::nullopt;
      const Eigen::Vector2d uv = camera_.Project(p);
      return cv::Point(static_cast<int>(std::lround(uv.x())),
                       static_cast<int>(std::lround(uv.y())));
    };
    const int scale = std::max(1, image->cols / 320);
    for (const auto& object : scene_.objects) {
      if (auto c = pixel(object.center)) {
        cv::drawMarker(*image, *c, {200, 200, 200}, cv::MARKER_TILTED_CROSS, 6 * scale, 1);
      }
    }
    const std::pair<const track::PartState*, cv::Scalar> parts[] = {
        {&body.head, {0, 255, 255}},
        {&body.left_hand, {255, 0, 0}},
        {&body.right_hand, {0, 0, 255}}};
    for (const auto& [part, colour] : parts) {
      if (!part->observed()) continue;
      if (auto c = pixel(part->p_camera)) cv::circle(*image, *c, 6 * scale, colour, 2);
    }
    if (frame.ray_camera) {
      // The ray from its origin to 5 m, clipped in front of the camera.
      std::optional<cv::Point> previous;
      for (double t = 0.0; t <= 5.0; t += 0.1) {
        const auto c = pixel(frame.ray_camera->At(t));
        if (c && previous) cv::line(*image, *previous, *c, {0, 255, 0}, scale);
        previous = c;
      }
    }
    static constexpr const char* kPhases[] = {"non_gesture", "move_to", "point_to"};
    if (frame.estimate.log_likelihoods) {
      const auto& ll = *frame.estimate.log_likelihoods;
      const double best = *std::max_element(ll.begin(), ll.end());
      for (int i = 0; i < 3; ++i) {
        // Bar length: likelihood relative to the best window, on a log scale over 20 nats.
        const double rel = std::clamp(1.0 + (ll[i] - best) / 20.0, 0.0, 1.0);
        const int y = 12 * scale * (i + 1);
        cv::rectangle(*image, {4, y - 8 * scale}, {4 + static_cast<int>(60 * scale * rel), y},
                      {0, 200, 0}, cv::FILLED);
        cv::putText(*image, kPhases[i], {70 * scale, y}, cv::FONT_HERSHEY_PLAIN, 0.7 * scale,
                    {255, 255, 255}, 1);
      }
    }
    std::string text = kPhases[static_cast<int>(frame.estimate.phase)];
    if (frame.task && frame.estimate.phase != dataset::Phase::kNonGesture) {
      if (const auto* target = frame.task->target()) {
        text += "  target: " + target->id;
      } else if (frame.task->cursor) {
        text += "  cursor";
      } else {
        text += "  guidance";
      }
    }
    cv::putText(*image, text, {4, image->rows - 6 * scale}, cv::FONT_HERSHEY_PLAIN, 0.8 * scale,
                {255, 255, 255}, 1);
  }

 private:
  detect::StereoCamera camera_;
  const dataset::Scene& scene_;
};

int Run(int argc, char** argv) {
  const fs::path source_dir = POINTING_SOURCE_DIR;
  po::options_description desc(
      "pointing-robot: the onboard pointing-gesture recognizer (events as JSON Lines)");
  // clang-format off
  desc.add_options()
    ("help,h", "show this help")
    ("source", po::value<std::string>(),
     "source URI: recording:TAKE_DIR, video:L,R, v4l2:/dev/videoN[,..], aravis:ID1,ID2, rgbd:TAKE_DIR "
     "(default: the shipped sample data/sample/)")
    ("calibration", po::value<std::string>(), "calibration.yml (default: the source's own)")
    ("models", po::value<std::string>()->default_value((source_dir / "models").string()),
     "models folder (hemisphere.yml, spotting.yml)")
    ("scene", po::value<std::string>(), "scene.yml (default: the recording's)")
    ("config", po::value<std::string>(),
     "YAML onto the recognizer options and, under `tracker:`, the tracker's (see --print-config)")
    ("estimator", po::value<std::string>(),
     "direction estimator (overrides the config; default forearm_projection, docs/direction.md)")
    ("events", po::value<std::string>()->default_value("stdout"), "stdout | FILE | udp://HOST:PORT")
    ("frames", po::value<std::int64_t>()->default_value(0), "stop after N frames (0: all)")
    ("realtime", po::value<int>()->default_value(0),
     "file sources: 1 = replay at the recorded timestamps, 0 = as fast as possible")
    ("seed", po::value<std::uint64_t>(),
     "seed of the particle filters (overrides the config's tracker.seed; default 1)")
    ("show", "show the overlay in an OpenCV window")
    ("overlay", po::value<std::string>(), "write the overlay: FILE.mp4/.avi, or a folder for PNGs")
    ("tracks", po::value<std::string>(),
     "write the tracker's rows as fed to the cascade (a tracks.csv) on exit")
    ("trace", po::value<std::string>(), "per-frame CSV trace of the recognizer (pipeline/trace.h)")
    ("confirm", po::value<std::string>()->default_value("none"),
     "none (the cascade's Point_To decides) | raise-other-hand (SEPO's confirmation and object "
     "tracking: events selection_confirmed, tracking, tracking_lost; docs/sepo.md)")
    ("print-config", "print the effective recognizer and tracker options as YAML (a config "
     "file) and exit")
    ("verbose,v", "debug logging");
  // clang-format on
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, desc), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt("pointing-robot"));
  spdlog::set_level(vm.count("verbose") ? spdlog::level::debug : spdlog::level::info);

  // One parse of --config feeds both loaders: the recognizer's keys and the `tracker:` section.
  std::optional<YamlFile> config;
  if (vm.count("config")) config = LoadYamlFile(vm["config"].as<std::string>());
  const pipeline::RecognizerOptions options = pipeline::ToolRecognizerOptions(
      config ? &*config : nullptr, vm.count("estimator") ? vm["estimator"].as<std::string>() : "",
      pipeline::OnboardRecognizerOptions());
  const std::string confirm = vm["confirm"].as<std::string>();
  if (confirm != "none" && confirm != "raise-other-hand")
    throw std::invalid_argument("--confirm must be none or raise-other-hand, not " + confirm);
  // The tracker: built-in defaults (with the scene's floor once it is known), then the file's
  // `tracker:`, then the command line (--seed, --confirm) has the last word (docs/events.md).
  const auto tracker_options_over = [&](track::BodyTrackerOptions o) {
    if (config) o = track::LoadBodyTrackerOptions(*config, o);
    if (vm.count("seed")) o.seed = vm["seed"].as<std::uint64_t>();
    if (confirm == "raise-other-hand") {
      // SEPO's set-up: a person beside the table at the left border (docs/sepo.md).
      o.depth.match_left_border = true;
      o.person.keep_cut_by_band = true;
    }
    return o;
  };
  if (vm.count("print-config")) {
    std::cout << pipeline::ToYaml(options) << track::ToYaml(tracker_options_over({}));
    return 0;
  }
  const std::int64_t max_frames = vm["frames"].as<std::int64_t>();
  if (max_frames < 0)
    throw std::invalid_argument("--frames must be >= 0 (0: all frames), not " +
                                std::to_string(max_frames));
  // --tracks is written on exit: a path that cannot take it fails now, not after the run.
  if (vm.count("tracks")) CheckWritable(vm["tracks"].as<std::string>());

  // Source: the shipped sample unless told otherwise.
  std::string uri;
  std::optional<fs::path> recording;
  if (vm.count("source")) {
    uri = vm["source"].as<std::string>();
    for (const char* scheme : {"recording:", "rgbd:"}) {
      if (uri.rfind(scheme, 0) == 0) {
        recording = fs::path(uri.substr(std::string(scheme).size()));
        recording = fs::path(recording->string().substr(0, recording->string().find('?')));
      }
    }
  } else {
    recording = FirstImageTake(source_dir / "data" / "sample");
    if (!recording)
      throw FileError((source_dir / "data/sample").string(), "", "no recorded take found");
    uri = "recording:" + recording->string();
  }
  capture::SourceOptions source_options;
  source_options.realtime = vm["realtime"].as<int>() != 0;
  auto source = capture::OpenSource(uri, source_options);

  std::optional<capture::StereoCalibration> calibration;
  if (vm.count("calibration")) {
    calibration = capture::LoadCalibration(vm["calibration"].as<std::string>());
  } else {
    calibration = source->calibration();
  }
  if (!calibration)
    throw std::invalid_argument(source->Describe() + " has no calibration: give --calibration");

  dataset::Scene scene;
  if (vm.count("scene")) {
    scene = dataset::ReadScene(vm["scene"].as<std::string>());
  } else if (const auto path = recording ? SceneBeside(*recording) : std::nullopt) {
    scene = dataset::ReadScene(*path);
  } else {
    spdlog::warn("no scene.yml: guidance only (give --scene)");
  }

  const capture::Rectification rectification = capture::ComputeRectification(*calibration);
  const detect::StereoCamera camera = pipeline::CameraOf(*calibration, rectification);
  // The floor the tracker removes and measures the body's height from is the scene's (the
  // camera's own mounting), unless the config's tracker.person sets it.
  track::BodyTrackerOptions scene_tracker;
  scene_tracker.person.floor_point = scene.floor_point;
  scene_tracker.person.floor_normal = scene.floor_normal;
  const track::BodyTrackerOptions tracker_options = tracker_options_over(scene_tracker);
  track::BodyTracker tracker(camera, tracker_options);
  hmm::CascadeOptions cascade_options;
  // SEPO's protocol: a hand raised over the shoulder confirms; it is not the pointing hand.
  if (confirm == "raise-other-hand")
    cascade_options.body.confirming_raise_deg = hmm::kSepoConfirmingRaiseDeg;
  pipeline::Recognizer recognizer(scene,
                                  std::make_unique<pipeline::CascadePhaseProvider>(
                                      vm["models"].as<std::string>(), scene, cascade_options),
                                  options);
  auto sink = pipeline::OpenSink(vm["events"].as<std::string>());
  std::unique_ptr<pipeline::TraceWriter> trace;
  if (vm.count("trace"))
    trace = std::make_unique<pipeline::TraceWriter>(vm["trace"].as<std::string>());
  std::optional<sepo::SepoInterface> sepo_ui;  // --confirm raise-other-hand (docs/sepo.md)
  if (confirm == "raise-other-hand") {
    // RGB-D frames carry depth images; the baseline is then only a placeholder.
    sepo_ui.emplace(sepo::StereoGeometry{camera.focal_px, camera.cx, camera.cy,
                                         camera.baseline_m > 0 ? camera.baseline_m : 1.0});
  }
  cv::Mat sepo_depth;
  spdlog::info("{} -> {} ({}x{}, f={:.0f} px, baseline {:.3f} m, {} objects, estimator {})",
               source->Describe(), sink->destination(), camera.width, camera.height,
               camera.focal_px, camera.baseline_m, scene.objects.size(), options.estimator);

  const bool show = vm.count("show") > 0;
  std::string overlay_path = vm.count("overlay") ? vm["overlay"].as<std::string>() : "";
  const bool overlay_video =
      !overlay_path.empty() && (overlay_path.ends_with(".mp4") || overlay_path.ends_with(".avi"));
  if (!overlay_path.empty() && !overlay_video) CreateOutputFolder(overlay_path, "overlay");
  cv::VideoWriter writer;
  Overlay overlay(camera, scene);

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  capture::StereoFrame frame;
  cv::Mat left, right, canvas;
  // Processing times of the last kFrameTimes frames (a ring, allocated once): the summary's
  // quantiles cover them, and memory stays flat on runs of any length (scripts/soak.sh).
  constexpr std::size_t kFrameTimes = 8192;
  std::vector<double> frame_ms;
  frame_ms.reserve(kFrameTimes);
  const bool keep_tracks = vm.count("tracks") > 0;
  std::vector<dataset::TrackRow> tracks;
  std::int64_t frames = 0, timeouts = 0;
  double last_time_s = -1e300;
  const auto start = std::chrono::steady_clock::now();
  while (!g_stop && (max_frames <= 0 || frames < max_frames)) {
    const capture::SourceStatus status = source->Next(&frame);
    if (status == capture::SourceStatus::kEndOfStream) break;
    if (status == capture::SourceStatus::kTimeout) {
      ++timeouts;
      spdlog::warn("source timeout: {}", source->error());
      continue;
    }
    if (status == capture::SourceStatus::kError)
      throw std::runtime_error("source error: " + source->error());
    const auto t0 = std::chrono::steady_clock::now();
    if (!rectification.identity && !frame.rgbd()) {
      capture::Rectify(rectification, frame.left, frame.right, &left, &right);
    } else {
      left = frame.left;
      right = frame.right;
    }
    track::FrameInput input;
    input.frame = frame.sequence;
    input.time_s = frame.time_s();
    input.left = left;
    input.right = right;
    input.depth_mm = frame.depth_mm;
    const track::BodyState body = tracker.Process(input);
    dataset::TrackRow row = track::ToTrackRow(body);
    if (row.time_s <= last_time_s) row.time_s = std::nextafter(last_time_s, 1e300);
    last_time_s = row.time_s;
    const pipeline::RecognizedFrame& recognized = recognizer.Process(row);
    if (keep_tracks) tracks.push_back(row);
    for (const auto& event : recognized.events)
      sink->Write(pipeline::ToJson(event, recognizer.X_robot_camera()));
    if (sepo_ui) {
      sepo::SepoFrame f = pipeline::ToSepoFrame(recognized, row);
      if (left.type() == CV_8UC3) {  // CamShift needs colour; grey cameras select without it
        f.images.left_bgr = left;
        if (frame.rgbd()) {
          capture::DepthMmToMetres(frame.depth_mm, &sepo_depth);
          f.images.depth_m = sepo_depth;
        } else if (right.type() == CV_8UC3) {
          f.images.right_bgr = right;
        }
      }
      for (const auto& e : sepo_ui->Step(f).events)
        sink->Write(sepo::ToJson(e, recognizer.X_robot_camera()));
    }
    if (trace) trace->Write(recognized);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (frame_ms.size() < kFrameTimes) {
      frame_ms.push_back(ms);
    } else {
      frame_ms[static_cast<std::size_t>(frames) % kFrameTimes] = ms;
    }
    ++frames;

    if (show || !overlay_path.empty()) {
      if (left.channels() == 1) {
        cv::cvtColor(left, canvas, cv::COLOR_GRAY2BGR);
      } else {
        left.copyTo(canvas);
      }
      overlay.Draw(body, recognized, &canvas);
      if (overlay_video) {
        if (!writer.isOpened()) {
          const int fourcc = overlay_path.ends_with(".avi")
                                 ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G')
                                 : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
          if (!writer.open(overlay_path, fourcc, 10.0, canvas.size())) {
            throw FileError(overlay_path, "", "cannot open the overlay video for writing");
          }
        }
        writer.write(canvas);
      } else if (!overlay_path.empty()) {
        char name[32];
        std::snprintf(name, sizeof(name), "%06lld.png", static_cast<long long>(frame.sequence));
        cv::imwrite((fs::path(overlay_path) / name).string(), canvas);
      }
      if (show) {
        cv::imshow("pointing-robot", canvas);
        if (cv::waitKey(1) == 27) g_stop = true;
      }
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (keep_tracks) {
    dataset::TrackWriteOptions write;
    write.shoulders = true;
    write.elbows = true;
    dataset::WriteTracks(vm["tracks"].as<std::string>(), tracks, write);
  }
  const auto summary = recognizer.summary();
  const auto& stats = source->stats();
  spdlog::info(
      "{} frames in {:.2f} s ({:.1f} frames/s wall; processing median {:.2f} ms, p99 {:.2f} ms){}",
      frames, wall_s, wall_s > 0 ? frames / wall_s : 0.0, Quantile(frame_ms, 0.5).value_or(0.0),
      Quantile(frame_ms, 0.99).value_or(0.0), g_stop ? " (stopped by signal)" : "");
  spdlog::info(
      "events: {} phase, {} target_selected, {} guidance, {} cursor; sink {}: {} written, {} "
      "dropped",
      summary.events.phase, summary.events.target_selected, summary.events.guidance,
      summary.events.cursor, sink->destination(), sink->stats().written, sink->stats().dropped);
  spdlog::info("source: {} pairs, {} unpaired, {} dropped, {} timeouts; tracker: {}", stats.pairs,
               stats.unpaired_left + stats.unpaired_right, stats.dropped, timeouts,
               tracker.summary().BriefReport());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return pointing::RunCli("pointing-robot", argc, argv, Run); }
