// pointing-record --source URI --out TAKE_DIR [--frames N | --seconds S] [--calibration FILE]
// Writes what a source delivers as a take; a progress line on stderr.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <boost/program_options.hpp>
#include <nlohmann/json.hpp>

#include "capture/stereo_source.h"
#include "capture/take_writer.h"
#include "capture/tools/source_stats_json.h"
#include "common/cli.h"

namespace po = boost::program_options;
using namespace pointing::capture;

namespace {

int Run(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("record"));
  std::string uri, out, calibration_file;
  long long max_frames = 0;
  double max_seconds = 0, timeout_s = 2.0, max_skew_s = 0.010;
  bool json = false;
  po::options_description desc("pointing-record: record a stereo source as a take\nOptions");
  desc.add_options()("help,h", "show this help")("source", po::value(&uri)->required(),
                                                 "source URI (docs/capture.md)")(
      "out", po::value(&out)->required(), "take folder to create")(
      "frames", po::value(&max_frames), "stop after N frames")("seconds", po::value(&max_seconds),
                                                               "stop after S seconds of wall time")(
      "calibration", po::value(&calibration_file), "calibration.yml to store with the take")(
      "timeout", po::value(&timeout_s)->default_value(2.0),
      "seconds without a frame before giving up")(
      "max-skew", po::value(&max_skew_s)->default_value(0.010),
      "largest left/right time difference of a pair, seconds")(
      "json", po::bool_switch(&json), "print the statistics as one JSON object on stdout");
  po::variables_map vm;
  po::store(po::parse_command_line(argc, argv, desc), vm);
  if (vm.count("help")) {
    std::cout << desc << "\n";
    return 0;
  }
  po::notify(vm);
  if (vm.count("frames") && vm.count("seconds")) {
    throw po::error("give --frames or --seconds, not both");
  }
  if (vm.count("frames") && max_frames <= 0) throw po::error("--frames must be positive");
  if (vm.count("seconds") && !(max_seconds > 0)) throw po::error("--seconds must be positive");

  std::optional<StereoCalibration> calibration;
  if (!calibration_file.empty()) calibration = LoadCalibration(calibration_file);
  SourceOptions options;
  options.timeout_s = timeout_s;
  options.max_skew_s = max_skew_s;
  auto source = OpenSource(uri, options);
  if (!calibration) calibration = source->calibration();
  spdlog::info("recording {} into {}", source->Describe(), out);
  TakeWriter writer(out);

  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto last_progress = start;
  StereoFrame frame;
  std::string failure;
  while (true) {
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    if (max_frames > 0 && writer.frames_written() >= max_frames) break;
    if (max_seconds > 0 && elapsed >= max_seconds) break;
    const SourceStatus status = source->Next(&frame);
    if (status == SourceStatus::kEndOfStream) break;
    if (status == SourceStatus::kTimeout || status == SourceStatus::kError) {
      failure = source->error();
      break;
    }
    if (!writer.Write(frame)) {
      spdlog::warn("frame {} skipped: its time does not increase", frame.sequence);
    }
    if (Clock::now() - last_progress > std::chrono::milliseconds(500)) {
      last_progress = Clock::now();
      std::fprintf(stderr, "\rrecorded %d frames, %.1f s, %s", writer.frames_written(), elapsed,
                   source->stats().BriefReport().c_str());
      std::fflush(stderr);
    }
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  std::fprintf(stderr, "\rrecorded %d frames, %.1f s, %s\n", writer.frames_written(), elapsed,
               source->stats().BriefReport().c_str());
  writer.Finish(calibration, {{"source", uri}, {"recorded_by", "pointing-record"}});
  const SourceStats& s = source->stats();
  if (json) {
    nlohmann::json j = {{"out", out},
                        {"frames", writer.frames_written()},
                        {"frames_rejected", writer.frames_rejected()},
                        {"wall_s", elapsed},
                        {"error", failure}};
    AddSourceStats(s, &j);
    std::cout << j.dump() << "\n";
  }
  if (!failure.empty()) {
    std::cerr << "pointing-record: " << failure << " (kept the " << writer.frames_written()
              << " frames recorded before)\n";
    return 2;
  }
  if (writer.frames_written() == 0) {
    std::cerr << "pointing-record: the source delivered no frame\n";
    return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return pointing::RunCli("pointing-record", argc, argv, Run); }
