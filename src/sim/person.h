// Simulated people: body measurements, appearance, pointing habits, and the articulated pose.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dataset/types.h"

namespace pointing::sim {

/// Ranges from which subjects are drawn. Segment lengths are fractions of body height after
/// Drillis & Contini (1966) as tabulated by Winter, "Biomechanics and Motor Control of Human
/// Movement": upper arm 0.186 H, forearm 0.146 H, hand 0.108 H, shoulder height 0.818 H,
/// eye height 0.936 H.
struct SubjectOptions {
  double min_height_m = 1.50;  ///< issue 3: 1.50-1.95 m
  double max_height_m = 1.95;
  double segment_spread = 0.04;    ///< relative sd of arm segment lengths around the ratios
  int left_handed_every = 6;       ///< subject i is left-handed when i % this == 2 (>= 2 of 12)
  double max_body_yaw_deg = 30.0;  ///< issue 3: standing yaw +-30 deg
  /// Eye-fingertip aiming bias of large gestures, sd per axis (deg): "a few degrees".
  double aim_bias_sd_deg = 3.0;
  /// Forearm aiming bias of small gestures, sd per axis (deg): forearm pointing is coarse.
  double forearm_bias_sd_deg = 8.0;
  /// Upper-arm elevation in small gestures (deg from hanging, forward): elbow near the body.
  double min_small_elevation_deg = 40.0;
  double max_small_elevation_deg = 70.0;
  /// Hand centroid offset from the eye-fingertip line (m): the palm is below the index finger.
  double min_palm_offset_m = 0.02;
  double max_palm_offset_m = 0.05;
};

/// One simulated person. Colours are linear RGB in 0..1.
struct Subject {
  std::string id;  ///< "s01", "s02", ...
  int index = 0;
  std::uint64_t seed = 0;  ///< this person's own seed (tracker biases), from the simulator seed
  double height_m = 1.75;
  double shoulder_width_m = 0.40;  ///< between the shoulder joint centres
  double upper_arm_m = 0.33;
  double forearm_m = 0.26;
  double hand_m = 0.19;  ///< wrist to index fingertip
  dataset::Hand handedness = dataset::Hand::kRight;
  Eigen::Vector3d skin_rgb{0.8, 0.6, 0.5};
  Eigen::Vector3d hair_rgb{0.1, 0.08, 0.05};
  Eigen::Vector3d shirt_rgb{0.2, 0.3, 0.6};
  Eigen::Vector3d trousers_rgb{0.15, 0.15, 0.2};
  double aim_bias_h_deg = 0.0;      ///< large gestures: eye-fingertip ray rotated about the body up
  double aim_bias_v_deg = 0.0;      ///< ... and about the body right axis
  double forearm_bias_h_deg = 0.0;  ///< small gestures: forearm direction bias
  double forearm_bias_v_deg = 0.0;
  double small_elevation_deg = 20.0;   ///< upper-arm elevation in small gestures
  double palm_offset_m = 0.03;         ///< hand centroid below the eye-fingertip line
  double tremor_amplitude_m = 0.0008;  ///< physiological tremor at the hand, 8-12 Hz
  double tremor_hz = 9.0;
  Eigen::Vector2d home_xz{0.0, 3.0};  ///< standing place on the floor (camera x, z), metres
  double home_yaw_deg = 0.0;          ///< 0 = facing the camera; positive turns to camera +x

  double shoulder_height_m() const { return 0.818 * height_m; }
  double arm_reach_m() const { return upper_arm_m + forearm_m + hand_m; }
};

/// Draws `count` subjects, deterministic in (seed, count); heights are stratified over the range.
/// @throws std::invalid_argument if count < 1.
std::vector<Subject> MakeSubjects(int count, std::uint64_t seed,
                                  const SubjectOptions& options = {});

/// Body orientation (camera frame): columns right, up, forward of the person.
Eigen::Matrix3d BodyRotation(double yaw_deg);

struct ArmPose {
  Eigen::Vector3d shoulder, elbow, wrist;
  Eigen::Vector3d hand;       ///< centroid of the hand (palm and fingers)
  Eigen::Vector3d fingertip;  ///< index fingertip
};

/// The articulated pose of one person at one instant, camera frame.
struct BodyPose {
  Eigen::Vector3d root;    ///< floor point below the pelvis
  Eigen::Matrix3d R_body;  ///< columns right, up, forward
  Eigen::Matrix3d R_head;  ///< columns right, up, forward of the head
  Eigen::Vector3d head_center;
  Eigen::Vector3d head_radii;  ///< ellipsoid semi-axes along head right, up, forward
  Eigen::Vector3d face;        ///< centre of the visible face surface (format's "head")
  Eigen::Vector3d eye;         ///< midpoint between the eyes
  /// The eye point large gestures aim from (the eyes as if the head faced the body's forward;
  /// sim/script.cpp puts the fingertip on the biased line from here to the target).
  Eigen::Vector3d aim_eye;
  Eigen::Vector3d neck, chest, pelvis;
  ArmPose left, right;
  Eigen::Vector3d left_hip, right_hip, left_knee, right_knee, left_ankle, right_ankle;

  const ArmPose& arm(dataset::Hand hand) const {
    return hand == dataset::Hand::kLeft ? left : right;
  }
};

/// Wrist placement and hand direction requested for one arm (camera frame).
struct ArmTarget {
  Eigen::Vector3d wrist;
  Eigen::Vector3d hand_dir;  ///< unit, wrist -> fingertip
  Eigen::Vector3d pole;      ///< where the elbow should point (unit-ish), camera frame
};

/// Fixed body points for a standing person at `root` with orientation R_body.
struct Torso {
  Eigen::Vector3d root, pelvis, chest, neck, head_center, left_shoulder, right_shoulder;
  Eigen::Matrix3d R_body;
};
Torso MakeTorso(const Subject& subject, const Eigen::Vector3d& root, const Eigen::Matrix3d& R_body);

/// Two-bone inverse kinematics: the arm from shoulder to the requested wrist (clamped to reach),
/// the elbow in the plane of the pole vector; hand centroid and fingertip from the hand direction.
ArmPose SolveArm(const Subject& subject, const Eigen::Vector3d& shoulder, const ArmTarget& target,
                 bool left);

}  // namespace pointing::sim
