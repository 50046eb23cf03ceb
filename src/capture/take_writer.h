// Writes what a StereoSource delivers as a take (docs/dataset-format.md): images, frames.csv,
// a tracks.csv with every part "not observed" (so the take is valid before any tracker ran),
// meta.yml and, when known, calibration.yml.
#pragma once

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "capture/calibration.h"
#include "capture/stereo_source.h"

namespace pointing::capture {

struct TakeWriterOptions {
  /// PNG zlib level 0..9: 1 keeps up with 30 frames/s of 640x480 pairs on one core; PNG is
  /// lossless, so a replay is pixel-exact.
  int png_compression = 1;
  /// Times in frames.csv are relative to the first frame (its absolute source time goes to
  /// meta.yml as start_time_s).
  bool relative_time = true;
};

class TakeWriter {
 public:
  /// Creates `dir` (and left/ right/ or color/ depth/ on the first frame).
  /// @throws pointing::FileError if `dir` already holds a frames.csv or cannot be created.
  explicit TakeWriter(std::filesystem::path dir, TakeWriterOptions options = {});

  /// Writes one frame's images. Returns false (and writes nothing) when its time does not
  /// increase or its kind (stereo / RGB-D) differs from the first frame's.
  /// @throws pointing::FileError if an image cannot be written.
  bool Write(const StereoFrame& frame);

  /// Writes frames.csv, tracks.csv, meta.yml (notes as free keys) and calibration.yml (if
  /// given). Until Finish the take has no index and no reader accepts it.
  void Finish(const std::optional<StereoCalibration>& calibration,
              const std::map<std::string, std::string>& notes = {});

  int frames_written() const { return static_cast<int>(times_.size()); }
  int frames_rejected() const { return rejected_; }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
  TakeWriterOptions options_;
  std::vector<double> times_;
  std::vector<std::string> first_, second_;
  bool rgbd_ = false;
  double start_time_s_ = 0.0;
  int rejected_ = 0;
  std::vector<int> png_params_;
};

}  // namespace pointing::capture
