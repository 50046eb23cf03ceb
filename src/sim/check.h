// The simulator's own check of its difficulty: how far the plain head-hand and shoulder-hand
// lines are from the labelled target over Point_To frames, per gesture scale. It is what the
// tracking noise is calibrated against (paper, Sec. 6.2: head-hand 14.6 / 37.2 deg and
// shoulder-hand 24.6 / 48.3 deg for large / small gestures).
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "dataset/types.h"

namespace pointing::sim {

struct CheckOptions {
  bool use_truth = false;  ///< read tracks_gt.csv instead of tracks.csv (geometry alone)
  /// Without shoulder columns the shoulder is placed from the head as a face tracker would
  /// (paper: "the shoulder is located using the face"): this far below the face ...
  double shoulder_below_face_m = 0.24;
  double shoulder_beside_face_m = 0.19;  ///< ... to the side of the pointing hand ...
  double shoulder_behind_face_m = 0.08;  ///< ... and this far behind it (away from the camera)
};

struct LineErrors {
  std::int64_t gestures = 0;  ///< gestures with at least one usable Point_To frame
  std::int64_t frames = 0;    ///< usable Point_To frames
  double head_hand_deg = 0;   ///< mean over gestures of the mean angle over their frames
  double shoulder_hand_deg = 0;
  /// The paper's Eq. (10): |horizontal error| + |vertical error| (camera frame), head-hand.
  double head_hand_hv_deg = 0;
  double shoulder_hand_hv_deg = 0;
};

struct CheckResult {
  std::map<std::string, LineErrors> per_scale;  ///< "large", "small"
  /// per session (meta.yml `session`: markers_large, markers_small, markers_test, cascade),
  /// then per scale.
  std::map<std::string, std::map<std::string, LineErrors>> per_session;
  std::string ToJson() const;
};

/// Scores every labelled take of a dataset. Frames where the head or the pointing hand is not
/// observed are skipped. @throws pointing::FileError if tracks_gt.csv is wanted but missing.
CheckResult CheckPointing(const dataset::Dataset& dataset, const CheckOptions& options = {});

}  // namespace pointing::sim
