// Scores of the direction and task layers on labelled takes, per direction estimator, and of the
// events of one recognizer configuration per labelled gesture.
//
// Frame level (per estimator, on labelled point_to frames, with the provider's pointing hand and
// mapped hands; no fallback estimator):
//   target_selection_rate  fraction of target_selection frames whose ray resolves to the labelled
//                          target (a frame without a ray counts as a failure)
//   guidance_error_m       distance of the floor point from the labelled target point
//                          (robot_guidance frames whose ray meets the floor)
//   cursor_error_cm        distance of the cursor point from the labelled screen point
//                          (virtual_mouse frames whose ray meets the labelled screen)
//   direction_error_deg    angle between the ray and the line from its origin to the target point
// Gesture level (the recognizer's events, per labelled gesture = a run of move_to/point_to):
//   a target_selected naming the labelled target; a guidance within `guidance_ok_m` of the
//   labelled floor point; cursor events on the labelled screen. Events outside the gestures of
//   their task are counted too (spurious selections and guidance).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dataset/types.h"
#include "pipeline/recognizer.h"

namespace pointing::pipeline {

/// Mean, median and count of a sample; mean/median are nullopt without samples.
struct Sample {
  std::vector<double> values;
  std::optional<double> Mean() const;
  std::optional<double> Median() const;
};

struct EstimatorScores {
  std::int64_t target_frames = 0;
  std::int64_t target_correct = 0;
  std::int64_t guidance_frames = 0;  ///< labelled robot_guidance point_to frames
  Sample guidance_error_m;           ///< frames whose ray met the floor
  std::int64_t cursor_frames = 0;    ///< labelled virtual_mouse point_to frames
  Sample cursor_error_cm;            ///< frames whose ray met the labelled screen
  std::int64_t frames_without_ray = 0;
  std::map<std::string, Sample> direction_error_deg;  ///< by scale: large, small, all
  std::optional<double> TargetSelectionRate() const;
};

struct GestureScores {
  std::int64_t selection_gestures = 0;
  std::int64_t selection_correct = 0;  ///< a target_selected with the labelled target
  std::int64_t selection_wrong = 0;    ///< a target_selected with another target
  std::int64_t guidance_gestures = 0;
  std::int64_t guidance_ok = 0;  ///< a guidance floor point within guidance_ok_m
  Sample guidance_error_m;
  std::int64_t cursor_gestures = 0;
  std::int64_t cursor_ok = 0;            ///< at least one cursor event on the labelled screen
  std::int64_t spurious_selections = 0;  ///< target_selected outside target-selection gestures
  /// target_selected events outside every labelled gesture (not in spurious_selections, which
  /// counts labelled gestures of another task).
  std::int64_t selections_outside_gestures = 0;
  /// guidance events outside robot-guidance gestures (in a gesture of another task or in none):
  /// each one would send the robot somewhere nobody pointed.
  std::int64_t spurious_guidance = 0;
};

struct EvaluationOptions {
  RecognizerOptions recognizer;  ///< the configuration whose events are scored
  double guidance_ok_m = 0.5;    ///< issue 6 acceptance: guidance within 0.5 m
  /// An event belongs to a labelled gesture when it falls within the gesture's frames or this
  /// long after its last frame, seconds.
  double gesture_slack_s = 0.5;
};

struct EvaluationReport {
  std::int64_t takes = 0;
  std::int64_t frames = 0;
  std::string provider;
  std::map<std::string, EstimatorScores> estimators;  ///< every estimator name
  GestureScores gestures;
  nlohmann::json ToJson() const;
};

/// A fresh provider for one take in its scene (the cascade needs the scene's floor).
using ProviderFactory =
    std::function<std::unique_ptr<PhaseProvider>(const dataset::Take&, const dataset::Scene&)>;

/// Adds one labelled take to `report` (takes without labels are skipped and return false).
bool EvaluateTake(const dataset::Take& take, const dataset::Scene& scene,
                  const ProviderFactory& make_provider, const EvaluationOptions& options,
                  EvaluationReport& report);

}  // namespace pointing::pipeline
