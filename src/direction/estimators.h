// Pointing-direction estimators behind one interface, chosen by name.
//
// Names (the same in config files, reports and docs):
//   head_hand      head -> pointing hand (line of sight; SEPO's LHH)
//   shoulder_hand  shoulder -> pointing hand
//   elbow_hand     elbow -> pointing hand (SEPO's LEH); needs an observed elbow
//   projection     paper section 4.1, eq. 1-2: the hand is projected from the shoulder onto the
//                  hemisphere of radius = arm length, then head -> projected hand
//   hmm            head -> the stage-1 HMM's mapped hand mu(q_t) (paper eq. 3)
//   hmm_posterior  head -> the stage-1 posterior-weighted mapped hand
//   forearm_projection  elbow -> hand for an arm in a small gesture's posture, else projection
//                  (EstimatorOptions::small_*)
// The HMM estimators take the mapped hand as input (DirectionInput), so this module does not
// depend on src/hmm.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "direction/ray.h"

namespace pointing::direction {

struct EstimatorOptions {
  /// Hemisphere radius for `projection` when DirectionInput::arm_length_m is not given, metres
  /// (shoulder joint to hand centroid of an extended adult arm; the paper uses "the arm length"
  /// without a number).
  double arm_length_m = 0.62;
  /// Estimate a missing shoulder from the head (paper 4.1 locates it "using the face"), for
  /// `shoulder_hand` and `projection`. false: those estimators return nullopt without shoulders.
  bool estimate_shoulder = true;
  /// Shoulder joint relative to the head (face-surface centre) for a person facing the camera,
  /// metres: x = lateral distance towards the pointing side, y = down, z = behind the face.
  /// The person's right shoulder is at camera -x when they face the camera.
  Eigen::Vector3d shoulder_offset_m = Eigen::Vector3d(0.17, 0.22, 0.08);
  /// A ray needs its two defining points at least this far apart, metres.
  double min_ray_length_m = 0.05;

  /// `forearm_projection` takes the forearm line (elbow -> hand) when the arm has a small
  /// gesture's posture (the paper's introduction: "a person moves only a forearm and hand"): the
  /// upper arm (shoulder -> elbow) within `small_max_upper_arm_deg` of hanging, the elbow bent by
  /// more than `small_min_bend_deg` (upper arm against forearm), and the forearm aimed at least
  /// `small_min_forearm_elevation_deg` above the horizontal; else `projection`'s ray. Degrees;
  /// chosen on the 12 seed-1 rendered takes, checked on 12 other people (docs/direction.md).
  double small_max_upper_arm_deg = 75.0;
  double small_min_bend_deg = 25.0;
  double small_min_forearm_elevation_deg = 0.0;

  /// false with a message when a value is out of range.
  bool IsValid(std::string* why = nullptr) const;
};

/// Everything the estimators may use for one frame, camera frame.
struct DirectionInput {
  BodyParts parts;
  /// The pointing hand; kNone: ChoosePointingHand decides.
  dataset::Hand pointing_hand = dataset::Hand::kNone;
  /// Stage-1 HMM's mapped hand mu(q_t) (eq. 3), camera frame, metres (for `hmm`).
  std::optional<Eigen::Vector3d> mapped_hand;
  /// Stage-1 posterior-weighted mapped hand, camera frame, metres (for `hmm_posterior`).
  std::optional<Eigen::Vector3d> mapped_hand_posterior;
  /// Arm length estimated upstream (e.g. by the cascade), metres; overrides the option.
  std::optional<double> arm_length_m;
  /// The head as the body estimate filtered it (hmm::BodyOptions::head_time_constant_s), camera
  /// frame, metres: the origin of `projection`, `hmm` and `hmm_posterior` when given (their
  /// shoulders and mapped hands were placed from it). The baselines keep parts.head.
  std::optional<Eigen::Vector3d> body_head;
  /// Unit gravity direction in the camera frame (minus the scene's floor normal); nullopt: the
  /// camera's +y, a level camera. Only `forearm_projection` needs it.
  std::optional<Eigen::Vector3d> down_camera;
};

/// The hand that is most extended (farthest from its shoulder, else from the head); kNone when
/// no hand is observed.
dataset::Hand ChoosePointingHand(const BodyParts& parts, const EstimatorOptions& options = {});

/// The shoulder of `side`: observed, else estimated from the head when the options allow it.
std::optional<Eigen::Vector3d> ShoulderOf(const BodyParts& parts, dataset::Hand side,
                                          const EstimatorOptions& options = {});

/// Eq. 1: the point where the line from the shoulder through the hand meets the sphere of
/// radius `radius_m` around the shoulder; nullopt when hand and shoulder coincide.
std::optional<Eigen::Vector3d> ProjectOntoHemisphere(const Eigen::Vector3d& shoulder,
                                                     const Eigen::Vector3d& hand, double radius_m);

class DirectionEstimator {
 public:
  virtual ~DirectionEstimator() = default;
  virtual std::string_view name() const = 0;
  /// The pointing ray in the camera frame; std::nullopt when the parts it needs are missing.
  virtual std::optional<Ray> Estimate(const DirectionInput& input) const = 0;
};

/// All estimator names, in the order listed above.
std::span<const std::string_view> EstimatorNames();

/// @throws std::invalid_argument for an unknown name (the message lists the known ones) or
/// invalid options.
std::unique_ptr<DirectionEstimator> MakeEstimator(std::string_view name,
                                                  const EstimatorOptions& options = {});

}  // namespace pointing::direction
