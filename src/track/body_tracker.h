// BodyTracker (paper section 3): automatic face and hand detection to (re)start, then three 3D
// particle filters (head, left hand, right hand) with repulsion, a similarity check that sends a
// failing part back to detection, shoulders estimated from the face and the person region, and
// the elbows of raised arms from the depth around them (track/elbow.h).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "dataset/types.h"
#include "detect/camera.h"
#include "detect/depth.h"
#include "detect/face.h"
#include "detect/hands.h"
#include "detect/person.h"
#include "detect/skin.h"
#include "track/elbow.h"
#include "track/particle_filter.h"
#include "track/torso.h"

namespace pointing::track {

/// One frame in: rectified left/right (stereo) or colour + registered depth (RGB-D).
struct FrameInput {
  std::int64_t frame = 0;
  double time_s = 0.0;
  cv::Mat left;      ///< CV_8UC3 BGR, rectified
  cv::Mat right;     ///< rectified right image (CV_8UC3 or CV_8UC1); empty for RGB-D
  cv::Mat depth_mm;  ///< RGB-D only: CV_16UC1 millimetres registered to `left`, 0 = unknown
};

struct LikelihoodOptions {
  /// Each particle is scored on a grid x grid sample of the window it projects to.
  int grid = 6;
  /// Window half-sizes: the part's radius at the particle's depth, metres.
  double face_radius_m = 0.07;
  double hand_radius_m = 0.045;
  /// Depth consistency: Gaussian of (measured - particle depth), sigma depth_sigma_m (metres)
  /// in the particle weights. The confidence tests (min_confidence: a tracked part's estimate, a
  /// re-detected blob's centre) use the larger of it and the stereo noise at the part's depth,
  /// z^2 disparity_sigma_px / (f b) (pixels; 0 = depth_sigma_m alone). 0.27 px is the median
  /// robust spread (1.4826 MAD) of StereoBM's per-pixel disparities inside the hand blobs of
  /// rendered 320x240 takes; it exceeds 5 cm beyond 2.6 m at 320x240 (f b = 36 px m), beyond
  /// 3.7 m at 640x480.
  double depth_sigma_m = 0.05;
  double disparity_sigma_px = 0.27;
  /// Factor of a skin sample whose depth is unknown (textureless skin, NaN, 0).
  double missing_depth_factor = 0.2;
  /// Depths measured around the particles: from the nearest particle minus near to the farthest
  /// plus far, metres. The far margin lets a skin-coloured background show its own depth (and
  /// fail the consistency test) instead of a forced match in the particles' range: a wooden
  /// floor behind a hanging hand at 3 m is seen 1.5-3 m further away.
  double depth_search_near_m = 0.5;
  double depth_search_far_m = 3.0;
  /// Floor added to every likelihood so that a filter never degenerates to all-zero weights.
  double floor = 1e-4;
};

struct RepulsionOptions {
  bool enabled = true;
  /// Exclusion radius around each part's predicted position, metres: particles of one tracker
  /// inside another's sphere lie in the overlap and are removed (paper, after Hayashi et al.).
  /// Trackers that already coincide are not parted that way: a hand whose estimate lies within
  /// face_radius_m of the face's, or the hand named for the other side when the two hands lie
  /// within hand_radius_m of each other, is given up and looked for again.
  double face_radius_m = 0.10;
  double hand_radius_m = 0.06;
};

struct SimilarityOptions {
  /// Similarity = (size ratio of the skin area in the part's window, adjacent frames) x
  /// (Bhattacharyya coefficient of the window's colour distributions). Below -> failure.
  double min_similarity = 0.35;
  /// A part whose likelihood at the estimate is below this is lost too.
  double min_confidence = 0.12;
  /// A hand at least HandRedetectionOptions::front_of_face_m nearer the camera than the tracked
  /// face needs only min_confidence x this (its depth already tells it from the body and the
  /// background): raised hands score 0.09-0.12 at their blob centres on the JPEG sample at
  /// 320x240, as its hanging hands and the floor between the legs do, and its small cross-body
  /// pointing hand 0.03 at an estimate 2 cm from its truth (skin scores 5-75 of 255 where its
  /// depth is right). 1 = the same bar. 0.25 since the eleventh session (docs/tracking.md).
  double raised_confidence_factor = 0.25;
  /// Consecutive failing frames before the part is given up and re-detected.
  int failure_frames = 2;
};

struct ShoulderOptions {
  /// The shoulder line below the tracked face centre that the tracker's regions hang from
  /// (metres, along the image's down axis): the reach gates of hand detection, the row where the
  /// mask gives the shoulders' breadth, the top of the torso band.
  double drop_m = 0.24;
  /// The reported shoulder joint centres (BodyState, tracks.csv) and the elbows' root below the
  /// tracked face centre, metres. Drillis and Contini put the shoulder 0.118 H below the eyes
  /// (0.21 m at 1.75 m); the simulator's true joints are 0.170 m below its face centre, and our
  /// tracked face sits 1-2 cm above that (docs/simulation.md). With drop_m the reported joints
  /// were 5.7 cm too low on the 12 rendered takes (docs/tracking.md "Torso turn").
  double joint_drop_m = 0.185;
  /// Half the distance between the shoulder joint centres when the person region does not give
  /// it, metres (biacromial breadth ~0.39 m).
  double half_width_m = 0.18;
  double min_half_width_m = 0.14;
  double max_half_width_m = 0.23;
  /// Joint centres lie behind the visible face surface, metres.
  double depth_offset_m = 0.08;
};

/// Re-detection of a lost hand (paper 3.1 restricted to the lost part, inside the person region):
/// which skin blobs may be a hand, and which of them a lost hand takes.
struct HandRedetectionOptions {
  /// The head's own skin is not searched: an ellipse of these half-axes centred face_drop_m below
  /// the tracked face (the face with its sides, the chin and the neck), metres. A hand raised
  /// beside the face lies outside it and is kept, even when its blob touches the face's.
  double face_half_width_m = 0.09;
  double face_half_height_m = 0.16;
  double face_drop_m = 0.04;
  /// A hand lies within this distance of its estimated shoulder: the reach of shoulder to hand
  /// centroid (upper arm + forearm + half the hand = 0.386 H after Drillis and Contini, 0.75 m
  /// at H = 1.95 m) plus the error of a shoulder placed from the face, metres.
  double max_reach_m = 0.9;
  /// A tracked hand farther than this from both shoulders is lost and looked for again: on
  /// skin-coloured background without measured depth a filter's likelihood (skin x 0.2) stays
  /// above the bar while it wanders off. Metres; 0 = never.
  double max_tracked_reach_m = 1.3;
  /// Hands are in front of or beside the body: a blob whose measured depth lies more than this
  /// behind the face is background seen past the body (floor, wall), metres.
  double max_behind_face_m = 0.4;
  /// Continuity: a hand lost k frames ago takes the blob with the highest
  /// area x exp(-d^2 / (2 s^2)), d = distance from where the hand is predicted now (last estimate
  /// plus its last velocity, for at most `memory_frames`), s = continuity_sigma_m +
  /// k * continuity_growth_m; metres.
  double continuity_sigma_m = 0.15;
  double continuity_growth_m = 0.05;
  /// Gate of the continuity test, in s: a blob further than this from the prediction is scored
  /// as if the hand had no memory (the side rule below), so a lost hand does not jump to any
  /// skin blob of the person (3 s: ~97 % of a 3D Gaussian's mass); <= 0 = no gate.
  double memory_gate_sigmas = 3.0;
  /// A hand lost longer than this has no memory left: the paper's rule (largest blobs, left or
  /// right by their side of the face), frames.
  int memory_frames = 10;
  /// A hand re-detected 1-3 frames after its last good or detected position starts with the
  /// velocity between the two unless that is faster than this (a jump from a blob that was no
  /// hand), then with the face's, m/s (a hand moves up to ~1.5-2 m/s in Move_To).
  double max_hand_speed_mps = 2.5;
  /// A hand re-detected while the face is tracked is reported from its confirm_frames-th tracked
  /// frame on (0 = already in the frame of its detection): a blob that is no hand is usually
  /// lost in the next frame. Hands of a full detection are reported at once.
  int confirm_frames = 1;
  /// A hand without memory weighs a blob on its own side of the face (the paper's left/right
  /// rule) by own_side_prior and one on the other side by other_side_prior (0: a hand is not
  /// guessed on the other side, it stays not observed); a blob less than min_side_m from the
  /// face's vertical line along the person's left-right axis is not taken at all (m).
  double own_side_prior = 0.5;
  double other_side_prior = 0.0;
  double min_side_m = 0.08;
  /// Crossing hands: a hand lost within this distance of the other (tracked, or lost at most
  /// memory_frames ago; or two tracked hands within half of it) may come back as the other one.
  /// A hand lost longer ago is nowhere in particular and makes no ambiguity. Both are then not
  /// reported until each rests on its own side again (at most front_of_face_m in front of the
  /// face, min_side_m off its vertical line), where the side rule tells them apart (swapping the
  /// two tracks if needed); metres, <= 0 = off.
  double ambiguity_distance_m = 0.3;
  /// Ambiguous hands are also told apart, without a swap, when one rests on its own side, having
  /// stayed tracked within this distance of where it was when the ambiguity began, and the other
  /// is raised in front of the face at least ambiguity_distance_m from it (a hand pointing across
  /// the body beside one hanging still): the still hand cannot have taken the other's place.
  /// Metres; <= 0 = off (then a raised hand keeps both unreported until it rests).
  double steady_hand_m = 0.1;
  /// A hand this much nearer the camera than the face is raised or crossed, not resting, metres
  /// (resting hands -0.12-0.09 m on rendered 320x240 takes, p5-p95; crossed arms ~0.2 m).
  double front_of_face_m = 0.15;
  /// Ambiguous hands are also told apart by a raised hand (front_of_face_m in front of the face)
  /// at least this far to one side of the face, along the person's left-right axis: the other
  /// hand reaching across the body does not get that far (none of the tracked hands of the 12
  /// rendered takes of other people did, tracker seed 1; docs/tracking.md). Metres; <= 0 = off.
  double raised_side_m = 0.4;
  /// Hands that rest (not front_of_face_m in front of the face) at least min_side_m on the wrong
  /// side of the face for this many frames in a row are swapped: both, the left one on the
  /// person's right and the right one on the left, or one while the other is lost without
  /// memory (the paper's side rule would name a lone blob there the same way). A wrong start (two
  /// blobs, one of them no hand) or an exchange the ambiguity did not catch. Frames; <= 0 = off
  /// (docs/tracking.md, "Hands resting on the wrong sides").
  int wrong_side_frames = 2;
  /// A lost hand takes a blob front_of_face_m or more in front of the face whatever its side
  /// (pointing across the body) or memory (a hand raised in 2-3 frames leaves its memory where it
  /// hung) when the other hand is tracked resting on its own side, at least ambiguity_distance_m
  /// from the blob (then the blob cannot be the other hand). false = the paper's side rule only.
  bool raised_hand_any_side = true;
  /// A face lost less than person_memory_frames ago is re-detected only in person candidates
  /// within person_gate_m + frames x person_gate_growth_m of where it was (horizontal distance
  /// from the candidate's box and depth difference), metres; a person who walked out of the view
  /// is not replaced by the furniture behind.
  /// Restrict hand detection to the person's depth component (paper: skin pixels "in the human
  /// region"), from the last full detection or refreshed: while a hand is lost the component is
  /// segmented again when it is mask_refresh_frames frames old (coarse depth and persons, ~4 ms).
  bool use_person_mask = true;
  int mask_refresh_frames = 5;
  int person_memory_frames = 30;
  double person_gate_m = 0.6;
  double person_gate_growth_m = 0.1;
  /// Algorithm 1's N = 0 rule (no cascade face, the upper-most part of the region): the guessed
  /// box must have at least this share of generically skin-coloured pixels (detect::
  /// GenericSkinShare), else the candidate has no face.
  double fallback_min_skin_share = 0.25;
  /// A guessed face (the N = 0 rule) more than this nearer the camera than the person's depth
  /// (PersonRegion::depth_m) is a hand raised in front of the face, the upper-most skin of the
  /// person while the face is hidden (0.46 m nearer than the head on a rendered take); a face
  /// lies about 0.1 m in front of the trunk. Metres; <= 0 = off. A cascade face is not checked.
  double fallback_face_front_m = 0.25;
  /// A guessed face (the N = 0 rule) does not refit a skin model fitted on a cascade face: the
  /// guessed box is the top of the person's region, whose wall beside the head pulled the model
  /// of a dark face from luma 34 to 87 on a rendered take (docs/tracking.md, "A guessed face
  /// keeps the cascade's skin model"). The first model may still come from a guess, and a guess
  /// refits a model that came from a guess. false: every face refits.
  bool fallback_keeps_cascade_skin = true;
  /// Which side of the body a blob is on, for a hand without memory: along the person's
  /// left-right axis. It is the paper's rule (image right of the face = the person's left, for a
  /// person facing the camera) unless the face moves across the view faster than
  /// walking_speed_mps (its velocity smoothed over heading_smoothing_s): a person walking across
  /// faces where they walk and shows one side, so a hand's side is told by its depth, not by its
  /// image column. m/s, s.
  double walking_speed_mps = 0.3;
  double heading_smoothing_s = 0.3;
};

struct BodyTrackerOptions {
  detect::DepthOptions depth;
  detect::PersonSegmenterOptions person;
  detect::FaceDetectorOptions face;
  detect::SkinModelOptions skin;
  detect::HandDetectorOptions hands;
  ParticleFilterOptions face_filter;
  ParticleFilterOptions hand_filter;
  LikelihoodOptions likelihood;
  RepulsionOptions repulsion;
  SimilarityOptions similarity;
  ShoulderOptions shoulders;
  /// Elbows of the reported hands from the depth around their arms (track/elbow.h).
  ElbowOptions elbows;
  /// The shoulders turn with the chest, from its depth (track/torso.h).
  TorsoOptions torso;
  /// The filters' diffusion sigmas are per frame at this rate; frames further apart diffuse
  /// sqrt(dt * rate) times more (a random walk), at most max_diffusion_scale times, frames/s.
  double reference_fps = 30.0;
  double max_diffusion_scale = 3.0;
  HandRedetectionOptions redetection;
  /// While a hand is lost, hand detection runs every this many frames (1 = every frame).
  int hand_redetect_interval = 1;
  /// Seed of all three filters (each derives its own stream).
  std::uint64_t seed = 1;
};

enum class PartStatus {
  kNotObserved,  ///< no estimate this frame
  kDetected,     ///< (re)started from detection this frame
  kTracked,      ///< particle filter estimate
};
std::string_view ToString(PartStatus status);

struct PartState {
  PartStatus status = PartStatus::kNotObserved;
  Eigen::Vector3d p_camera = Eigen::Vector3d::Zero();  ///< metres, left camera frame
  double confidence = 0.0;                             ///< likelihood at the estimate, 0..1
  bool observed() const { return status != PartStatus::kNotObserved; }
};

struct BodyState {
  std::int64_t frame = 0;
  double time_s = 0.0;
  PartState head, left_hand, right_hand;
  std::optional<Eigen::Vector3d> left_shoulder, right_shoulder;
  /// Of a reported hand with its shoulder (ElbowOptions), metres, camera frame.
  std::optional<Eigen::Vector3d> left_elbow, right_elbow;
  std::optional<cv::Rect> person_box;  ///< full-resolution pixels
  bool detection_ran = false;          ///< full (person + face) detection ran this frame
  bool hand_detection_ran = false;
  int person_candidates = 0;  ///< when detection ran
};

/// The tracker's output as a tracks.csv row (shoulders and elbows filled when estimated).
dataset::TrackRow ToTrackRow(const BodyState& state);

struct BodyTrackerSummary {
  std::int64_t frames = 0;
  std::int64_t full_detections = 0;
  std::int64_t hand_detections = 0;
  std::int64_t face_viola_jones = 0;     ///< detections where the cascade found the face
  std::int64_t face_fallback = 0;        ///< Algorithm 1's N = 0 rule
  std::int64_t failures = 0;             ///< parts given up by the similarity check
  std::int64_t rejected_detections = 0;  ///< hand blobs whose centre scored below min_confidence
  std::int64_t person_refreshes = 0;     ///< person components segmented again for a lost hand
  std::int64_t removed_particles = 0;    ///< by repulsion
  std::int64_t ambiguities = 0;          ///< times the hands' identities became ambiguous
  std::int64_t identity_swaps = 0;       ///< hand tracks swapped (an ambiguity, wrong_side_frames)
  std::array<std::int64_t, 3> observed_frames{};  ///< head, left hand, right hand
  std::string BriefReport() const;
};

class BodyTracker {
 public:
  /// @throws std::invalid_argument on invalid options or camera; pointing::FileError if the
  /// face cascade cannot be loaded.
  BodyTracker(const detect::StereoCamera& camera, const BodyTrackerOptions& options = {});
  ~BodyTracker();

  /// Processes one frame. Per-frame failures (no person, lost parts, missing depth) are
  /// reported in the state, never thrown.
  /// @throws std::invalid_argument if the images do not match the camera.
  BodyState Process(const FrameInput& input);

  /// Forgets every track; the next frame starts with detection.
  void Reset();

  const BodyTrackerSummary& summary() const { return summary_; }
  const BodyTrackerOptions& options() const { return options_; }
  const detect::StereoCamera& camera() const { return camera_; }
  /// The skin model in use (std::nullopt before the first face).
  const std::optional<detect::SkinModel>& skin_model() const;

 private:
  struct Impl;
  detect::StereoCamera camera_;
  BodyTrackerOptions options_;
  BodyTrackerSummary summary_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pointing::track
