#include "capture/take_writer.h"

#include <array>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>

#include "common/check.h"
#include "dataset/io.h"

namespace pointing::capture {

namespace fs = std::filesystem;

TakeWriter::TakeWriter(fs::path dir, TakeWriterOptions options)
    : dir_(std::move(dir)), options_(options) {
  POINTING_CHECK(options.png_compression >= 0 && options.png_compression <= 9,
                 "png_compression must be in 0..9");
  if (fs::exists(dir_ / "frames.csv")) {
    throw FileError((dir_ / "frames.csv").string(), "",
                    "the take already exists; choose another --out folder");
  }
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw FileError(dir_.string(), "", "cannot create the take folder: " + ec.message());
  png_params_ = {cv::IMWRITE_PNG_COMPRESSION, options.png_compression};
}

bool TakeWriter::Write(const StereoFrame& frame) {
  const bool rgbd = frame.rgbd();
  if (!times_.empty() && (rgbd != rgbd_ || !(frame.time_s() > times_.back() + start_time_s_))) {
    ++rejected_;
    return false;
  }
  const int index = frames_written();
  if (index == 0) {
    rgbd_ = rgbd;
    start_time_s_ = options_.relative_time ? frame.time_s() : 0.0;
    for (const char* sub : rgbd ? std::array{"color", "depth"} : std::array{"left", "right"}) {
      std::error_code ec;
      fs::create_directories(dir_ / sub, ec);
      if (ec) throw FileError((dir_ / sub).string(), "", "cannot create: " + ec.message());
    }
  }
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.png", index);
  const std::string first = std::string(rgbd ? "color/" : "left/") + name;
  const std::string second = std::string(rgbd ? "depth/" : "right/") + name;
  const cv::Mat& other = rgbd ? frame.depth_mm : frame.right;
  if (!cv::imwrite((dir_ / first).string(), frame.left, png_params_)) {
    throw FileError((dir_ / first).string(), "", "cannot write image");
  }
  if (!cv::imwrite((dir_ / second).string(), other, png_params_)) {
    throw FileError((dir_ / second).string(), "", "cannot write image");
  }
  times_.push_back(frame.time_s() - start_time_s_);
  first_.push_back(first);
  second_.push_back(second);
  return true;
}

void TakeWriter::Finish(const std::optional<StereoCalibration>& calibration,
                        const std::map<std::string, std::string>& notes) {
  dataset::FrameIndex index;
  index.rgbd = rgbd_;
  std::vector<dataset::TrackRow> tracks;
  for (std::size_t i = 0; i < times_.size(); ++i) {
    index.rows.push_back({static_cast<std::int64_t>(i), times_[i], first_[i], second_[i]});
    dataset::TrackRow row;
    row.frame = static_cast<std::int64_t>(i);
    row.time_s = times_[i];
    tracks.push_back(row);  // every part "not observed" until a tracker fills them in
  }
  if (calibration) SaveCalibration(dir_ / "calibration.yml", *calibration);
  dataset::TakeMeta meta;
  if (times_.size() >= 2 && times_.back() > times_.front()) {
    meta.fps = static_cast<double>(times_.size() - 1) / (times_.back() - times_.front());
  }
  meta.extra = notes;
  if (options_.relative_time) {
    char start[64];
    std::snprintf(start, sizeof(start), "%.6f", start_time_s_);
    meta.extra["start_time_s"] = start;
  }
  dataset::WriteMeta(dir_ / "meta.yml", meta);
  dataset::WriteTracks(dir_ / "tracks.csv", tracks);
  dataset::WriteFrames(dir_ / "frames.csv", index);  // last: its presence marks a complete take
}

}  // namespace pointing::capture
