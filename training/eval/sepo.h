// SEPO's accuracy study (seed 000, section III.C-D) on labelled SEPO takes (pointing-sepo-sim,
// src/sim/sepo_scenes.h): per scenario (wall, table, floor) and direction estimator, the
// accuracy (mean distance of the hit point from the target), the precision (mean spread of the
// hit points around their mean, per subject and target) and the hit rate on household objects
// per size class. docs/sepo.md documents the keys.
//
// Per take SEPO's selection state machine (src/sepo) runs on the take's tracked body with the
// labelled phase and the dominant hand (SEPO's subjects point with it): at each confirmation the
// estimator's ray is swept through the point cloud the camera sees of the take's scene
// (direction::FindHitPoint), and the first confirmation of a gesture is its selection.
// head_hand (LHH) and elbow_hand (LEH) are computed here with the dominant hand; `default` is
// the runner's ray (eval/metrics.h records: its hand and mapped hand come from the cascade). Points
// are in the camera frame, metres; the report gives centimetres.
#pragma once

#include <array>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dataset/types.h"
#include "direction/hit_point.h"
#include "eval/evaluate.h"
#include "sepo/selection.h"

namespace pointing::eval {

struct SepoEvalOptions {
  /// The camera whose pixels sample the scene into the hit point's cloud: the simulator's
  /// 640x480 model (f = 800 px, same field of view as 320x240 at 400 px).
  int cloud_width_px = 640;
  int cloud_height_px = 480;
  double cloud_focal_px = 800.0;
  direction::HitPointOptions hit;
  sepo::SelectionOptions selection;
  /// A hit counts on an object when it lies within this of the object's box, metres (the cloud
  /// samples its surface).
  double object_tolerance_m = 0.01;

  bool IsValid(std::string* why = nullptr) const;
};

/// SEPO's figures for one scenario and estimator; nullopt where there is no sample.
struct SepoFigures {
  int gestures = 0;  ///< labelled gestures
  /// Gestures the state machine selected (confirmed while in the labelled Point_To).
  int selections = 0;
  /// Gestures it selects when the cascade's phase and hand drive it instead (pointing-robot's
  /// case); the figures use the labelled phase, as SEPO's study measures pointing, not spotting.
  int cascade_selections = 0;
  int grid_hits = 0;                   ///< grid-target selections whose ray met the cloud
  std::optional<double> accuracy_cm;   ///< mean |hit - target| over grid targets
  std::optional<double> precision_cm;  ///< mean |hit - mean hit| per (subject, target), averaged
  std::optional<double> hit_rate;      ///< object gestures whose hit is on the object (0..1)
  std::map<std::string, std::optional<double>> hit_rate_by_size;  ///< big, medium, small
  int object_gestures = 0;
};

/// scenario ("wall", "table", "floor", "overall") -> estimator ("head_hand", "elbow_hand",
/// "default") -> figures. Empty when the dataset has no SEPO take.
using SepoReport = std::map<std::string, std::map<std::string, SepoFigures>>;

/// SEPO's figures for the SEPO takes (meta.yml sepo_scenario) of an evaluation run.
SepoReport EvaluateSepo(const dataset::Dataset& dataset, const EvalSummary& summary,
                        const EvalOptions& options, const SepoEvalOptions& sepo = {});

/// report.json's `sepo` object; null when the report is empty.
nlohmann::json SepoToJson(const SepoReport& report);

/// Adds `sepo` (when not null) to DIR/report.json, rewritten atomically, and returns it.
/// @throws pointing::FileError if report.json cannot be read or written.
nlohmann::json AddSepoToReport(const std::filesystem::path& report_dir,
                               const dataset::Dataset& dataset, const EvalSummary& summary,
                               const EvalOptions& options);

}  // namespace pointing::eval
