// pointing-replay --source URI [--frames N] [--json]: runs a source through the capture stack
// (pairing, rectification when calibrated, depth) and prints its statistics on stdout.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>

#include "capture/depth.h"
#include "capture/stereo_source.h"
#include "capture/tools/source_stats_json.h"
#include "common/cli.h"

namespace po = boost::program_options;
using namespace pointing::capture;

namespace {

cv::Rect ParseRoi(const std::string& text) {
  cv::Rect r;
  char rest = 0;
  if (std::sscanf(text.c_str(), "%d,%d,%d,%d%c", &r.x, &r.y, &r.width, &r.height, &rest) != 4 ||
      r.width <= 0 || r.height <= 0) {
    throw po::error("--roi '" + text + "': expected X,Y,WIDTH,HEIGHT in pixels");
  }
  return r;
}

/// README command (1): without --source, the shipped sample (data/sample: a take, or a dataset
/// whose first take with images is replayed), as fast as possible.
std::string DefaultSource() {
  namespace fs = std::filesystem;
  const fs::path sample = fs::path(POINTING_SOURCE_DIR) / "data" / "sample";
  if (fs::exists(sample / "frames.csv")) return "recording:" + sample.string() + "?realtime=0";
  if (fs::is_directory(sample)) {
    std::vector<fs::path> takes;
    for (const auto& subject : fs::directory_iterator(sample)) {
      if (!subject.is_directory()) continue;
      for (const auto& take : fs::directory_iterator(subject.path())) {
        if (fs::exists(take.path() / "frames.csv")) takes.push_back(take.path());
      }
    }
    std::sort(takes.begin(), takes.end());
    if (!takes.empty()) return "recording:" + takes.front().string() + "?realtime=0";
  }
  throw std::runtime_error("no --source given and no shipped sample take with images under " +
                           sample.string());
}

}  // namespace

namespace {

int Run(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("replay"));
  std::string uri, calibration_file, depth = "sgbm", roi_text;
  long long max_frames = 0;
  int num_disparities = 64, block_size = 5, threads = 1;
  bool json = false;
  double timeout_s = 2.0;
  po::options_description desc(
      "pointing-replay: run a source through capture (pairing, rectification, depth) and "
      "print statistics\nOptions");
  desc.add_options()("help,h", "show this help")(
      "source", po::value(&uri),
      "source URI (docs/capture.md); default: the shipped sample under data/sample")(
      "frames", po::value(&max_frames), "stop after N frames (0: all)")(
      "calibration", po::value(&calibration_file),
      "calibration.yml (default: the take's own, if any)")(
      "depth", po::value(&depth)->default_value("sgbm"), "none, bm or sgbm")(
      "roi", po::value(&roi_text), "depth only inside X,Y,WIDTH,HEIGHT (pixels)")(
      "num-disparities", po::value(&num_disparities)->default_value(64),
      "disparity search range, pixels (multiple of 16)")(
      "block-size", po::value(&block_size)->default_value(5), "matching window, pixels (odd)")(
      "threads", po::value(&threads)->default_value(1), "OpenCV threads (issue 8 budget: 1)")(
      "timeout", po::value(&timeout_s)->default_value(2.0),
      "seconds without a frame before giving up")("json", po::bool_switch(&json),
                                                  "print one JSON object on stdout");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, desc), vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  po::notify(vm);
  if (max_frames < 0)
    throw po::error("--frames must be >= 0 (0: all frames), not " + std::to_string(max_frames));
  if (uri.empty()) {
    uri = DefaultSource();
    spdlog::info("no --source: replaying the shipped sample {}", uri);
  }
  if (depth != "none" && depth != "bm" && depth != "sgbm") {
    throw po::error("--depth '" + depth + "': expected none, bm or sgbm");
  }
  if (threads < 1) throw po::error("--threads must be >= 1");
  cv::setNumThreads(threads);
  const cv::Rect roi = roi_text.empty() ? cv::Rect() : ParseRoi(roi_text);

  std::optional<StereoCalibration> calibration;
  if (!calibration_file.empty()) calibration = LoadCalibration(calibration_file);
  SourceOptions options;
  options.timeout_s = timeout_s;
  auto source = OpenSource(uri, options);
  if (!calibration) calibration = source->calibration();
  std::optional<Rectification> rectification;
  if (calibration) rectification = ComputeRectification(*calibration);
  DisparityOptions dopt;
  dopt.algorithm =
      depth == "bm" ? DisparityAlgorithm::kBlockMatching : DisparityAlgorithm::kSemiGlobal;
  dopt.num_disparities = num_disparities;
  dopt.block_size = block_size;
  std::optional<DisparityEstimator> estimator;
  if (depth != "none") estimator.emplace(dopt);
  if (depth != "none" && !rectification) {
    spdlog::warn("no calibration: stereo depth is skipped (give --calibration)");
  }
  spdlog::info("replaying {}", source->Describe());

  using Clock = std::chrono::steady_clock;
  StereoFrame frame;
  cv::Mat left_rect, right_rect, disparity, depth_m;
  long long frames = 0, depth_frames = 0;
  double rectify_ms = 0, depth_ms = 0, density_sum = 0;
  cv::Size size;
  std::string failure;
  const auto start = Clock::now();
  while (max_frames <= 0 || frames < max_frames) {
    const SourceStatus status = source->Next(&frame);
    if (status == SourceStatus::kEndOfStream) break;
    if (status != SourceStatus::kFrame) {
      failure = source->error();
      break;
    }
    ++frames;
    size = frame.left.size();
    if (frame.rgbd()) {
      DepthMmToMetres(frame.depth_mm, &depth_m);
      density_sum += FiniteDensity(depth_m, roi);
      ++depth_frames;
      continue;
    }
    if (!rectification) continue;
    if (frame.left.cols != calibration->image_width ||
        frame.left.rows != calibration->image_height) {
      failure = "the source delivers " + std::to_string(frame.left.cols) + "x" +
                std::to_string(frame.left.rows) + " images but the calibration is for " +
                std::to_string(calibration->image_width) + "x" +
                std::to_string(calibration->image_height);
      break;
    }
    const auto t0 = Clock::now();
    Rectify(*rectification, frame.left, frame.right, &left_rect, &right_rect);
    rectify_ms += 1e3 * std::chrono::duration<double>(Clock::now() - t0).count();
    if (estimator) {
      const DisparitySummary d = estimator->Compute(left_rect, right_rect, &disparity, roi);
      depth_ms += d.time_ms;
      density_sum += d.density;
      ++depth_frames;
    }
  }
  const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  const SourceStats& s = source->stats();
  const double density = depth_frames ? density_sum / depth_frames : std::nan("");
  if (json) {
    nlohmann::json j = {{"source", uri},
                        {"frames", frames},
                        {"wall_s", wall_s},
                        {"fps", wall_s > 0 ? frames / wall_s : 0.0},
                        {"width", size.width},
                        {"height", size.height},
                        {"rectified", rectification.has_value()},
                        {"depth", depth},
                        {"depth_frames", depth_frames},
                        {"error", failure}};
    AddSourceStats(s, &j);
    j["depth_density"] = depth_frames ? nlohmann::json(density) : nlohmann::json(nullptr);
    j["rectify_ms_mean"] = rectification && frames ? rectify_ms / frames : 0.0;
    j["depth_ms_mean"] = depth_frames ? depth_ms / depth_frames : 0.0;
    std::cout << j.dump() << "\n";
  } else {
    std::printf("source         %s\n", source->Describe().c_str());
    std::printf("frames         %lld (%dx%d)\n", frames, size.width, size.height);
    std::printf("pairs          %lld  unpaired left %lld right %lld  dropped %lld  timeouts %lld\n",
                static_cast<long long>(s.pairs), static_cast<long long>(s.unpaired_left),
                static_cast<long long>(s.unpaired_right), static_cast<long long>(s.dropped),
                static_cast<long long>(s.timeouts));
    std::printf("skew           mean %.3f ms  max %.3f ms\n", 1e3 * s.mean_skew_s(),
                1e3 * s.max_skew_s);
    std::printf("fps            source %.2f  replay %.2f (wall %.2f s)\n", s.source_fps(),
                wall_s > 0 ? frames / wall_s : 0.0, wall_s);
    if (depth_frames) {
      std::printf("depth          %s density %.4f  %.2f ms/frame  rectify %.2f ms/frame\n",
                  depth.c_str(), density, depth_ms / depth_frames,
                  rectification && frames ? rectify_ms / frames : 0.0);
    } else {
      std::printf("depth          none\n");
    }
  }
  if (!failure.empty()) {
    std::cerr << "pointing-replay: " << failure << "\n";
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return pointing::RunCli("pointing-replay", argc, argv, Run); }
