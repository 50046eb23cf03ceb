#include "hmm/body.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/check.h"

namespace pointing::hmm {
namespace {

std::optional<Eigen::Vector3d> Finite(const std::optional<Eigen::Vector3d>& p) {
  if (p && p->allFinite()) return p;
  return std::nullopt;
}

double AngleFromDownDeg(const Eigen::Vector3d& v, const Eigen::Vector3d& up) {
  const double n = v.norm();
  if (n < 1e-9) return 0.0;
  return std::acos(std::clamp(-v.dot(up) / n, -1.0, 1.0)) * 180.0 / std::numbers::pi;
}

}  // namespace

Eigen::Matrix3d BodyEstimate::ArmFrame(Hand hand) const {
  Eigen::Matrix3d r = camera_R_body;
  if (hand == Hand::kLeft) r.col(0) = -r.col(0);
  return r;
}

BodyEstimator::BodyEstimator(const BodyOptions& options) : options_(options) {
  POINTING_CHECK(options_.up_camera.allFinite() && options_.up_camera.norm() > 0,
                 "BodyOptions.up_camera must be a non-zero vector");
  POINTING_CHECK(!options_.floor_normal_camera || options_.floor_normal_camera->norm() > 0,
                 "BodyOptions.floor_normal_camera must be non-zero");
  POINTING_CHECK(options_.default_height_m > 0, "BodyOptions.default_height_m must be > 0");
  POINTING_CHECK(options_.head_time_constant_s >= 0,
                 "BodyOptions.head_time_constant_s must be >= 0");
  POINTING_CHECK(options_.head_reset_distance_m > 0,
                 "BodyOptions.head_reset_distance_m must be > 0");
  Reset();
}

void BodyEstimator::Reset() {
  hand_ = options_.handedness == Hand::kLeft ? Hand::kLeft : Hand::kRight;
  pointing_high_ = false;
  height_m_.reset();
  head_camera_.reset();
  last_time_s_ = 0.0;
}

std::optional<BodyEstimate> BodyEstimator::Update(const BodyFrame& frame, bool advance) {
  const auto raw_head = Finite(frame.head_camera);
  const auto left_s = Finite(frame.left_shoulder_camera);
  const auto right_s = Finite(frame.right_shoulder_camera);
  if (!raw_head && !(left_s && right_s)) return std::nullopt;
  const double dt = std::clamp(frame.time_s - last_time_s_, 0.0, 1.0);

  // Head: low-pass filtered on the advancing frames; held between them.
  std::optional<Eigen::Vector3d> head = raw_head;
  if (raw_head && options_.head_time_constant_s > 0) {
    const bool restart =
        !head_camera_ || (*raw_head - *head_camera_).norm() > options_.head_reset_distance_m;
    if (advance && restart) {
      head_camera_ = *raw_head;
    } else if (advance) {
      *head_camera_ +=
          (1.0 - std::exp(-dt / options_.head_time_constant_s)) * (*raw_head - *head_camera_);
    }
    if (!restart || advance) head = head_camera_;
  }
  const bool use_floor = options_.floor_point_camera && options_.floor_normal_camera;
  const Eigen::Vector3d up =
      (use_floor ? *options_.floor_normal_camera : options_.up_camera).normalized();

  // Height: given, else from the head above the floor (low-pass filtered), else the default.
  double height = options_.default_height_m;
  if (options_.height_m) {
    height = *options_.height_m;
  } else if (use_floor && head) {
    const double h_head = (*head - *options_.floor_point_camera).dot(up);
    const double measured = std::clamp(h_head / options_.face_height_ratio, options_.min_height_m,
                                       options_.max_height_m);
    if (advance && !height_m_) {
      height_m_ = measured;
    } else if (advance) {
      const double alpha = 1.0 - std::exp(-dt / std::max(1e-3, options_.height_time_constant_s));
      *height_m_ += alpha * (measured - *height_m_);
    }
    height = height_m_.value_or(measured);
  }
  if (advance) last_time_s_ = frame.time_s;

  // Facing: from the shoulder line when both shoulders are seen, else towards the camera.
  Eigen::Vector3d forward;
  if (left_s && right_s) {
    const Eigen::Vector3d right_axis = *right_s - *left_s;  // the person's right
    forward = up.cross(right_axis);
  } else {
    forward = -*head;  // the camera sits at the origin
  }
  forward -= forward.dot(up) * up;
  if (forward.norm() < 1e-9) {
    forward = Eigen::Vector3d(0, 0, -1) - Eigen::Vector3d(0, 0, -1).dot(up) * up;
  }
  forward.normalize();
  // (right, up, forward) is a left-handed triple: right = forward x up.
  const Eigen::Vector3d right = forward.cross(up).normalized();

  BodyEstimate est;
  est.height_m = height;
  est.head_camera = head;
  est.arm_length_m = options_.arm_length_ratio * height;
  est.camera_R_body.col(0) = right;
  est.camera_R_body.col(1) = up;
  est.camera_R_body.col(2) = forward;

  auto shoulder_of = [&](Hand h) -> Eigen::Vector3d {
    const auto& observed = h == Hand::kLeft ? left_s : right_s;
    if (observed) return *observed;
    const double side = h == Hand::kLeft ? -1.0 : 1.0;
    const Eigen::Vector3d centre = head ? *head : 0.5 * (*left_s + *right_s);
    if (!head) return centre + side * options_.shoulder_half_width_ratio * height * right;
    return *head - options_.shoulder_drop_ratio * height * up +
           side * options_.shoulder_half_width_ratio * height * right -
           options_.shoulder_back_ratio * height * forward;
  };

  // Pointing hand: the one raised further from straight down, with hysteresis.
  const auto left_h = Finite(frame.left_hand_camera);
  const auto right_h = Finite(frame.right_hand_camera);
  Hand hand_choice = hand_;
  bool pointing_high = pointing_high_;
  if (!advance) {
    // held: the hand chosen on the last advancing frame
  } else if (left_h && right_h) {
    const double a_left = AngleFromDownDeg(*left_h - shoulder_of(Hand::kLeft), up);
    const double a_right = AngleFromDownDeg(*right_h - shoulder_of(Hand::kRight), up);
    const double confirm = options_.confirming_raise_deg;
    const bool left_up = confirm > 0 && a_left > confirm,
               right_up = confirm > 0 && a_right > confirm;
    const auto chosen_up = [&] { return hand_choice == Hand::kLeft ? left_up : right_up; };
    if (left_up && right_up) {
      // pointing high and confirming: hold the hand chosen before the raise
    } else if ((left_up || right_up) &&
               (left_up ? a_right : a_left) >= options_.confirming_pointing_min_deg) {
      // The raised one confirms, unless it was already pointing high before the other rose.
      if (!(pointing_high && chosen_up())) hand_choice = left_up ? Hand::kRight : Hand::kLeft;
    } else {
      if (hand_choice == Hand::kRight && a_left > a_right + options_.hand_switch_margin_deg)
        hand_choice = Hand::kLeft;
      if (hand_choice == Hand::kLeft && a_right > a_left + options_.hand_switch_margin_deg)
        hand_choice = Hand::kRight;
      // A hand above confirming_raise_deg with the other one hanging points high.
      if (chosen_up()) pointing_high = true;
    }
    if (!chosen_up()) pointing_high = false;
  } else if (left_h && !right_h &&
             AngleFromDownDeg(*left_h - shoulder_of(Hand::kLeft), up) >=
                 options_.single_hand_switch_deg) {
    hand_choice = Hand::kLeft;
  } else if (right_h && !left_h &&
             AngleFromDownDeg(*right_h - shoulder_of(Hand::kRight), up) >=
                 options_.single_hand_switch_deg) {
    hand_choice = Hand::kRight;
  }
  if (advance) hand_ = hand_choice, pointing_high_ = pointing_high;
  est.pointing_hand = hand_choice;
  est.left_shoulder_camera = shoulder_of(Hand::kLeft);
  est.right_shoulder_camera = shoulder_of(Hand::kRight);
  est.shoulder_camera = shoulder_of(hand_choice);
  est.shoulder_observed = static_cast<bool>(hand_choice == Hand::kLeft ? left_s : right_s);
  const auto& hand = hand_choice == Hand::kLeft ? left_h : right_h;
  est.hand_observed = static_cast<bool>(hand);
  if (hand) est.hand_camera = *hand;
  est.camera_R_arm = est.camera_R_body;
  if (hand_choice == Hand::kLeft) est.camera_R_arm.col(0) = -right;
  return est;
}

}  // namespace pointing::hmm
