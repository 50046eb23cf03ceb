// pointing-calibrate --pairs DIR --board 9x6 --square 0.025 --out calibration.yml [--json]
// Chessboard stereo calibration; report on stdout (text, or one JSON object with --json).
#include <cstdio>
#include <iostream>
#include <string>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include "capture/stereo_calibrate.h"
#include "common/atomic_file.h"
#include "common/cli.h"

namespace po = boost::program_options;
using namespace pointing::capture;

namespace {

cv::Size ParseBoard(const std::string& text) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &rest) != 3 || (x != 'x' && x != 'X') ||
      w < 2 || h < 2) {
    throw po::error("--board '" + text + "': expected COLSxROWS of inner corners, e.g. 9x6");
  }
  return {w, h};
}

}  // namespace

namespace {

int Run(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("calibrate"));
  std::string pairs_dir, board_text = "9x6", out;
  double square_m = 0.025;
  bool json = false, fix_intrinsics = false;
  po::options_description desc(
      "pointing-calibrate: stereo calibration from chessboard pairs\nOptions");
  desc.add_options()("help,h", "show this help")(
      "pairs", po::value(&pairs_dir)->required(),
      "folder of left*.{jpg,png} / right*.{jpg,png} pairs, or an OpenCV image-list XML")(
      "board", po::value(&board_text)->default_value("9x6"), "inner corners COLSxROWS")(
      "square", po::value(&square_m)->default_value(0.025), "square side, metres")(
      "out", po::value(&out)->required(), "calibration.yml to write")(
      "json", po::bool_switch(&json), "print one JSON object on stdout")(
      "fix-intrinsics", po::bool_switch(&fix_intrinsics),
      "keep each camera's own intrinsics in the stereo step");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, desc), vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  po::notify(vm);
  if (!(square_m > 0)) throw po::error("--square must be positive (metres)");
  // calibration.yml is written after the calibration: a path that cannot take it fails now.
  pointing::CheckWritable(out);

  StereoCalibrateOptions options;
  options.board.inner_corners = ParseBoard(board_text);
  options.board.square_m = square_m;
  options.refine_intrinsics = !fix_intrinsics;
  const auto pairs = FindImagePairs(pairs_dir);
  spdlog::info("{} pairs in {}", pairs.size(), pairs_dir);
  const StereoCalibrateSummary s = CalibrateStereo(pairs, options);
  SaveCalibration(out, s.calibration);
  spdlog::info("wrote {}: {}", out, s.BriefReport());

  const cv::Vec3d& T = s.calibration.T;
  if (json) {
    nlohmann::json j;
    j["rms_px"] = s.rms_px;
    j["rms_left_px"] = s.rms_left_px;
    j["rms_right_px"] = s.rms_right_px;
    j["baseline_m"] = s.baseline_m;
    j["T_m"] = {T[0], T[1], T[2]};
    j["pairs_used"] = s.pairs_used;
    j["pairs_total"] = s.pairs_total;
    j["rectified_row_error_mean_px"] = s.rectified_row_error_mean_px;
    j["rectified_row_error_max_px"] = s.rectified_row_error_max_px;
    j["image_width"] = s.calibration.image_width;
    j["image_height"] = s.calibration.image_height;
    j["out"] = out;
    auto& views = j["views"] = nlohmann::json::array();
    for (const auto& v : s.views) {
      views.push_back({{"name", v.name},
                       {"used", v.used},
                       {"error_left_px", v.error_left_px},
                       {"error_right_px", v.error_right_px}});
    }
    std::cout << j.dump() << "\n";
  } else {
    std::printf("rms_px %.4f\n", s.rms_px);
    std::printf("pairs_used %d of %d\n", s.pairs_used, s.pairs_total);
    std::printf("baseline_m %.6f  T = [%.6f, %.6f, %.6f] m\n", s.baseline_m, T[0], T[1], T[2]);
    std::printf("rectified |y_left - y_right| mean %.4f px, max %.4f px\n",
                s.rectified_row_error_mean_px, s.rectified_row_error_max_px);
    std::printf("per-view RMS (left, right) px:\n");
    for (const auto& v : s.views) {
      if (v.used) {
        std::printf("  %-8s %.4f %.4f\n", v.name.c_str(), v.error_left_px, v.error_right_px);
      } else {
        std::printf("  %-8s board not found\n", v.name.c_str());
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return pointing::RunCli("pointing-calibrate", argc, argv, Run); }
