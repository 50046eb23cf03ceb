// pointing-track: runs the BodyTracker over a stereo source and writes what it produces as a
// take's tracks.csv (with the estimated shoulders), so that the HMMs can be trained and scored on
// real tracker output. With --truth it also prints the 3D errors against a truth tracks.csv as
// JSON on stdout.
//
//   pointing-track --source recording:TAKE_DIR --out OUT_TAKE [--truth TAKE_DIR/tracks_gt.csv]
//                  [--config FILE (its `tracker:` section, as pointing-robot's)]
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <algorithm>
#include <boost/program_options.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "capture/calibration.h"
#include "capture/stereo_source.h"
#include "common/atomic_file.h"
#include "common/check.h"
#include "common/stats.h"
#include "dataset/io.h"
#include "track/body_tracker.h"
#include "track/config.h"

namespace po = boost::program_options;
using pointing::dataset::TrackRow;

namespace {

struct Errors {
  std::vector<double> values;
  int truth_frames = 0;  ///< frames where the truth has the part
  int observed = 0;      ///< ... and the tracker observed it
};

// Nearest-rank quantile (common/stats.h); NaN for no samples.
double Quantile(const std::vector<double>& v, double q) {
  return pointing::Quantile(v, q).value_or(std::nan(""));
}

nlohmann::json Report(const Errors& e) {
  nlohmann::json j;
  j["truth_frames"] = e.truth_frames;
  j["observed_frames"] = e.observed;
  j["median_m"] =
      e.values.empty() ? nlohmann::json(nullptr) : nlohmann::json(Quantile(e.values, 0.5));
  j["p90_m"] = e.values.empty() ? nlohmann::json(nullptr) : nlohmann::json(Quantile(e.values, 0.9));
  return j;
}

int Run(int argc, char** argv) {
  std::string source_uri, out_dir, calibration_path, truth_path, cascade, masks_dir, config_path;
  std::int64_t max_frames = 0;
  bool verbose = false;
  po::options_description desc("pointing-track options");
  desc.add_options()("help,h", "show this help")(
      "source", po::value(&source_uri)->required(),
      "stereo source URI (recording:TAKE_DIR, video:..., v4l2:..., aravis:..., rgbd:TAKE_DIR)")(
      "out", po::value(&out_dir)->required(), "take folder to write tracks.csv into")(
      "calibration", po::value(&calibration_path),
      "calibration.yml (default: the one the source comes with)")(
      "truth", po::value(&truth_path), "truth tracks.csv: print 3D errors as JSON on stdout")(
      "masks", po::value(&masks_dir),
      "folder of the simulator's skin masks (NNNNNN.png: 1 face, 2/3 hands, 4 neck, 5 body): "
      "score the skin model per pixel inside the person")("frames", po::value(&max_frames),
                                                          "stop after this many frames (0 = all)")(
      "config", po::value(&config_path),
      "YAML whose `tracker:` section sets the tracker's options, as pointing-robot --config "
      "(pointing-robot --print-config lists them)")(
      "seed", po::value<std::uint64_t>(),
      "seed of the particle filters (overrides the config's tracker.seed; default 1)")(
      "cascade", po::value(&cascade), "Haar cascade file (default: Debian's opencv-data)")(
      "verbose,v", po::bool_switch(&verbose), "debug logging on stderr");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, desc), vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  po::notify(vm);
  spdlog::set_default_logger(spdlog::stderr_color_mt("pointing-track"));
  spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::info);
  if (max_frames < 0)
    throw po::error("--frames must be >= 0 (0: all frames), not " + std::to_string(max_frames));
  // tracks.csv is written after the last frame: a folder that cannot take it fails now.
  pointing::CreateOutputFolder(out_dir, "output");
  pointing::CheckWritable(std::filesystem::path(out_dir) / "tracks.csv");
  // A bad config fails before the source is opened.
  pointing::track::BodyTrackerOptions options;
  if (!config_path.empty()) options = pointing::track::LoadBodyTrackerOptions(config_path);
  if (vm.count("seed")) options.seed = vm["seed"].as<std::uint64_t>();

  pointing::capture::SourceOptions source_options;
  source_options.realtime = false;  // offline dump: as fast as possible (?realtime=1 overrides)
  auto source = pointing::capture::OpenSource(source_uri, source_options);
  std::optional<pointing::capture::StereoCalibration> calibration;
  if (!calibration_path.empty()) {
    calibration = pointing::capture::LoadCalibration(calibration_path);
  } else {
    calibration = source->calibration();
  }
  if (!calibration) {
    throw std::invalid_argument("source " + source_uri +
                                " has no calibration.yml: give --calibration FILE");
  }
  const pointing::capture::Rectification rectification =
      pointing::capture::ComputeRectification(*calibration);
  pointing::detect::StereoCamera camera;
  camera.focal_px = rectification.focal_px;
  camera.cx = rectification.principal_point.x;
  camera.cy = rectification.principal_point.y;
  camera.baseline_m = rectification.baseline_m;
  camera.width = calibration->image_width;
  camera.height = calibration->image_height;
  if (!cascade.empty()) options.face.cascade_path = cascade;
  pointing::track::BodyTracker tracker(camera, options);
  spdlog::info("{}: f={:.1f}px baseline={:.3f}m {}x{}", source->Describe(), camera.focal_px,
               camera.baseline_m, camera.width, camera.height);

  std::vector<TrackRow> rows;
  pointing::capture::StereoFrame frame;
  cv::Mat left, right, left_bgr;
  std::vector<double> tracking_ms, detection_ms;
  // Skin classification against the masks: face+hand pixels found, body pixels taken for skin.
  std::int64_t skin_total = 0, skin_found = 0, face_total = 0, face_found = 0, body_total = 0,
               body_false = 0;
  cv::Mat scores;
  while (max_frames <= 0 || static_cast<std::int64_t>(rows.size()) < max_frames) {
    const auto status = source->Next(&frame);
    if (status == pointing::capture::SourceStatus::kEndOfStream) break;
    if (status == pointing::capture::SourceStatus::kTimeout) {
      spdlog::warn("source timeout: {}", source->error());
      continue;
    }
    if (status == pointing::capture::SourceStatus::kError) {
      throw std::runtime_error("source error: " + source->error());
    }
    if (!rectification.identity && !frame.rgbd()) {
      pointing::capture::Rectify(rectification, frame.left, frame.right, &left, &right);
    } else {
      left = frame.left;
      right = frame.right;
    }
    if (left.channels() == 1) {
      throw std::invalid_argument("pointing-track needs colour images (skin model); source " +
                                  source_uri + " delivers grey");
    }
    pointing::track::FrameInput input;
    input.frame = frame.sequence;
    input.time_s = frame.time_s();
    input.left = left;
    input.right = right;
    input.depth_mm = frame.depth_mm;
    const auto t0 = std::chrono::steady_clock::now();
    const pointing::track::BodyState state = tracker.Process(input);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    (state.detection_ran || state.hand_detection_ran ? detection_ms : tracking_ms).push_back(ms);
    if (!masks_dir.empty() && tracker.skin_model()) {
      char name[32];
      std::snprintf(name, sizeof(name), "%06lld", static_cast<long long>(frame.sequence));
      const auto mask_path = std::filesystem::path(masks_dir) / (std::string(name) + ".png");
      const cv::Mat mask = cv::imread(mask_path.string(), cv::IMREAD_UNCHANGED);
      if (mask.empty() || mask.size() != left.size() || mask.type() != CV_8UC1) {
        throw pointing::FileError(mask_path.string(), "",
                                  "expected an 8-bit mask of the image size");
      }
      const cv::Rect person = cv::boundingRect(mask > 0);
      const auto& skin = *tracker.skin_model();
      skin.Classify(left, person, &scores);
      for (int r = 0; r < person.height; ++r) {
        const auto* m = mask.ptr<std::uint8_t>(person.y + r) + person.x;
        const auto* s = scores.ptr<std::uint8_t>(r);
        for (int c = 0; c < person.width; ++c) {
          const bool is_skin = s[c] >= skin.threshold();
          if (m[c] >= 1 && m[c] <= 3) {
            ++skin_total;
            skin_found += is_skin;
            if (m[c] == 1) face_total += 1, face_found += is_skin;
          } else if (m[c] == 5) {
            ++body_total;
            body_false += is_skin;
          }
        }
      }
    }
    TrackRow row = pointing::track::ToTrackRow(state);
    if (!rows.empty() && row.time_s <= rows.back().time_s) {
      row.time_s = std::nextafter(rows.back().time_s, 1e300);  // tracks.csv needs rising times
    }
    rows.push_back(row);
  }
  pointing::dataset::TrackWriteOptions write_options;
  write_options.shoulders = true;
  write_options.elbows = true;
  pointing::dataset::WriteTracks(std::filesystem::path(out_dir) / "tracks.csv", rows,
                                 write_options);
  spdlog::info("{} frames -> {}/tracks.csv; {}", rows.size(), out_dir,
               tracker.summary().BriefReport());
  spdlog::info("ms/frame: tracking median {:.2f} (n={}), with detection median {:.2f} (n={})",
               Quantile(tracking_ms, 0.5), tracking_ms.size(), Quantile(detection_ms, 0.5),
               detection_ms.size());

  if (!truth_path.empty() || !masks_dir.empty()) {
    nlohmann::json report;
    if (!truth_path.empty()) {
      const std::vector<TrackRow> truth = pointing::dataset::ReadTracks(truth_path);
      std::map<std::int64_t, const TrackRow*> by_frame;
      for (const auto& t : truth) by_frame[t.frame] = &t;
      std::map<std::string, Errors> errors;
      for (const auto& row : rows) {
        const auto it = by_frame.find(row.frame);
        if (it == by_frame.end()) continue;
        const TrackRow& t = *it->second;
        const std::pair<const char*, std::pair<const pointing::dataset::OptionalPoint*,
                                               const pointing::dataset::OptionalPoint*>>
            parts[] = {{"head", {&row.head, &t.head}},
                       {"left_hand", {&row.left_hand, &t.left_hand}},
                       {"right_hand", {&row.right_hand, &t.right_hand}},
                       {"left_shoulder", {&row.left_shoulder, &t.left_shoulder}},
                       {"right_shoulder", {&row.right_shoulder, &t.right_shoulder}}};
        for (const auto& [name, pair] : parts) {
          if (!*pair.second) continue;
          Errors& e = errors[name];
          ++e.truth_frames;
          if (!*pair.first) continue;
          ++e.observed;
          e.values.push_back((**pair.first - **pair.second).norm());
        }
      }
      for (const auto& [name, e] : errors) report[name] = Report(e);
    }
    report["frames"] = rows.size();
    report["tracking_ms_median"] = Quantile(tracking_ms, 0.5);
    report["detection_ms_median"] = Quantile(detection_ms, 0.5);
    report["detections"] = tracker.summary().full_detections;
    report["hand_detections"] = tracker.summary().hand_detections;
    if (!masks_dir.empty()) {
      auto ratio = [](std::int64_t a, std::int64_t b) { return b > 0 ? double(a) / b : 0.0; };
      report["skin_true_positive"] = ratio(skin_found, skin_total);
      report["skin_face_true_positive"] = ratio(face_found, face_total);
      report["skin_hands_true_positive"] = ratio(skin_found - face_found, skin_total - face_total);
      report["skin_false_positive"] = ratio(body_false, body_total);
      // Pixel counts, so that rates can be pooled over takes.
      report["skin_pixels"] = {{"face_found", face_found}, {"face_total", face_total},
                               {"found", skin_found},      {"total", skin_total},
                               {"body_false", body_false}, {"body_total", body_total}};
    }
    std::cout << report.dump() << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "pointing-track: " << e.what() << "\n";
    return 2;
  }
}
