// The track-level recognizer: per-frame body parts (a take's tracks.csv, or the tracker) plus a
// phase / mapped-hand provider (the cascade, or a take's labels) -> direction -> task -> events.
//
// The provider interface is what the cascade (src/hmm) plugs into; LabelPhaseProvider replays a
// take's labels.csv so the direction, task and event layers can run before the cascade does.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dataset/types.h"
#include "direction/estimators.h"
#include "direction/task.h"
#include "pipeline/events.h"

namespace pointing::pipeline {

/// What a provider knows about one frame.
struct PhaseEstimate {
  dataset::Phase phase = dataset::Phase::kNonGesture;
  dataset::Hand pointing_hand = dataset::Hand::kNone;           ///< kNone: the estimators choose
  std::optional<Eigen::Vector3d> mapped_hand_camera;            ///< stage-1 mu(q_t)
  std::optional<Eigen::Vector3d> mapped_hand_posterior_camera;  ///< stage-1 posterior hand
  std::optional<Eigen::Vector3d> shoulder_camera;  ///< the pointing shoulder, when estimated
  std::optional<double> arm_length_m;              ///< estimated arm length, metres
  std::optional<Eigen::Vector3d> head_camera;      ///< the body estimate's filtered head
  /// Whether the provider's body frame took the rows' shoulder columns. false (the cascade with
  /// models trained without them, hmm::HemisphereModel::shoulder_columns): the direction
  /// estimators ignore the rows' shoulders as well, so that the rays start at the cascade's.
  bool shoulder_columns = true;
  /// log p(O | lambda) for non_gesture, move_to, point_to (the paper's Fig. 16), if known.
  std::optional<std::array<double, 3>> log_likelihoods;
};

class PhaseProvider {
 public:
  virtual ~PhaseProvider() = default;
  virtual std::string_view name() const = 0;
  /// Called once per frame, in time order.
  virtual PhaseEstimate Step(const dataset::TrackRow& row) = 0;
};

/// Phases and pointing hands from labels.csv (ground truth); frames without a label row are
/// non_gesture. No mapped hand: the `hmm` estimators fall back.
class LabelPhaseProvider final : public PhaseProvider {
 public:
  explicit LabelPhaseProvider(const std::vector<dataset::LabelRow>& labels);
  std::string_view name() const override { return "labels"; }
  PhaseEstimate Step(const dataset::TrackRow& row) override;

 private:
  std::map<std::int64_t, dataset::LabelRow> by_frame_;
};

/// The estimators' input for one frame, the one rule of the recognizer and of pointing-eval (which
/// gets its estimate from ToPhaseEstimate): the row's parts (without its shoulders unless
/// `estimate.shoulder_columns`); the provider's pointing hand, else the most extended one; its
/// mapped hands, arm length and filtered head as given (also on frames where the cascade carries
/// the last ray while the hand is not seen); its shoulder for the pointing side when the row has
/// none there; gravity from the scene's floor (minus its normal) when `scene` is given.
direction::DirectionInput MakeDirectionInput(const dataset::TrackRow& row,
                                             const PhaseEstimate& estimate,
                                             const direction::EstimatorOptions& options,
                                             const dataset::Scene* scene = nullptr);

struct RecognizerOptions {
  /// Direction estimator (direction/estimators.h names). Default `hmm_posterior`: the lowest
  /// direction error and the highest target-selection rate in the leave-one-subject-out
  /// evaluation on track-level rows (docs/results.md; those rows carry no elbows, so
  /// `forearm_projection` is `projection` there); `hmm` is the paper's eq. 3. The onboard process
  /// starts from OnboardRecognizerOptions instead.
  std::string estimator = "hmm_posterior";
  /// Used on frames where `estimator` has no ray (e.g. no mapped hand yet); empty: none.
  std::string fallback_estimator = "head_hand";
  /// A Point_To while both hands are reported hanging within this angle of straight down (each
  /// shoulder -> hand against gravity) is reported as Non_Gesture: a hanging arm points nowhere,
  /// and the tracker's hanging hands, placed up to about 0.1 m low, can look like an arm extended
  /// downwards to the cascade. A large gesture's arm lies near the eye-target line; 20 deg from
  /// vertical, that line meets the floor about 0.6 m from a standing adult's feet (eyes 1.6 m up),
  /// just beyond the 0.5 m within which events.min_guidance_reach_m gives no guidance anyway.
  /// Degrees; 0 = off. A frame without both hands (one out of sight may be pointing) keeps the
  /// decision of the Point_To frame before it (the cascade's phase at a Point_To's start).
  /// docs/events.md.
  double min_point_to_arm_deg = 20.0;
  direction::EstimatorOptions estimators;
  direction::TaskOptions task;
  EventGeneratorOptions events;

  bool IsValid(std::string* why = nullptr) const;
};

/// The defaults of `pointing-robot`, which always feeds the cascade from the image tracker: the
/// recognizer's with estimator `forearm_projection` (`projection`, but the forearm for a small
/// gesture's arm). On the tracker's own rows of rendered takes of 24 simulated people it moves
/// the cursor in more virtual-mouse gestures and makes fewer spurious selections than
/// `projection`, the best of the other six, at a target-selection rate within 0.01
/// (docs/direction.md "Default estimator").
RecognizerOptions OnboardRecognizerOptions();

/// Everything about one processed frame.
struct RecognizedFrame {
  std::int64_t frame = 0;
  double time_s = 0.0;
  /// The provider's estimate; its phase after RecognizerOptions::min_point_to_arm_deg (the phase
  /// the events follow).
  PhaseEstimate estimate;
  dataset::Hand pointing_hand = dataset::Hand::kNone;  ///< the hand the ray was built from
  std::optional<direction::Ray> ray_camera;
  std::string estimator_used;  ///< estimator or fallback_estimator; empty without a ray
  std::optional<direction::TaskResolution> task;
  std::vector<Event> events;
};

struct RecognizerSummary {
  std::int64_t frames = 0;
  std::int64_t frames_with_ray = 0;
  std::int64_t fallback_frames = 0;  ///< rays from fallback_estimator
  /// Point_To frames reported as Non_Gesture because both hands hung (min_point_to_arm_deg).
  std::int64_t hanging_point_to_frames = 0;
  EventCounts events;
  std::string BriefReport() const;
};

class Recognizer {
 public:
  /// `provider` may be null when only Process(row, estimate) is used.
  /// @throws std::invalid_argument for invalid options or an unknown estimator name.
  Recognizer(dataset::Scene scene, std::unique_ptr<PhaseProvider> provider,
             const RecognizerOptions& options = {});

  /// One frame through the provider, direction, task and events. The result lives in the
  /// recognizer and is overwritten by the next call; its storage is reused, so in the steady
  /// state a frame allocates nothing (docs/performance.md).
  /// @throws std::invalid_argument without a provider.
  const RecognizedFrame& Process(const dataset::TrackRow& row);
  /// The same with the provider's output given (e.g. computed once for several recognizers).
  const RecognizedFrame& Process(const dataset::TrackRow& row, const PhaseEstimate& estimate);

  /// X_robot_camera when the scene has a camera_pose.
  const std::optional<Eigen::Isometry3d>& X_robot_camera() const { return X_robot_camera_; }
  const dataset::Scene& scene() const { return scene_; }
  RecognizerSummary summary() const;

 private:
  dataset::Scene scene_;
  std::unique_ptr<PhaseProvider> provider_;
  RecognizerOptions options_;
  std::unique_ptr<direction::DirectionEstimator> estimator_;
  std::unique_ptr<direction::DirectionEstimator> fallback_;
  EventGenerator events_;
  std::optional<Eigen::Isometry3d> X_robot_camera_;
  RecognizerSummary summary_;
  RecognizedFrame frame_;  // the last result; its vectors keep their capacity
  std::optional<direction::TaskResolution> spare_task_;  // frame_.task's storage on rayless frames
  // This Point_To run is reported as Non_Gesture: its last frame with both hands had both
  // hanging (RecognizerOptions::min_point_to_arm_deg).
  bool hanging_ = false;
};

}  // namespace pointing::pipeline
