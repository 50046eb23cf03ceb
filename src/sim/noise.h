// What a stereo face/hand tracker reports instead of the truth, at the camera's resolution.
//
// The model is physical, in the image: each part's image position gets ~1 px of jitter and its
// disparity 0.25-0.5 px, so depth error grows as z^2 sigma_d / (f b); the errors are partly
// white and partly slow (a particle filter smooths); parts drop out now and then and leave the
// image; the blobs' centroids and depths are offset the way our image tracker's are (the hand's
// towards the fingertips and nearer, the face's up and deeper: TrackingNoiseOptions); and when a
// hand covers the face in the image (pointing near 80-100 deg) the two blobs merge: stereo
// matching mixes their depths and the trackers' repulsion pushes the estimates apart.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>

#include "dataset/types.h"
#include "sim/person.h"
#include "sim/random.h"
#include "sim/world.h"

namespace pointing::sim {

struct TrackingNoiseOptions {
  double disparity_sigma_px = 0.4;  ///< issue 3: 0.25-0.5 px sub-pixel stereo matching error
  double lateral_sigma_px = 1.0;    ///< issue 3: about a pixel of image jitter
  double slow_fraction = 0.6;       ///< share of the variance that is slow (filter lag/drift)
  double correlation_time_s = 0.3;  ///< time constant of the slow part, seconds
  double dropout_rate_hz = 0.05;    ///< per part: tracking lost this often ...
  double min_dropout_s = 0.1;       ///< ... for this long
  double max_dropout_s = 0.8;
  double image_margin_px = 2.0;  ///< a part this close to the border is not observed
  double face_radius_m = 0.085;  ///< image disc of the face blob (half the face height)
  double hand_radius_m = 0.055;  ///< image disc of a hand blob
  /// Merged blobs: fraction of the disparity difference taken over at full overlap (a
  /// matching window that straddles hand and face finds a disparity between the two).
  double merge_depth_pull = 0.5;
  double merge_noise_gain = 2.0;    ///< disparity sigma multiplied by (1 + gain * overlap)
  double repulsion_fraction = 0.5;  ///< estimates pushed apart by this fraction of the hand radius
  /// Systematic offsets of what the image tracker reports, per subject uniform in [min, max],
  /// metres. Calibrated to `pointing-robot`'s own tracker on the rendered takes of the 12 default
  /// subjects (`pointing-sim --subjects 12 --seed 1 --render`, tracker seed 1): uniform with the
  /// mean and spread of the per-subject medians of (tracked - true), docs/simulation.md
  /// "Tracking noise". The hand's skin blob reaches the fingers, its centroid lies beyond the
  /// hand's centre: along the hand (wrist -> fingertip), + = towards the fingertips (measured
  /// 2.3 +- 0.2 cm).
  double min_hand_blob_offset_m = 0.019;
  double max_hand_blob_offset_m = 0.027;
  /// Stereo sees a hand's near surface: the depth is short of the centre, along the line of
  /// sight towards the camera (measured 3.1 +- 1.0 cm).
  double min_hand_surface_offset_m = 0.013;
  double max_hand_surface_offset_m = 0.049;
  /// The face box's centre against the visible face's: along the head's up, + = towards the
  /// crown (measured 1.1 +- 0.7 cm).
  double min_face_blob_offset_m = 0.0;
  double max_face_blob_offset_m = 0.023;
  /// The face's depth lies beyond its visible centre (cheeks, hair): along the line of sight,
  /// away from the camera (measured 1.9 +- 0.7 cm).
  double min_face_depth_offset_m = 0.006;
  double max_face_depth_offset_m = 0.031;
  double joint_sigma_m = 0.03;       ///< --joints: skeleton-tracker joint noise per axis
  double joint_bias_sigma_m = 0.02;  ///< --joints: per-take joint bias per axis
  /// Time grid the noise is drawn on, Hz; 0 = the take's own frames (one draw per frame). A
  /// multiple of the frame rate makes takes of the same people at different rates see the same
  /// noise at the instants they share (30: a 10 frames/s take is its 30 frames/s twin's every
  /// third frame), so a frame-rate comparison measures the frame rate, not two noise draws
  /// (common random numbers). Same noise statistics per frame either way.
  double base_rate_hz = 0.0;
};

/// Observed positions for one frame (nullopt = not observed).
struct TrackedParts {
  dataset::OptionalPoint head, left_hand, right_hand;
  dataset::OptionalPoint left_shoulder, right_shoulder, left_elbow, right_elbow;
};

/// Per-take tracker noise. Owns its generator; frames must be fed in time order.
class TrackingNoise {
 public:
  TrackingNoise(const TrackingNoiseOptions& options, const StereoCameraModel& camera,
                const Subject& subject, std::uint64_t seed);
  /// The tracker's output for the true pose at time_s.
  /// @throws std::invalid_argument if base_rate_hz > 0 and time_s is not on its grid.
  TrackedParts Observe(const BodyPose& pose, double time_s);

 private:
  struct PartState {
    Eigen::Vector3d slow = Eigen::Vector3d::Zero();  // (u px, v px, d px)
    double dropout_until_s = -1;
    // base_rate_hz > 0: the latest grid step's slow and white parts in units of their sigma.
    Eigen::Vector3d slow_unit = Eigen::Vector3d::Zero();
    Eigen::Vector3d white_unit = Eigen::Vector3d::Zero();
  };
  /// Draws this frame's noise of one part (state.slow and *white: u px, v px, d px); sets
  /// *dropped for a tracking loss.
  void DrawPart(PartState& state, const Eigen::Vector3d& sigma, double dt, double time_s,
                Eigen::Vector3d* white, bool* dropped);
  /// base_rate_hz > 0: advances every part's noise over the grid steps up to time_s.
  void AdvanceGrid(double time_s);
  std::optional<Eigen::Vector3d> ObservePart(PartState& state, const Eigen::Vector3d& p_camera,
                                             const Eigen::Vector2d& push_px, double pull_disparity,
                                             double sigma_gain, double dt, double time_s);
  Eigen::Vector3d NoisyJoint(const Eigen::Vector3d& p, int index);

  TrackingNoiseOptions options_;
  StereoCameraModel camera_;
  Rng rng_;
  std::array<PartState, 3> parts_;    // head, left hand, right hand
  double hand_blob_offset_m_ = 0;     ///< towards the fingertips
  double hand_surface_offset_m_ = 0;  ///< towards the camera
  double face_blob_offset_m_ = 0;     ///< towards the crown
  double face_depth_offset_m_ = 0;    ///< away from the camera
  std::array<Eigen::Vector3d, 4> joint_bias_;
  std::array<Eigen::Vector3d, 4> joint_unit_{};  // base_rate_hz > 0: latest step's joint noise
  std::int64_t grid_step_ = -1;                  // base_rate_hz > 0: last step drawn
  double grid_time_s_ = 0;                       // its time
  double last_time_s_ = -1;
};

}  // namespace pointing::sim
