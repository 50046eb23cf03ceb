// pointing-bench: the whole onboard chain on one core, stage by stage (issue 8).
//
//   pointing-bench [--resolution 320x240|640x480] [--frames N] [--json]
//
// A stage-2 take of simulated subject 1 (seed 1, sampled at --fps) is rendered frame by frame in
// memory (untimed) and each frame goes through: rectification remap (real maps of the
// calibration, as a camera that is not pre-rectified needs) -> BodyTracker (depth in the regions
// it needs, detection when it runs, the three particle filters) -> cascade (stage 1 + stage 2)
// -> direction, task and events (pipeline::Recognizer). cv::setNumThreads(1), one thread; the
// first --warmup frames are not counted. The stage-1 / stage-2 split is measured with a second,
// stage-1-only cascade fed the same rows (not part of the frame time): stage 2 = cascade - that.
// In the same run OpenCV's StereoSGBM on the full frame (3-way, 64 disparities at 640x480, 32 at
// 320x240, block 5) is timed as a reference.
//
// Output: a table on stdout, or with --json one object (docs/performance.md lists the keys).
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "capture/calibration.h"
#include "common/cli.h"
#include "common/stats.h"
#include "hmm/cascade.h"
#include "hmm/model_io.h"
#include "pipeline/cascade_provider.h"
#include "pipeline/recognizer.h"
#include "pipeline/tools/camera_of.h"
#include "sim/renderer.h"
#include "sim/simulator.h"
#include "track/body_tracker.h"

namespace fs = std::filesystem;
namespace po = boost::program_options;
using namespace pointing;

namespace {

// Stage times are this thread's CPU time (CLOCK_THREAD_CPUTIME_ID), so that other processes on a
// shared machine do not inflate them; --clock wall uses the monotonic wall clock instead.
struct Clock {
  using time_point = double;  // milliseconds
  static inline clockid_t id = CLOCK_THREAD_CPUTIME_ID;
  static time_point now() {
    timespec t{};
    clock_gettime(id, &t);
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
  }
};

double Ms(Clock::time_point a, Clock::time_point b) { return b - a; }
double WallS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Nearest-rank quantile (common/stats.h); 0 for no samples.
double Quantile(const std::vector<double>& v, double q) {
  return pointing::Quantile(v, q).value_or(0.0);
}

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: kilobytes
}

int Run(int argc, char** argv) {
  const fs::path source_dir = POINTING_SOURCE_DIR;
  po::options_description desc("pointing-bench: the onboard chain per stage on one core");
  // clang-format off
  desc.add_options()
    ("help,h", "show this help")
    ("resolution", po::value<std::string>()->default_value("640x480"), "320x240 or 640x480")
    ("frames", po::value<int>()->default_value(600), "timed frames (after the warm-up)")
    ("warmup", po::value<int>()->default_value(30), "untimed frames first")
    ("fps", po::value<double>()->default_value(30.0), "frame rate the take is sampled at, frames/s")
    ("sgbm-every", po::value<int>()->default_value(10), "time StereoSGBM on every N-th frame")
    ("models", po::value<std::string>()->default_value((source_dir / "models").string()),
     "models folder (hemisphere.yml, spotting.yml)")
    ("clock", po::value<std::string>()->default_value("cpu"),
     "cpu: this thread's CPU time per stage (shared machines); wall: the monotonic clock")
    ("json", "print one JSON object instead of the table");
  // clang-format on
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, desc), vm);
  po::notify(vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  spdlog::set_default_logger(spdlog::stderr_color_mt("pointing-bench"));
  const std::string resolution = vm["resolution"].as<std::string>();
  const int frames_wanted = vm["frames"].as<int>(), warmup = vm["warmup"].as<int>();
  const int sgbm_every = vm["sgbm-every"].as<int>();
  if (frames_wanted < 1 || warmup < 0 || sgbm_every < 1)
    throw std::invalid_argument("--frames and --sgbm-every must be >= 1, --warmup >= 0");
  const std::string clock = vm["clock"].as<std::string>();
  if (clock != "cpu" && clock != "wall")
    throw std::invalid_argument("--clock must be cpu or wall, not '" + clock + "'");
  Clock::id = clock == "cpu" ? CLOCK_THREAD_CPUTIME_ID : CLOCK_MONOTONIC;
  cv::setNumThreads(1);

  // The take: subject 1 of seed 1, long enough for warm-up + frames (more gestures if needed).
  sim::SimulatorOptions sim_options;
  sim_options.subjects = 1;
  sim_options.seed = 1;
  sim_options.fps = vm["fps"].as<double>();
  sim_options.resolution = resolution;  // validated by the simulator
  sim_options.markers = false;
  sim_options.cascade_takes = 1;
  sim_options.gestures_per_take =
      std::max(10, static_cast<int>(std::ceil((warmup + frames_wanted) / sim_options.fps / 6.0)));
  const sim::Simulator simulator(sim_options);
  const sim::SimulatedTake take = simulator.Simulate(simulator.Scripts().front());
  const int total = std::min<int>(warmup + frames_wanted, static_cast<int>(take.poses.size()));
  if (total <= warmup) throw std::invalid_argument("the take is shorter than the warm-up");
  sim::Renderer renderer(simulator.world(), simulator.camera(), sim::RenderOptions{}, 1);
  renderer.SetSubject(take.script.subject);

  // A calibration that is not flagged rectified, so the remap runs with real maps.
  capture::StereoCalibration calibration = simulator.camera().ToCalibration();
  calibration.rectified = false;
  const capture::Rectification rectification = capture::ComputeRectification(calibration);
  const detect::StereoCamera camera = pipeline::CameraOf(calibration, rectification);
  const dataset::Scene& scene = simulator.world().scene;

  track::BodyTracker tracker(camera);
  const fs::path models = vm["models"].as<std::string>();
  pipeline::CascadePhaseProvider cascade(models, scene);
  pipeline::Recognizer recognizer(scene, nullptr);
  auto stage1_model = std::make_shared<const hmm::HemisphereModel>(
      hmm::LoadHemisphereModel(models / hmm::kHemisphereFile));
  hmm::Cascade stage1_only(stage1_model, nullptr, pipeline::CascadeOptionsFor(scene));

  const int sgbm_disparities = camera.width >= 640 ? 64 : 32, block = 5;
  auto sgbm = cv::StereoSGBM::create(0, sgbm_disparities, block, 8 * 3 * block * block,
                                     32 * 3 * block * block, 1, 63, 10, 100, 32,
                                     cv::StereoSGBM::MODE_SGBM_3WAY);

  static constexpr const char* kStages[] = {"rectify", "track", "cascade_stage1", "cascade_stage2",
                                            "direction_task_events"};
  std::map<std::string, std::vector<double>> stage_ms;
  std::vector<double> frame_ms, redetect_ms, sgbm_ms;
  sim::RenderedFrame rendered;
  cv::Mat left, right, grey_left, grey_right, disparity;
  std::int64_t events = 0;
  const double bench_start_s = WallS();
  double chain_wall_s = 0.0;
  for (int k = 0; k < total; ++k) {
    renderer.Render(take.poses[k], &rendered);
    const double time_s = take.take.tracks[k].time_s;

    const double w0 = WallS();
    const auto t0 = Clock::now();
    capture::Rectify(rectification, rendered.left, rendered.right, &left, &right);
    const auto t1 = Clock::now();
    track::FrameInput input;
    input.frame = k;
    input.time_s = time_s;
    input.left = left;
    input.right = right;
    const track::BodyState body = tracker.Process(input);
    const dataset::TrackRow row = track::ToTrackRow(body);
    const auto t2 = Clock::now();
    const pipeline::PhaseEstimate estimate = cascade.Step(row);
    const auto t3 = Clock::now();
    const pipeline::RecognizedFrame& recognized = recognizer.Process(row, estimate);
    const auto t4 = Clock::now();
    if (k >= warmup) chain_wall_s += WallS() - w0;
    events += static_cast<std::int64_t>(recognized.events.size());

    // Outside the frame: the stage-1-only cascade on the same row, and the SGBM reference.
    const auto s0 = Clock::now();
    stage1_only.Process(pipeline::ToBodyFrame(row));
    const auto s1 = Clock::now();
    if (k < warmup) continue;
    const double cascade_ms = Ms(t2, t3), stage1_ms = std::min(cascade_ms, Ms(s0, s1));
    stage_ms["rectify"].push_back(Ms(t0, t1));
    stage_ms["track"].push_back(Ms(t1, t2));
    stage_ms["cascade_stage1"].push_back(stage1_ms);
    stage_ms["cascade_stage2"].push_back(cascade_ms - stage1_ms);
    stage_ms["direction_task_events"].push_back(Ms(t3, t4));
    frame_ms.push_back(Ms(t0, t4));
    if (body.detection_ran || body.hand_detection_ran) redetect_ms.push_back(Ms(t0, t4));
    if ((k - warmup) % sgbm_every == 0) {
      cv::cvtColor(left, grey_left, cv::COLOR_BGR2GRAY);
      cv::cvtColor(right, grey_right, cv::COLOR_BGR2GRAY);
      const auto g0 = Clock::now();
      sgbm->compute(grey_left, grey_right, disparity);
      sgbm_ms.push_back(Ms(g0, Clock::now()));
    }
  }
  const double wall_s = WallS() - bench_start_s;

  double frame_total_ms = 0.0;
  for (double v : frame_ms) frame_total_ms += v;
  nlohmann::json j;
  j["resolution"] = resolution;
  j["clock"] = clock == "cpu" ? "thread_cpu" : "wall";
  j["fps_wall"] = chain_wall_s > 0 ? static_cast<double>(frame_ms.size()) / chain_wall_s : 0.0;
  j["frames"] = frame_ms.size();
  j["fps"] =
      frame_total_ms > 0 ? 1000.0 * static_cast<double>(frame_ms.size()) / frame_total_ms : 0.0;
  j["frame_ms_median"] = Quantile(frame_ms, 0.5);
  j["frame_ms_p99"] = Quantile(frame_ms, 0.99);
  j["frame_ms_max"] = Quantile(frame_ms, 1.0);
  j["redetect_frames"] = redetect_ms.size();
  j["redetect_ms_max"] = Quantile(redetect_ms, 1.0);
  for (const char* s : kStages) {
    j["stages"][s] = {{"median_ms", Quantile(stage_ms[s], 0.5)},
                      {"p99_ms", Quantile(stage_ms[s], 0.99)}};
  }
  const double sgbm_median = Quantile(sgbm_ms, 0.5);
  j["sgbm_full_frame_ms"] = sgbm_median;
  j["sgbm_disparities"] = sgbm_disparities;
  j["sgbm_runs"] = sgbm_ms.size();
  j["ratio_to_sgbm"] = sgbm_median > 0 ? Quantile(frame_ms, 0.5) / sgbm_median : 0.0;
  j["peak_rss_mb"] = PeakRssMb();
  j["events"] = events;
  j["tracker"] = tracker.summary().BriefReport();
  spdlog::info("{} frames ({} warm-up) of {} in {:.1f} s wall including rendering", total, warmup,
               resolution, wall_s);
  if (vm.count("json")) {
    std::cout << j.dump() << "\n";
    return 0;
  }
  std::printf("%s, %zu frames, one thread, %s time\n", resolution.c_str(), frame_ms.size(),
              clock == "cpu" ? "thread CPU" : "wall");
  std::printf("%-24s %10s %10s\n", "stage", "median ms", "p99 ms");
  for (const char* s : kStages)
    std::printf("%-24s %10.3f %10.3f\n", s, Quantile(stage_ms[s], 0.5),
                Quantile(stage_ms[s], 0.99));
  std::printf("%-24s %10.3f %10.3f\n", "whole frame", Quantile(frame_ms, 0.5),
              Quantile(frame_ms, 0.99));
  std::printf(
      "fps %.1f (wall clock: %.1f); re-detection frames %zu, worst %.2f ms; peak RSS %.1f MB\n",
      j["fps"].get<double>(), j["fps_wall"].get<double>(), redetect_ms.size(),
      Quantile(redetect_ms, 1.0), PeakRssMb());
  std::printf(
      "StereoSGBM full frame (3-way, %d disparities, block %d): %.2f ms median of %zu; "
      "ratio (our frame / SGBM) %.3f\n",
      sgbm_disparities, block, sgbm_median, sgbm_ms.size(), j["ratio_to_sgbm"].get<double>());
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return pointing::RunCli("pointing-bench", argc, argv, Run); }
