// A per-frame trace of the recognizer as CSV (one row per frame): what the phase provider said,
// which ray was built and how the task was resolved. For diagnosis and figures; the events stay
// the product.
//
// Columns (camera frame, metres; empty cell = not known on that frame):
//   frame, time_s, phase, ll_non_gesture, ll_move_to, ll_point_to, pointing_hand, estimator,
//   origin_x/y/z, direction_x/y/z, task, target, angle_deg, confidence, floor_x/y/z,
//   screen, u, v, events
// `phase` is the one the events follow (the provider's after RecognizerOptions::
// min_point_to_arm_deg); the log-likelihoods are the provider's.
#pragma once

#include <filesystem>
#include <fstream>

#include "pipeline/recognizer.h"

namespace pointing::pipeline {

class TraceWriter {
 public:
  /// Creates or truncates `path` and writes the header.
  /// @throws pointing::FileError if it cannot be opened.
  explicit TraceWriter(const std::filesystem::path& path);
  void Write(const RecognizedFrame& frame);

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

}  // namespace pointing::pipeline
