// What a perfect estimator could reach on a simulated corpus: the target-selection rate and the
// direction error of the rays the simulated people themselves aim along (their own biases
// included), beside lines through the true head, shoulder and hand. Every estimator of
// src/direction sees at best these people; no estimator can be scored above their own aim.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "direction/task.h"
#include "sim/simulator.h"

namespace pointing::sim {

struct CeilingOptions {
  /// The task resolution the evaluation uses (pointing-eval's default: TaskOptions{}, 5 deg).
  direction::TaskOptions task;
};

/// One line, one group of labelled point_to frames.
struct LineCeiling {
  /// point_to frames of target-selection gestures (the denominator of `tsr`, as in pointing-eval).
  std::int64_t target_frames = 0;
  /// Fraction of them whose ray resolves to the labelled target (eq. 12 as pointing-eval scores
  /// it); -1 when target_frames is 0.
  double tsr = -1.0;
  /// point_to frames with a labelled target point (every task).
  std::int64_t direction_frames = 0;
  /// Mean angle between the ray and the line from its origin to the target point, degrees
  /// (pointing-eval's direction_error_deg); -1 when direction_frames is 0.
  double direction_error_deg = -1.0;
};

/// Lines, each a ray through two true body points of the simulated pose:
/// - `aim`: the ray the person aims along, bias and postural drift included: the aiming eye
///   (BodyPose::aim_eye) -> fingertip for large gestures, wrist -> fingertip for small ones
///   (sim/script.cpp: the fingertip on the biased eye-target line; the forearm and hand along
///   the biased elbow-target line);
/// - `eye_fingertip` (the eyes as the head is turned) and `forearm` (wrist -> fingertip): those
///   two lines for every gesture;
/// - `head_hand` (the format's head, the face centre), `shoulder_hand` and `elbow_hand`: the
///   true joint -> hand centroid, i.e. those estimators on tracks_gt.csv;
/// - `hmm_best_state`: eq. 3's best case, face -> the mapped hand mu_j (true shoulder, true arm
///   length, the paper's sphere) of the one grid state whose ray comes nearest the labelled
///   target point: the floor of the 20 deg grid seen from the head.
struct CeilingResult {
  double tolerance_deg = 0;
  /// [session][scale][line]; session "all" and scale "all" pool the others.
  std::map<std::string, std::map<std::string, std::map<std::string, LineCeiling>>> groups;
  std::string ToJson() const;
};

/// Samples every take of the simulator's corpus as Simulator::Simulate does (same frames,
/// labels and scenes) and scores the lines above on its labelled point_to frames.
CeilingResult AimCeiling(const Simulator& simulator, const CeilingOptions& options = {});

}  // namespace pointing::sim
