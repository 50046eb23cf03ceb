#include "sim/noise.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pointing::sim {

TrackingNoise::TrackingNoise(const TrackingNoiseOptions& options, const StereoCameraModel& camera,
                             const Subject& subject, std::uint64_t seed)
    : options_(options), camera_(camera), rng_(seed) {
  // The systematic offsets belong to the person (hand size, face shape, hair): drawn from the
  // subject, not the take.
  Rng subject_rng(DeriveSeed(subject.seed, {0x424c4f42ULL /*BLOB*/}));
  hand_blob_offset_m_ =
      subject_rng.Uniform(options.min_hand_blob_offset_m, options.max_hand_blob_offset_m);
  face_blob_offset_m_ =
      subject_rng.Uniform(options.min_face_blob_offset_m, options.max_face_blob_offset_m);
  hand_surface_offset_m_ =
      subject_rng.Uniform(options.min_hand_surface_offset_m, options.max_hand_surface_offset_m);
  face_depth_offset_m_ =
      subject_rng.Uniform(options.min_face_depth_offset_m, options.max_face_depth_offset_m);
  for (auto& b : joint_bias_) {
    b = Eigen::Vector3d(rng_.Normal(0, options.joint_bias_sigma_m),
                        rng_.Normal(0, options.joint_bias_sigma_m),
                        rng_.Normal(0, options.joint_bias_sigma_m));
  }
}

void TrackingNoise::DrawPart(PartState& state, const Eigen::Vector3d& sigma, double dt,
                             double time_s, Eigen::Vector3d* white, bool* dropped) {
  // The slow part: AR(1) with the given time constant, stationary variance slow_fraction * sigma^2.
  const double rho = dt > 0 ? std::exp(-dt / options_.correlation_time_s) : 0.0;
  const double slow_sd = std::sqrt(options_.slow_fraction);
  const double white_sd = std::sqrt(1.0 - options_.slow_fraction);
  const double innovation = std::sqrt(std::max(0.0, 1.0 - rho * rho));
  for (int i = 0; i < 3; ++i) {
    state.slow[i] = rho * state.slow[i] + innovation * rng_.Normal(0, slow_sd * sigma[i]);
  }
  for (int i = 0; i < 3; ++i) (*white)[i] = rng_.Normal(0, white_sd * sigma[i]);
  // Drop-outs: a Poisson process of tracking losses.
  if (time_s >= state.dropout_until_s &&
      rng_.Bernoulli(1.0 - std::exp(-options_.dropout_rate_hz * std::max(dt, 1e-3)))) {
    state.dropout_until_s = time_s + rng_.Uniform(options_.min_dropout_s, options_.max_dropout_s);
  }
  *dropped = time_s < state.dropout_until_s;
}

void TrackingNoise::AdvanceGrid(double time_s) {
  const double rate = options_.base_rate_hz;
  const double steps = time_s * rate;
  const auto n = static_cast<std::int64_t>(std::llround(steps));
  if (std::abs(steps - static_cast<double>(n)) > 1e-6 || n < grid_step_) {
    throw std::invalid_argument("tracking noise: frame time " + std::to_string(time_s) +
                                " s is not on the " + std::to_string(rate) +
                                " Hz noise grid (base_rate_hz must be a multiple of the frame "
                                "rate) or goes back in time");
  }
  // One draw per grid step in units of sigma, in a fixed order, whatever the frame rate.
  const double dt = 1.0 / rate;
  const double rho = std::exp(-dt / options_.correlation_time_s);
  const double innovation = std::sqrt(std::max(0.0, 1.0 - rho * rho));
  const double p_drop = 1.0 - std::exp(-options_.dropout_rate_hz * std::max(dt, 1e-3));
  while (grid_step_ < n) {
    const bool first = grid_step_ < 0;
    grid_step_ = first ? n : grid_step_ + 1;
    grid_time_s_ = static_cast<double>(grid_step_) / rate;
    for (auto& state : parts_) {
      for (int i = 0; i < 3; ++i) {
        state.slow_unit[i] =
            first ? rng_.Normal(0, 1) : rho * state.slow_unit[i] + innovation * rng_.Normal(0, 1);
      }
      for (int i = 0; i < 3; ++i) state.white_unit[i] = rng_.Normal(0, 1);
      if (grid_time_s_ >= state.dropout_until_s && rng_.Bernoulli(p_drop)) {
        state.dropout_until_s =
            grid_time_s_ + rng_.Uniform(options_.min_dropout_s, options_.max_dropout_s);
      }
    }
    for (auto& j : joint_unit_)
      j = Eigen::Vector3d(rng_.Normal(0, 1), rng_.Normal(0, 1), rng_.Normal(0, 1));
  }
}

std::optional<Eigen::Vector3d> TrackingNoise::ObservePart(PartState& state,
                                                          const Eigen::Vector3d& p,
                                                          const Eigen::Vector2d& push_px,
                                                          double pull_disparity, double sigma_gain,
                                                          double dt, double time_s) {
  const Eigen::Vector3d sigma(options_.lateral_sigma_px, options_.lateral_sigma_px,
                              options_.disparity_sigma_px * sigma_gain);
  Eigen::Vector3d slow, white;  // px
  bool dropped = false;
  if (options_.base_rate_hz > 0) {
    slow = std::sqrt(options_.slow_fraction) * sigma.cwiseProduct(state.slow_unit);
    white = std::sqrt(1.0 - options_.slow_fraction) * sigma.cwiseProduct(state.white_unit);
    dropped = grid_time_s_ < state.dropout_until_s;
  } else {
    DrawPart(state, sigma, dt, time_s, &white, &dropped);
    slow = state.slow;
  }
  if (dropped) return std::nullopt;
  if (p.z() < 0.3) return std::nullopt;
  const Eigen::Vector2d uv = camera_.Project(p) + push_px;
  if (!camera_.InImage(uv, options_.image_margin_px)) return std::nullopt;
  const double d = camera_.Disparity(p.z()) + pull_disparity + slow[2] + white[2];
  if (d < 0.5) return std::nullopt;
  const double u = uv.x() + slow[0] + white[0];
  const double v = uv.y() + slow[1] + white[1];
  const double z = camera_.focal_px * camera_.baseline_m / d;
  return Eigen::Vector3d((u - camera_.cx_px) * z / camera_.focal_px,
                         (v - camera_.cy_px) * z / camera_.focal_px, z);
}

Eigen::Vector3d TrackingNoise::NoisyJoint(const Eigen::Vector3d& p, int index) {
  const double s = options_.joint_sigma_m;
  if (options_.base_rate_hz > 0) return p + joint_bias_[index] + s * joint_unit_[index];
  return p + joint_bias_[index] +
         Eigen::Vector3d(rng_.Normal(0, s), rng_.Normal(0, s), rng_.Normal(0, s));
}

TrackedParts TrackingNoise::Observe(const BodyPose& pose, double time_s) {
  const double dt = last_time_s_ < 0 ? 0.0 : time_s - last_time_s_;
  last_time_s_ = time_s;
  if (options_.base_rate_hz > 0) AdvanceGrid(time_s);
  // What the blobs' centroids are before tracking noise.
  // Line of sight, camera -> point (the camera sits at the origin).
  auto sight = [](const Eigen::Vector3d& p) {
    return p.norm() > 1e-9 ? Eigen::Vector3d(p.normalized()) : Eigen::Vector3d(0, 0, 1);
  };
  const Eigen::Vector3d face = pose.face + face_blob_offset_m_ * pose.R_head.col(1) +
                               face_depth_offset_m_ * sight(pose.face);
  auto hand_blob = [&](const ArmPose& arm) {
    return Eigen::Vector3d(arm.hand + hand_blob_offset_m_ * (arm.hand - arm.wrist).normalized() -
                           hand_surface_offset_m_ * sight(arm.hand));
  };
  const Eigen::Vector3d hands[2] = {hand_blob(pose.left), hand_blob(pose.right)};
  // Face-hand overlap in the image.
  const double f = camera_.focal_px;
  const Eigen::Vector2d face_uv =
      face.z() > 0.3 ? camera_.Project(face) : Eigen::Vector2d(-1e9, -1e9);
  const double face_r = face.z() > 0.3 ? f * options_.face_radius_m / face.z() : 0.0;
  Eigen::Vector2d face_push = Eigen::Vector2d::Zero();
  double face_pull = 0.0, face_gain = 1.0;
  Eigen::Vector2d hand_push[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  double hand_pull[2] = {0, 0}, hand_gain[2] = {1, 1};
  for (int k = 0; k < 2; ++k) {
    if (hands[k].z() < 0.3 || face.z() < 0.3) continue;
    const Eigen::Vector2d uv = camera_.Project(hands[k]);
    const double hand_r = f * options_.hand_radius_m / hands[k].z();
    const Eigen::Vector2d delta = uv - face_uv;
    const double overlap = std::clamp(1.0 - delta.norm() / (face_r + hand_r), 0.0, 1.0);
    if (overlap <= 0) continue;
    const Eigen::Vector2d away =
        delta.norm() > 1e-6 ? Eigen::Vector2d(delta.normalized()) : Eigen::Vector2d(0, 1);
    const double push = options_.repulsion_fraction * overlap * hand_r;
    hand_push[k] += push * away;
    face_push -= push * away;
    const double dd = camera_.Disparity(face.z()) - camera_.Disparity(hands[k].z());
    hand_pull[k] += options_.merge_depth_pull * overlap * dd;
    face_pull -= 0.5 * options_.merge_depth_pull * overlap * dd;
    hand_gain[k] = 1.0 + options_.merge_noise_gain * overlap;
    face_gain = std::max(face_gain, 1.0 + options_.merge_noise_gain * overlap);
  }
  TrackedParts out;
  out.head = ObservePart(parts_[0], face, face_push, face_pull, face_gain, dt, time_s);
  out.left_hand =
      ObservePart(parts_[1], hands[0], hand_push[0], hand_pull[0], hand_gain[0], dt, time_s);
  out.right_hand =
      ObservePart(parts_[2], hands[1], hand_push[1], hand_pull[1], hand_gain[1], dt, time_s);
  out.left_shoulder = NoisyJoint(pose.left.shoulder, 0);
  out.right_shoulder = NoisyJoint(pose.right.shoulder, 1);
  out.left_elbow = NoisyJoint(pose.left.elbow, 2);
  out.right_elbow = NoisyJoint(pose.right.elbow, 3);
  return out;
}

}  // namespace pointing::sim
