// The cascade of the paper (sections 4-5): body estimate -> stage-1 hemisphere HMM (mapped hand,
// ray) -> stage-2 spotting HMMs (phase), one tracked frame at a time.
//
// Per-frame outcomes are return values: a frame without a head or without the pointing hand is
// "carried" (the previous state and ray are repeated, flagged `carried`, until reset_after_s has
// passed; the network decision's phase steps on without an observation, PhaseFilter::Predict) and
// never enters the filters, so NaN or missing parts cannot reach the state.
#pragma once

#include <Eigen/Core>
#include <array>
#include <memory>
#include <optional>

#include "hmm/body.h"
#include "hmm/hemisphere.h"
#include "hmm/spotting.h"

namespace pointing::hmm {

/// A ray in the camera frame; `direction_camera` has unit length.
struct Ray {
  Eigen::Vector3d origin_camera = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_camera = Eigen::Vector3d::UnitZ();
};

struct CascadeOptions {
  BodyOptions body;
  /// After this long without the pointing hand, stage 1 and the window start afresh and carried
  /// frames hold nothing (non_gesture, no state, no mapped hand, no ray), seconds.
  double reset_after_s = 1.0;
  /// Run stage 1, stage 2 and the body estimator's state (height filter, pointing hand) on the
  /// model's clock (ticks at whole multiples of 1 / model_fps seconds, on the first frame at or
  /// after each tick) and carry their state on the frames in between, so 30 or 50 frames/s input
  /// sees the same dynamics as the 10 frames/s training data and ticks on the same instants.
  /// false: every frame steps (the window is still resampled).
  bool model_rate_stages = true;
  /// Copy each tick's feature window into CascadeOutput::window (training reads it). Off, the
  /// window stays in the cascade's own buffer and a frame allocates nothing (the onboard chain).
  bool output_window = true;
  /// Decide the phase this long after the frame it is about, seconds, rounded to whole model
  /// frames: a model with SpottingOptions::observed_lookahead takes its lookahead_frames of it
  /// (its window reaches that far past the frame it is about; then it must be at least that), the
  /// network decision's fixed-lag smoother (PhaseFilter) the rest. 0 = filtering: the phase of
  /// the newest frame. CascadeOutput::phase_time_s says which frame a decision is about.
  double decision_lag_s = 0.2;
};

struct CascadeOutput {
  double time_s = 0.0;
  /// Whether the input's shoulders were used (HemisphereModel::shoulder_columns); false: `body`'s
  /// shoulders were placed from the head.
  bool shoulder_columns = false;
  /// True when this frame had no head or no pointing hand and repeats the previous outputs (for
  /// at most CascadeOptions::reset_after_s after the hand was last seen; then it holds nothing).
  bool carried = false;
  std::optional<BodyEstimate> body;  ///< the latest body estimate (nullopt before the first head)
  Hand pointing_hand = Hand::kNone;
  int state = -1;                                     ///< q_t, -1 before the first usable frame
  std::optional<Eigen::Vector3d> mapped_hand_camera;  ///< mu(q_t) (`hmm`)
  std::optional<Eigen::Vector3d> mapped_hand_posterior_camera;  ///< `hmm_posterior`
  std::optional<Ray> ray_camera;                                ///< head through mu(q_t)
  std::optional<Ray> ray_posterior_camera;                      ///< head through the posterior hand
  Phase phase = Phase::kNonGesture;  ///< eq. 6; non_gesture until a window is full
  /// Time of the frame `phase` is about: time_s, or up to CascadeOptions::decision_lag_s before
  /// it (the phase of that earlier frame, decided now).
  double phase_time_s = 0.0;
  /// log p(O | lambda_C) of the current window (index = Phase), nullopt until a window is full.
  std::optional<std::array<double, kPhaseCount>> log_likelihoods;
  /// The feature_dim x window_frames features scored on this frame (training reads them);
  /// nullopt on frames between model-rate ticks, and always with output_window off.
  std::optional<Sequence> window;
  /// Time of the frame the window's newest column is about: time_s, or with
  /// SpottingOptions::observed_lookahead the frame of the model tick lookahead_frames back (set
  /// with `window`).
  double window_time_s = 0.0;
};

class Cascade {
 public:
  /// `stage2` may be null (stage 1 only: no phase, but windows are still built for training);
  /// the window (rate, length, input) is then `window`, else stage 2's own options.
  /// @throws std::invalid_argument if `stage1` is null.
  Cascade(std::shared_ptr<const HemisphereModel> stage1,
          std::shared_ptr<const SpottingModel> stage2, const CascadeOptions& options = {},
          const SpottingOptions& window = {});
  void Reset();
  /// One frame. The frame's shoulders are ignored unless stage 1 was trained with shoulder
  /// columns (HemisphereModel::shoulder_columns).
  CascadeOutput Process(const BodyFrame& frame);
  const CascadeOptions& options() const { return options_; }

 private:
  // Process with the frame's shoulders already as the models want them.
  CascadeOutput ProcessFrame(const BodyFrame& frame);
  // The feature window and its tick clock back to empty.
  void ResetWindow();
  // The time of the frame the window's newest column is about at the model tick of frame time
  // `time_s` (with SpottingOptions::observed_lookahead the tick lookahead_frames back); records
  // the tick.
  double ColumnTime(double time_s);

  std::shared_ptr<const HemisphereModel> stage1_;
  std::shared_ptr<const SpottingModel> stage2_;
  CascadeOptions options_;
  BodyEstimator body_;
  HemisphereFilter filter_;
  std::unique_ptr<PhaseFilter> phase_filter_;  ///< SpottingDecision::kNetwork only
  FeatureWindow window_;
  Sequence window_buffer_;                                     // this tick's features
  std::array<Hmm::Workspace, kPhaseCount> stage2_workspaces_;  // LogLikelihoods' buffers
  SpottingOptions window_options_;
  CascadeOutput last_;
  std::optional<double> last_hand_time_s_;
  std::optional<double> next_tick_s_;  // model clock of stages 1 and 2
  // The frame times of the last (at most lookahead_frames) model ticks, oldest first.
  std::array<double, SpottingOptions::kMaxLookaheadFrames> tick_times_s_{};
  int tick_count_ = 0;
  std::optional<double> next_body_tick_s_;  // model clock of the body estimator's state
  std::optional<HemisphereFilter::Step> last_step_;
};

}  // namespace pointing::hmm
