// What the tracks do not give and the cascade needs: which hand points, the pointing shoulder,
// the arm length (the hemisphere's radius) and the way the body faces (the hemisphere's
// orientation). docs/models.md explains each estimate.
//
// Camera frame: the left rectified camera (OpenCV axes: x right, y down, z forward), metres.
// Body frame axes, expressed in the camera frame: right (the person's right), up, forward.
#pragma once

#include <Eigen/Core>
#include <optional>

namespace pointing::hmm {

enum class Hand { kNone = 0, kLeft = 1, kRight = 2 };

/// One tracked frame. Any part may be missing (nullopt) or non-finite; such parts are ignored.
struct BodyFrame {
  double time_s = 0.0;
  std::optional<Eigen::Vector3d> head_camera;
  std::optional<Eigen::Vector3d> left_hand_camera;
  std::optional<Eigen::Vector3d> right_hand_camera;
  std::optional<Eigen::Vector3d> left_shoulder_camera;
  std::optional<Eigen::Vector3d> right_shoulder_camera;
  std::optional<Eigen::Vector3d> left_elbow_camera;
  std::optional<Eigen::Vector3d> right_elbow_camera;
};

struct BodyOptions {
  /// Up in the camera frame when no floor is known (a level camera: -y).
  Eigen::Vector3d up_camera = Eigen::Vector3d(0, -1, 0);
  /// Floor plane (scene.yml): a point and the unit normal pointing up. When set, the body height
  /// is estimated from the head's height above it, and "up" is the normal.
  std::optional<Eigen::Vector3d> floor_point_camera;
  std::optional<Eigen::Vector3d> floor_normal_camera;
  /// Known body height (meta.yml height_m); overrides the floor estimate.
  std::optional<double> height_m;
  double default_height_m = 1.70;  ///< when neither floor nor height is known, metres
  /// Anthropometric ratios of body height H (Drillis and Contini 1966, as tabulated in Winter,
  /// "Biomechanics and Motor Control of Human Movement", fig. 4.1):
  double face_height_ratio = 0.91;    ///< face centre above the floor (eye 0.936 H, chin 0.870 H)
  double shoulder_drop_ratio = 0.10;  ///< face centre to shoulder joint (0.91 H - 0.818 H)
  double shoulder_half_width_ratio = 0.129;  ///< half the biacromial breadth (0.259 H / 2)
  double shoulder_back_ratio = 0.045;        ///< visible face surface in front of the shoulder line
  double arm_length_ratio = 0.386;  ///< shoulder to hand centroid (0.186 + 0.146 + 0.108 / 2) H
  double min_height_m = 1.2;        ///< clamp of the estimated height
  double max_height_m = 2.1;
  /// Time constant of the height estimate's low-pass filter, seconds (depth noise on the head).
  double height_time_constant_s = 1.0;
  /// Time constant of the head position's low-pass filter, seconds; 0 = the raw head. Stereo
  /// depth noise on the face (10 cm at 3 m, partly slow) passes into the estimated shoulders,
  /// the stage-1 observation and the HMM rays' origin; a pointing person's head is nearly
  /// still. The same constant as the height filter.
  double head_time_constant_s = 1.0;
  /// The filtered head restarts at the raw one when they are farther apart than this, metres
  /// (the person walks, or the track moved to someone else).
  double head_reset_distance_m = 0.5;
  /// Prior pointing hand (meta.yml handedness); kNone = start with the right.
  Hand handedness = Hand::kNone;
  /// The other hand takes over when it is raised this much more than the current one, degrees
  /// (angle of shoulder->hand from straight down).
  double hand_switch_margin_deg = 20.0;
  /// With only one hand observed, switch to it only when it is raised at least this far from
  /// straight down, degrees: the pointing hand is often the one out of view (pointing sideways
  /// past the image border), and a resting hand must not take over then.
  double single_hand_switch_deg = 45.0;
  /// SEPO's confirmation protocol (the other hand raised "over her shoulder" while pointing;
  /// `pointing-robot --confirm raise-other-hand`, SEPO takes): with both hands seen, a hand
  /// raised more than this from straight down confirms while the other one, raised at least
  /// confirming_pointing_min_deg, points; with both above it the chosen hand is held. Degrees;
  /// 0 = off (default: the more raised hand points). With it on, a hand above it with the other
  /// one hanging is pointing high (the top of a wall poster), decided by the ordinary rule, and
  /// stays the pointing hand while the other one rises to confirm.
  double confirming_raise_deg = 0.0;
  /// The other hand counts as pointing under confirming_raise_deg from this angle on, degrees
  /// (a hanging arm is 5-15 deg from straight down; SEPO's floor pointing 30 deg and more).
  double confirming_pointing_min_deg = 25.0;
};

/// BodyOptions::confirming_raise_deg under SEPO's protocol (`--confirm raise-other-hand`, takes
/// whose meta.yml says `confirm: raise-other-hand`), degrees.
inline constexpr double kSepoConfirmingRaiseDeg = 110.0;

struct BodyEstimate {
  Hand pointing_hand = Hand::kRight;
  Eigen::Vector3d shoulder_camera = Eigen::Vector3d::Zero();  ///< pointing shoulder
  Eigen::Vector3d hand_camera = Eigen::Vector3d::Zero();      ///< observed pointing hand
  /// The low-pass filtered head the shoulders were placed from (BodyOptions::
  /// head_time_constant_s); nullopt when the frame has no head (shoulders only).
  std::optional<Eigen::Vector3d> head_camera;
  Eigen::Vector3d left_shoulder_camera = Eigen::Vector3d::Zero();   ///< observed or estimated
  Eigen::Vector3d right_shoulder_camera = Eigen::Vector3d::Zero();  ///< observed or estimated
  bool hand_observed = false;      ///< false: no finite hand this frame
  bool shoulder_observed = false;  ///< from a shoulder column (else from the head)
  double height_m = 0.0;
  double arm_length_m = 0.0;
  /// Columns: the body's right, up, forward in the camera frame. Orthonormal; (right, up,
  /// forward) is a left-handed triple, so det = -1 (p_body = camera_R_body^T p_camera).
  Eigen::Matrix3d camera_R_body = Eigen::Matrix3d::Identity();
  /// The arm frame of hemisphere.h (outward, up, forward): camera_R_body, with the first column
  /// negated for a left hand.
  Eigen::Matrix3d camera_R_arm = Eigen::Matrix3d::Identity();

  /// The arm frame of either hand (mirrored for the left).
  Eigen::Matrix3d ArmFrame(Hand hand) const;
  const Eigen::Vector3d& Shoulder(Hand hand) const {
    return hand == Hand::kLeft ? left_shoulder_camera : right_shoulder_camera;
  }
};

class BodyEstimator {
 public:
  explicit BodyEstimator(const BodyOptions& options = {});
  void Reset();
  /// nullopt when the frame has no usable head (nothing to centre the body on). advance = false:
  /// the estimate of this frame with the state (height filter, pointing hand) held, so that the
  /// state moves only on the frames the caller chooses (the cascade's model-rate ticks).
  std::optional<BodyEstimate> Update(const BodyFrame& frame, bool advance = true);
  const BodyOptions& options() const { return options_; }

 private:
  BodyOptions options_;
  Hand hand_;
  /// The chosen hand went above confirming_raise_deg while the other hung: it points high, and
  /// the other hand rising next is the confirmation (SEPO: point first, then confirm).
  bool pointing_high_ = false;
  std::optional<double> height_m_;
  std::optional<Eigen::Vector3d> head_camera_;  ///< filtered head, camera frame, metres
  double last_time_s_ = 0.0;
};

}  // namespace pointing::hmm
