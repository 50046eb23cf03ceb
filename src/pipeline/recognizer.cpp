#include "pipeline/recognizer.h"

#include <sstream>

#include "common/check.h"

namespace pointing::pipeline {

LabelPhaseProvider::LabelPhaseProvider(const std::vector<dataset::LabelRow>& labels) {
  for (const auto& l : labels) by_frame_[l.frame] = l;
}

PhaseEstimate LabelPhaseProvider::Step(const dataset::TrackRow& row) {
  PhaseEstimate e;
  const auto it = by_frame_.find(row.frame);
  if (it == by_frame_.end()) return e;
  e.phase = it->second.phase;
  e.pointing_hand = it->second.hand;
  return e;
}

RecognizerOptions OnboardRecognizerOptions() {
  RecognizerOptions options;
  options.estimator = "forearm_projection";
  return options;
}

bool RecognizerOptions::IsValid(std::string* why) const {
  auto known = [](const std::string& name) {
    for (auto n : direction::EstimatorNames())
      if (n == name) return true;
    return false;
  };
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (!known(estimator)) return fail("unknown estimator '" + estimator + "'");
  if (!fallback_estimator.empty() && !known(fallback_estimator))
    return fail("unknown fallback_estimator '" + fallback_estimator + "'");
  std::string sub;
  if (!estimators.IsValid(&sub)) return fail("estimators: " + sub);
  if (!task.IsValid(&sub)) return fail("task: " + sub);
  if (!events.IsValid(&sub)) return fail("events: " + sub);
  if (!(min_point_to_arm_deg >= 0.0 && min_point_to_arm_deg < 180.0))
    return fail("min_point_to_arm_deg must be in [0, 180)");
  return true;
}

std::string RecognizerSummary::BriefReport() const {
  std::ostringstream s;
  s << frames << " frames, " << frames_with_ray << " with a ray (" << fallback_frames
    << " from the fallback), " << hanging_point_to_frames
    << " Point_To frames with both hands hanging taken as Non_Gesture, " << events.gestures
    << " gestures; events: " << events.phase << " phase, " << events.target_selected
    << " target_selected, " << events.guidance << " guidance, " << events.cursor << " cursor";
  return s.str();
}

Recognizer::Recognizer(dataset::Scene scene, std::unique_ptr<PhaseProvider> provider,
                       const RecognizerOptions& options)
    : scene_(std::move(scene)),
      provider_(std::move(provider)),
      options_(options),
      events_(options.events) {
  std::string why;
  POINTING_CHECK(options_.IsValid(&why), "RecognizerOptions: " + why);
  estimator_ = direction::MakeEstimator(options_.estimator, options_.estimators);
  if (!options_.fallback_estimator.empty() && options_.fallback_estimator != options_.estimator)
    fallback_ = direction::MakeEstimator(options_.fallback_estimator, options_.estimators);
  if (scene_.camera_pose) X_robot_camera_ = direction::RobotFromCamera(*scene_.camera_pose);
  frame_.events.reserve(kMaxEventsPerFrame);  // the frame's events never allocate
}

direction::DirectionInput MakeDirectionInput(const dataset::TrackRow& row,
                                             const PhaseEstimate& estimate,
                                             const direction::EstimatorOptions& options,
                                             const dataset::Scene* scene) {
  direction::DirectionInput in;
  if (scene) in.down_camera = -scene->floor_normal.normalized();
  in.parts = direction::BodyParts::FromTrackRow(row);
  if (!estimate.shoulder_columns) {
    in.parts.left_shoulder.reset();
    in.parts.right_shoulder.reset();
  }
  in.pointing_hand = estimate.pointing_hand != dataset::Hand::kNone
                         ? estimate.pointing_hand
                         : direction::ChoosePointingHand(in.parts, options);
  in.mapped_hand = estimate.mapped_hand_camera;
  in.mapped_hand_posterior = estimate.mapped_hand_posterior_camera;
  in.arm_length_m = estimate.arm_length_m;
  in.body_head = estimate.head_camera;
  if (estimate.shoulder_camera) {
    if (in.pointing_hand == dataset::Hand::kLeft && !in.parts.left_shoulder)
      in.parts.left_shoulder = estimate.shoulder_camera;
    if (in.pointing_hand == dataset::Hand::kRight && !in.parts.right_shoulder)
      in.parts.right_shoulder = estimate.shoulder_camera;
  }
  return in;
}

namespace {

// Whether both hands lie within `max_deg` of straight down from their shoulders (gravity:
// in.down_camera, else the camera's +y); nullopt unless both hands and shoulders are known (a hand
// out of sight may be the one that points).
std::optional<bool> BothHandsHang(const direction::DirectionInput& in, double max_deg,
                                  const direction::EstimatorOptions& options) {
  const Eigen::Vector3d down = in.down_camera.value_or(Eigen::Vector3d::UnitY());
  bool hang = true;
  for (const dataset::Hand side : {dataset::Hand::kLeft, dataset::Hand::kRight}) {
    const auto& hand = side == dataset::Hand::kLeft ? in.parts.left_hand : in.parts.right_hand;
    const auto shoulder = direction::ShoulderOf(in.parts, side, options);
    if (!hand || !shoulder) return std::nullopt;
    const Eigen::Vector3d arm = *hand - *shoulder;
    hang = hang && arm.norm() > 1e-6 && direction::AngleDeg(arm, down) <= max_deg;
  }
  return hang;
}

}  // namespace

const RecognizedFrame& Recognizer::Process(const dataset::TrackRow& row) {
  POINTING_CHECK(provider_ != nullptr, "Recognizer::Process(row): no phase provider");
  return Process(row, provider_->Step(row));
}

const RecognizedFrame& Recognizer::Process(const dataset::TrackRow& row,
                                           const PhaseEstimate& estimate) {
  RecognizedFrame& out = frame_;
  out.frame = row.frame;
  out.time_s = row.time_s;
  out.estimate = estimate;
  const direction::DirectionInput in =
      MakeDirectionInput(row, estimate, options_.estimators, &scene_);
  out.pointing_hand = in.pointing_hand;
  // A frame without both hands keeps the decision of the Point_To frame before it.
  if (out.estimate.phase != dataset::Phase::kPointTo || !(options_.min_point_to_arm_deg > 0.0)) {
    hanging_ = false;
  } else if (const auto hangs =
                 BothHandsHang(in, options_.min_point_to_arm_deg, options_.estimators)) {
    hanging_ = *hangs;
  }
  if (hanging_) {
    out.estimate.phase = dataset::Phase::kNonGesture;
    ++summary_.hanging_point_to_frames;
  }

  out.estimator_used.clear();
  out.ray_camera = estimator_->Estimate(in);
  if (out.ray_camera) {
    out.estimator_used = estimator_->name();
  } else if (fallback_) {
    out.ray_camera = fallback_->Estimate(in);
    if (out.ray_camera) {
      out.estimator_used = fallback_->name();
      ++summary_.fallback_frames;
    }
  }
  if (out.ray_camera) {
    ++summary_.frames_with_ray;
    // The task's storage moves between frame_.task and spare_task_, never freed.
    if (!out.task) {
      out.task = std::move(spare_task_);
      if (!out.task) out.task.emplace();
    }
    direction::ResolveTask(*out.ray_camera, scene_, options_.task, &*out.task);
  } else if (out.task) {
    spare_task_ = std::move(out.task);
    out.task.reset();
  }
  ++summary_.frames;

  out.events.clear();
  events_.Update(row.frame, row.time_s, out.estimate.phase,
                 out.ray_camera ? &*out.ray_camera : nullptr, out.task ? &*out.task : nullptr,
                 &out.events);
  return out;
}

RecognizerSummary Recognizer::summary() const {
  RecognizerSummary s = summary_;
  s.events = events_.counts();
  return s;
}

}  // namespace pointing::pipeline
