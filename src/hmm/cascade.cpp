#include "hmm/cascade.h"

#include <algorithm>
#include <cmath>

#include "common/check.h"

namespace pointing::hmm {
namespace {

std::optional<Ray> RayThrough(const Eigen::Vector3d& origin, const Eigen::Vector3d& through) {
  const Eigen::Vector3d d = through - origin;
  if (!d.allFinite() || d.norm() < 1e-6) return std::nullopt;
  return Ray{origin, d.normalized()};
}

std::shared_ptr<const HemisphereModel> RequireModel(std::shared_ptr<const HemisphereModel> m) {
  POINTING_CHECK(m != nullptr, "Cascade needs a stage-1 model");
  return m;
}

/// The feature window stage 2 is scored on, shaped by the features its options ask for.
FeatureWindow WindowFor(const SpottingOptions& o) {
  return FeatureWindow(o.model_fps, o.window_frames(), o.observed_hand ? 3 : 0,
                       o.observed_velocity ? 3 : 0, o.observed_extension, o.observed_speed,
                       o.ahead_frames());
}

}  // namespace

Cascade::Cascade(std::shared_ptr<const HemisphereModel> stage1,
                 std::shared_ptr<const SpottingModel> stage2, const CascadeOptions& options,
                 const SpottingOptions& window)
    : stage1_(RequireModel(std::move(stage1))),
      stage2_(std::move(stage2)),
      options_(options),
      body_(options.body),
      filter_(stage1_.get()),
      window_(WindowFor(stage2_ ? stage2_->options() : window)),
      window_options_(stage2_ ? stage2_->options() : window) {
  window_options_.Validate();
  POINTING_CHECK(options_.reset_after_s > 0, "CascadeOptions.reset_after_s must be > 0");
  POINTING_CHECK(options_.decision_lag_s >= 0 && std::isfinite(options_.decision_lag_s),
                 "CascadeOptions.decision_lag_s must be >= 0");
  if (stage2_) {
    // decision_lag_s is the whole delay: a lookahead window gives its frames of it.
    const int ahead = stage2_->options().ahead_frames();
    const int lag =
        static_cast<int>(std::lround(options_.decision_lag_s * stage2_->options().model_fps));
    POINTING_CHECK(lag >= ahead,
                   "CascadeOptions.decision_lag_s must be at least the model's lookahead_frames (" +
                       std::to_string(ahead) + " x " +
                       std::to_string(1.0 / stage2_->options().model_fps) +
                       " s) for a model with observed_lookahead");
    if (stage2_->options().decision == SpottingDecision::kNetwork)
      phase_filter_ = std::make_unique<PhaseFilter>(stage2_.get(), lag - ahead);
  }
}

void Cascade::Reset() {
  body_.Reset();
  filter_.Reset();
  if (phase_filter_) phase_filter_->Reset();
  ResetWindow();
  last_ = CascadeOutput{};
  last_hand_time_s_.reset();
  next_tick_s_.reset();
  next_body_tick_s_.reset();
  last_step_.reset();
}

namespace {

/// The model clock: ticks at whole multiples of period_s (absolute time, so cameras at 10, 30 or
/// 50 frames/s tick on the same instants). True when `time_s` is the first frame at or after the
/// tick `*next_s` (or at most a quarter period before it: a 10 frames/s camera's timestamp
/// jitter must not skip ticks), which then moves to the next tick after time_s. Time that went
/// back (a camera's clock restarted) starts the clock afresh.
bool ModelTick(double time_s, double period_s, std::optional<double>* next_s) {
  const double slack = 0.25 * period_s;
  if (*next_s && time_s < **next_s - slack && time_s >= **next_s - period_s - slack) return false;
  *next_s = (std::floor((time_s + slack) / period_s) + 1.0) * period_s;
  return true;
}

}  // namespace

void Cascade::ResetWindow() {
  window_.Reset();
  tick_count_ = 0;
}

double Cascade::ColumnTime(double time_s) {
  // The window's newest column is `ahead` ticks old (the oldest tick recorded while fewer).
  const int ahead = window_options_.ahead_frames();
  if (ahead == 0) return time_s;
  const double about_s = tick_count_ == 0 ? time_s : tick_times_s_[0];
  if (tick_count_ == ahead) {
    std::copy(tick_times_s_.begin() + 1, tick_times_s_.begin() + ahead, tick_times_s_.begin());
    --tick_count_;
  }
  tick_times_s_[tick_count_++] = time_s;
  return about_s;
}

CascadeOutput Cascade::Process(const BodyFrame& input) {
  CascadeOutput out;
  if (stage1_->shoulder_columns() ||
      (!input.left_shoulder_camera && !input.right_shoulder_camera)) {
    out = ProcessFrame(input);
  } else {
    BodyFrame frame = input;  // models trained without shoulder columns: placed from the head
    frame.left_shoulder_camera.reset();
    frame.right_shoulder_camera.reset();
    out = ProcessFrame(frame);
  }
  out.shoulder_columns = stage1_->shoulder_columns();
  return out;
}

CascadeOutput Cascade::ProcessFrame(const BodyFrame& frame) {
  // The body estimator's state (height filter, pointing hand) also moves at the model rate.
  const double period = 1.0 / window_options_.model_fps;
  const bool body_tick = !options_.model_rate_stages || !std::isfinite(frame.time_s) ||
                         ModelTick(frame.time_s, period, &next_body_tick_s_);
  const std::optional<BodyEstimate> body = body_.Update(frame, body_tick);
  if (!body || !body->hand_observed || !frame.head_camera || !frame.head_camera->allFinite() ||
      !std::isfinite(frame.time_s)) {
    CascadeOutput out;
    out.time_s = frame.time_s;
    out.carried = true;
    out.body = body ? body : last_.body;
    out.pointing_hand = last_.pointing_hand;
    out.state = last_.state;
    out.mapped_hand_camera = last_.mapped_hand_camera;
    out.mapped_hand_posterior_camera = last_.mapped_hand_posterior_camera;
    out.ray_camera = last_.ray_camera;
    out.ray_posterior_camera = last_.ray_posterior_camera;
    out.phase = last_.phase;
    out.phase_time_s = last_.phase_time_s;
    out.log_likelihoods = last_.log_likelihoods;
    // The network decision steps on without an observation (a hand lost while rising reaches
    // point_to after move_to's mean length instead of freezing in move_to).
    if (phase_filter_ && last_hand_time_s_ && std::isfinite(frame.time_s) &&
        ModelTick(frame.time_s, period, &next_tick_s_)) {
      // With lookahead this tick would have completed the previous tick's column.
      out.phase = phase_filter_->Predict(nullptr, ColumnTime(frame.time_s));
      out.phase_time_s = phase_filter_->decided_time_s();
      last_.phase = out.phase;
      last_.phase_time_s = out.phase_time_s;
    }
    if (last_hand_time_s_ && std::isfinite(frame.time_s) &&
        frame.time_s - *last_hand_time_s_ > options_.reset_after_s) {
      filter_.Reset();
      if (phase_filter_) phase_filter_->Reset();
      ResetWindow();
      // Expired: the state was reset, so no decision or ray is held any longer (the hand may be
      // down behind the body, or the person gone).
      out.pointing_hand = Hand::kNone;
      out.state = -1;
      out.mapped_hand_camera.reset();
      out.mapped_hand_posterior_camera.reset();
      out.ray_camera.reset();
      out.ray_posterior_camera.reset();
      out.phase = Phase::kNonGesture;
      out.phase_time_s = frame.time_s;
      out.log_likelihoods.reset();
    }
    return out;
  }
  if (last_hand_time_s_ && frame.time_s - *last_hand_time_s_ > options_.reset_after_s) {
    filter_.Reset();
    if (phase_filter_) phase_filter_->Reset();
    ResetWindow();
    next_tick_s_.reset();
    last_step_.reset();
  }
  last_hand_time_s_ = frame.time_s;
  bool tick = ModelTick(frame.time_s, period, &next_tick_s_);
  tick = tick || !options_.model_rate_stages || !last_step_;

  const Eigen::Vector3d head = body->head_camera.value_or(*frame.head_camera);
  const double radius = body->arm_length_m;
  const Eigen::Matrix3d& r = body->camera_R_arm;
  const Eigen::Vector3d observation_arm =
      r.transpose() * (body->hand_camera - body->shoulder_camera) / radius;
  if (tick) last_step_ = filter_.Update(observation_arm);
  const HemisphereFilter::Step& step = *last_step_;

  CascadeOutput out;
  out.time_s = frame.time_s;
  out.body = body;
  out.pointing_hand = body->pointing_hand;
  out.state = step.state;
  const double mapped_radius = radius * stage1_->options().direction_radius;
  out.mapped_hand_camera = body->shoulder_camera + mapped_radius * (r * step.direction_arm);
  out.mapped_hand_posterior_camera =
      body->shoulder_camera + mapped_radius * (r * step.posterior_direction_arm);
  out.ray_camera = RayThrough(head, *out.mapped_hand_camera);
  out.ray_posterior_camera = RayThrough(head, *out.mapped_hand_posterior_camera);

  out.phase = last_.phase;
  out.phase_time_s = last_.phase_time_s;
  out.log_likelihoods = last_.log_likelihoods;
  if (!tick) {
    last_ = out;
    return out;
  }
  const Eigen::Vector3d feature_arm =
      radius * (window_options_.input == SpottingInput::kPosterior ? step.posterior_direction_arm
                                                                   : step.direction_arm);
  const double column_time_s = ColumnTime(frame.time_s);
  if (window_options_.observed_hand) {
    const Eigen::Vector3d observed_arm = observation_arm * radius;  // no temporary VectorXd
    window_.Push(frame.time_s, feature_arm, observed_arm);
  } else {
    window_.Push(frame.time_s, feature_arm);
  }
  const bool full = window_.WindowInto(&window_buffer_);
  if (full && options_.output_window) {
    out.window = window_buffer_;
    out.window_time_s = column_time_s;
  }
  if (full && stage2_) {
    out.log_likelihoods = stage2_->LogLikelihoods(window_buffer_, &stage2_workspaces_);
    if (phase_filter_) {
      out.phase = phase_filter_->UpdateFromScored(stage2_workspaces_, nullptr, column_time_s);
      out.phase_time_s = phase_filter_->decided_time_s();
    } else {
      out.phase = stage2_->Classify(*out.log_likelihoods);
      out.phase_time_s = column_time_s;
    }
  } else {
    out.phase = Phase::kNonGesture;
    out.phase_time_s = frame.time_s;
    out.log_likelihoods.reset();
  }
  last_ = out;
  return out;
}

}  // namespace pointing::hmm
