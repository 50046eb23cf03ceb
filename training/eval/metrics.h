// The figures of issue 7, computed from per-frame records of labelled takes.
//
// A FrameRecord holds what the system said on one labelled frame (phase, log-likelihoods, one ray
// per direction estimator, the task geometry of the default ray) beside the label. ComputeMetrics
// reduces any set of records (a fold, a subject, the whole run) to the report's metrics; every
// figure that has no sample is std::nullopt (null in report.json), never 0.
//
// Frames: rays and points are in the camera frame (the left rectified camera, OpenCV axes: x
// right, y down, z forward), metres. Angles are degrees.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dataset/types.h"
#include "direction/ray.h"

namespace pointing::eval {

/// The direction estimators the report scores, in report order (names of src/direction), and
/// the extra key `default` (whichever of them EvalOptions::default_estimator names).
inline constexpr std::array<std::string_view, 7> kEstimators = {
    "hmm",        "hmm_posterior", "head_hand",         "shoulder_hand",
    "elbow_hand", "projection",    "forearm_projection"};
inline constexpr int kEstimatorCount = static_cast<int>(kEstimators.size());
/// Index of `name` in kEstimators, or -1.
int EstimatorIndex(std::string_view name);
/// The scales the direction errors are split by (labels.csv names).
inline constexpr std::array<std::string_view, 2> kScales = {"large", "small"};
inline constexpr int kPhases = 3;  ///< non_gesture, move_to, point_to (dataset::Phase order)

/// What the system produced on one labelled frame.
struct FrameRecord {
  std::int64_t frame = 0;
  double time_s = 0.0;
  dataset::LabelRow label;                             ///< the truth
  dataset::Phase phase = dataset::Phase::kNonGesture;  ///< the cascade's decision (eq. 6)
  /// When that decision was known, seconds: later than time_s with CascadeOptions::
  /// decision_lag_s; nullopt = at time_s (a causal decision).
  std::optional<double> phase_known_s;
  bool carried = false;  ///< the cascade repeated its previous output (no head or hand)
  dataset::Hand pointing_hand = dataset::Hand::kNone;  ///< the hand the cascade chose
  /// log p(O | lambda_C) per class (index = Phase), nullopt until the cascade's window is full.
  std::optional<std::array<double, kPhases>> log_likelihoods;
  /// One ray per kEstimators entry; nullopt when that estimator had no ray on this frame.
  std::array<std::optional<direction::Ray>, kEstimatorCount> rays;
  /// True pointing direction (pointing shoulder -> label target point) in the cascade's arm frame
  /// (hemisphere.h: azimuth 0 = outward side, 90 = forward, 180 = across the body; elevation
  /// 0 = down, 90 = level, 180 = up), degrees. Fig. 15's x axis. nullopt without a body estimate.
  std::optional<double> true_azimuth_arm_deg;
  std::optional<double> true_elevation_arm_deg;
  /// Target selection of the default ray (ResolveTask): the selected object id, empty when the
  /// ray selects nothing. Set on labelled target-selection frames only.
  std::optional<std::string> selected_target;
  /// Virtual mouse: distance on the screen plane between the default ray's hit and the labelled
  /// screen point, metres. Set on labelled point_to frames of virtual-mouse gestures whose ray
  /// meets the screen's plane.
  std::optional<double> cursor_error_m;
  /// Robot guidance: distance between the default ray's floor point and the labelled floor
  /// point, metres. Set on labelled point_to frames of guidance gestures whose ray meets the
  /// floor (TaskOptions::max_floor_distance_m).
  std::optional<double> guidance_error_m;
};

/// The frames of one take, in time order.
struct TakeRecord {
  std::string subject;
  std::string take;     ///< folder name
  std::string session;  ///< meta.yml `session` (the simulator's), else empty
  bool has_elbows = false;
  std::vector<FrameRecord> frames;
};

/// Angle between a ray and the line from its origin to `target_camera`, degrees (0..180).
/// nullopt when the target coincides with the origin.
std::optional<double> RayErrorDeg(const direction::Ray& ray, const Eigen::Vector3d& target_camera);

/// Azimuth and elevation of a camera-frame direction (eq. 10's phi and theta), degrees:
/// azimuth = atan2(x, z) (horizontal, positive to the right), elevation = atan2(-y, hypot(x, z))
/// (vertical, positive up).
Eigen::Vector2d AzimuthElevationDeg(const Eigen::Vector3d& direction_camera);

/// Eq. 10: |phi| + |theta|, the horizontal plus the vertical angle between the ray's direction and
/// the line from its origin to the target, both measured in the camera frame, degrees; the
/// azimuth difference is wrapped to [-180, 180]. nullopt when the target coincides with the origin.
std::optional<double> RayErrorEq10Deg(const direction::Ray& ray,
                                      const Eigen::Vector3d& target_camera);

struct MetricsOptions {
  /// Index into kEstimators of the estimator reported as `default` (and used for TSR, cursor and
  /// guidance errors, which the runner computes into the records).
  int default_estimator = 0;
};

/// The report's figures for one set of records. Rates are fractions 0..1.
struct Metrics {
  std::int64_t frames = 0;  ///< labelled frames scored
  /// Eq. 11: fraction of labelled frames whose phase is the labelled phase.
  std::optional<double> prr;
  /// Table 3: rows = truth, columns = decision, order non_gesture, move_to, point_to; each row
  /// sums to 1, a row without truth frames is all nullopt.
  std::array<std::array<std::optional<double>, kPhases>, kPhases> confusion;
  std::array<std::array<std::int64_t, kPhases>, kPhases> confusion_counts{};
  /// Eq. 12: labelled point_to frames of target-selection gestures whose default ray selects the
  /// labelled target, over all such frames; end-to-end also requires phase == point_to.
  std::optional<double> tsr;
  std::optional<double> tsr_end_to_end;
  std::int64_t tsr_frames = 0;
  /// Mean error per scale (kScales) and estimator (kEstimators, then "default"), degrees, over
  /// labelled point_to frames where that estimator has a ray.
  std::map<std::string, std::map<std::string, std::optional<double>>> direction_error_deg;
  std::map<std::string, std::map<std::string, std::optional<double>>> direction_error_eq10_deg;
  std::map<std::string, std::map<std::string, std::int64_t>> direction_frames;
  std::optional<double> cursor_error_cm;  ///< mean, centimetres
  std::int64_t cursor_frames = 0;
  std::optional<double> guidance_error_m;  ///< mean, metres
  std::int64_t guidance_frames = 0;
  /// Median over labelled Point_To onsets of the time from the onset to the first frame of that
  /// point_to segment decided point_to, seconds (0 when the system is already in point_to at the
  /// onset). Onsets never decided point_to within their segment are counted in `missed_onsets`.
  std::optional<double> delay_s;
  std::int64_t onsets = 0;
  std::int64_t missed_onsets = 0;
  /// Diagnostic (report.md and folds.csv, not report.json): fraction of labelled point_to frames
  /// with a labelled hand where the cascade chose that hand.
  std::optional<double> hand_accuracy;
};

/// @throws std::invalid_argument if options.default_estimator is out of range.
Metrics ComputeMetrics(std::span<const TakeRecord> takes, const MetricsOptions& options = {});
/// The same over records kept elsewhere (several folds, one session), without copying them.
Metrics ComputeMetrics(std::span<const TakeRecord* const> takes,
                       const MetricsOptions& options = {});

/// One row of the per-direction table (paper Fig. 15).
struct DirectionBin {
  std::string scale;      ///< large / small
  std::string estimator;  ///< a kEstimators name
  std::string axis;       ///< "azimuth" or "elevation" (of the true direction, arm frame)
  double angle_deg = 0;   ///< bin centre
  std::int64_t frames = 0;
  double error_deg = 0;       ///< mean
  double error_eq10_deg = 0;  ///< mean
};

/// Errors of labelled point_to frames binned by the true direction's azimuth and elevation in the
/// arm frame (`bin_deg` wide bins centred on multiples of bin_deg, 0..180). Empty bins are left
/// out.
std::vector<DirectionBin> PerDirection(std::span<const TakeRecord> takes, double bin_deg = 10.0);
std::vector<DirectionBin> PerDirection(std::span<const TakeRecord* const> takes,
                                       double bin_deg = 10.0);

}  // namespace pointing::eval
