#include "track/body_tracker.h"

#include <spdlog/spdlog.h>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <span>
#include <sstream>
#include <string_view>

#include "common/check.h"

namespace pointing::track {
namespace {

constexpr int kHead = 0;
constexpr int kLeft = 1;
constexpr int kRight = 2;

struct Part {
  explicit Part(const ParticleFilterOptions& o) : filter(o) {}
  double radius_m = 0.05;     ///< likelihood window half-size
  double repulsion_m = 0.06;  ///< exclusion sphere
  ParticleFilter3D filter;
  bool tracked = false;
  int failing = 0;
  Eigen::Vector3d estimate = Eigen::Vector3d::Zero();
  Eigen::Vector3d predicted = Eigen::Vector3d::Zero();
  double confidence = 0.0;
  bool detected_now = false;
  int frames_tracked = 0;  ///< tracked frames since the last (re)detection
  // Observation of the frame around the particles.
  cv::Rect roi;
  cv::Mat scores;  ///< CV_8UC1 skin scores of roi (a view into scores_buffer)
  cv::Mat depth;   ///< CV_32FC1 metres of roi, NaN unknown (a view into depth_buffer)
  cv::Mat scores_buffer, depth_buffer;  ///< image-sized once: no allocation per frame
  // Similarity check memory.
  bool has_previous = false;
  double previous_fill = 0.0;
  detect::ChromaHistogram previous_histogram{};
  // Continuity memory: the last estimate that passed the similarity check, its velocity (metres
  // per frame) and the frames since then.
  bool has_memory = false;
  Eigen::Vector3d good_estimate = Eigen::Vector3d::Zero();
  Eigen::Vector3d good_velocity = Eigen::Vector3d::Zero();
  int frames_since_good = 0;
  // The last (re)detection, for the motion prior of a start in the frames after it.
  bool has_detection = false;
  Eigen::Vector3d detected_at = Eigen::Vector3d::Zero();
  int frames_since_detection = 0;
};

/// The hand detector uses the person segmenter's floor plane.
detect::HandDetectorOptions WithFloor(detect::HandDetectorOptions hands,
                                      const detect::PersonSegmenterOptions& person) {
  hands.remove_floor = person.remove_floor;
  hands.floor_point = person.floor_point;
  hands.floor_normal = person.floor_normal;
  return hands;
}

ParticleFilterOptions Seeded(ParticleFilterOptions o, std::uint64_t seed, int part) {
  o.seed = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(part) * 7919ull + 1ull;
  return o;
}

}  // namespace

std::string_view ToString(PartStatus status) {
  switch (status) {
    case PartStatus::kNotObserved:
      return "not_observed";
    case PartStatus::kDetected:
      return "detected";
    case PartStatus::kTracked:
      return "tracked";
  }
  return "unknown";
}

dataset::TrackRow ToTrackRow(const BodyState& state) {
  dataset::TrackRow row;
  row.frame = state.frame;
  row.time_s = state.time_s;
  if (state.head.observed()) row.head = state.head.p_camera;
  if (state.left_hand.observed()) row.left_hand = state.left_hand.p_camera;
  if (state.right_hand.observed()) row.right_hand = state.right_hand.p_camera;
  row.left_shoulder = state.left_shoulder;
  row.right_shoulder = state.right_shoulder;
  row.left_elbow = state.left_elbow;
  row.right_elbow = state.right_elbow;
  return row;
}

std::string BodyTrackerSummary::BriefReport() const {
  std::ostringstream out;
  out << "frames=" << frames << " detections full/hand=" << full_detections << "/"
      << hand_detections << " face VJ/fallback=" << face_viola_jones << "/" << face_fallback
      << " failures=" << failures << " ambiguities/identity swaps=" << ambiguities << "/"
      << identity_swaps << " observed head/left/right=" << observed_frames[0] << "/"
      << observed_frames[1] << "/" << observed_frames[2];
  return out.str();
}

struct BodyTracker::Impl {
  Impl(const detect::StereoCamera& camera, const BodyTrackerOptions& o)
      : depth(camera, o.depth),
        face(o.face),
        hands(WithFloor(o.hands, o.person)),
        persons(o.person),
        torso(o.torso),
        parts{Part(Seeded(o.face_filter, o.seed, 0)), Part(Seeded(o.hand_filter, o.seed, 1)),
              Part(Seeded(o.hand_filter, o.seed, 2))} {
    parts[kHead].radius_m = o.likelihood.face_radius_m;
    parts[kHead].repulsion_m = o.repulsion.face_radius_m;
    for (int i : {kLeft, kRight}) {
      parts[i].radius_m = o.likelihood.hand_radius_m;
      parts[i].repulsion_m = o.repulsion.hand_radius_m;
    }
    exclude.reserve(2);
    blobs.reserve(detect::HandDetector::kMaxBlobs);
    face_depths.reserve(static_cast<std::size_t>(camera.width) * camera.height);
  }

  detect::DepthProvider depth;
  detect::FaceDetector face;
  detect::HandDetector hands;
  detect::PersonSegmenter persons;
  std::optional<detect::SkinModel> skin;
  bool skin_from_cascade = false;  // `skin` was last fitted on a Viola-Jones face
  TorsoEstimator torso;
  // Each hand (left, right) was raised when last observed: a raised hand that is lost may
  // still be in front of the trunk (track/torso.h, max_hold_s).
  std::array<bool, 2> hand_raised{false, false};
  std::array<Part, 3> parts;
  // The person region at the last full detection, and where the face was then.
  bool have_person = false;
  cv::Rect person_box;
  cv::Mat person_mask;
  double person_depth_m = 0.0;
  Eigen::Vector2d face_px_at_detection = Eigen::Vector2d::Zero();
  double shoulder_half_width_m = 0.18;
  int frames_since_hand_detection = 0;
  int frames_since_mask = 0;
  std::optional<double> last_time_s;
  // The face's velocity smoothed over redetection.heading_smoothing_s, m/s (zero after a full
  // detection): tells a person walking across the view.
  Eigen::Vector3d face_velocity_mps = Eigen::Vector3d::Zero();
  // Which hand is which is unknown: a hand was lost near the other (hands crossing in front of
  // the body). Hands are not reported until they rest on their own sides again.
  bool hands_ambiguous = false;
  int wrong_side_frames = 0;  ///< frames in a row the hands rested on the wrong sides
  // Per hand, since the ambiguity began: tracked on every frame and within
  // redetection.steady_hand_m of where it was then (`ambiguity_anchor`).
  std::array<bool, 3> steady_since_ambiguity{};
  std::array<Eigen::Vector3d, 3> ambiguity_anchor{};
  cv::Mat gray;
  // Per-frame storage, reserved once (no allocation per frame).
  std::vector<cv::Rect> exclude;        ///< hand detection's excluded windows
  std::vector<detect::HandBlob> blobs;  ///< hand detection's candidates
  std::vector<float> face_depths;       ///< the face box's measured depths
  cv::Mat coarse;                       ///< view of the depth provider's coarse depth
};

BodyTracker::BodyTracker(const detect::StereoCamera& camera, const BodyTrackerOptions& options)
    : camera_(camera), options_(options) {
  POINTING_CHECK(camera.IsValid(), "BodyTracker needs a valid camera");
  POINTING_CHECK(options.likelihood.grid >= 2 && options.likelihood.grid <= 16,
                 "LikelihoodOptions::grid must be in 2..16");
  POINTING_CHECK(options.likelihood.depth_sigma_m > 0.0,
                 "LikelihoodOptions::depth_sigma_m must be > 0");
  POINTING_CHECK(options.likelihood.disparity_sigma_px >= 0.0,
                 "LikelihoodOptions::disparity_sigma_px must be >= 0");
  POINTING_CHECK(options.similarity.failure_frames >= 1,
                 "SimilarityOptions::failure_frames must be >= 1");
  POINTING_CHECK(options.hand_redetect_interval >= 1, "hand_redetect_interval must be >= 1");
  POINTING_CHECK(std::isfinite(options.redetection.ambiguity_distance_m),
                 "HandRedetectionOptions::ambiguity_distance_m must be finite");
  POINTING_CHECK(options.redetection.front_of_face_m > 0.0,
                 "HandRedetectionOptions::front_of_face_m must be > 0");
  POINTING_CHECK(options.similarity.raised_confidence_factor > 0.0 &&
                     options.similarity.raised_confidence_factor <= 1.0,
                 "SimilarityOptions::raised_confidence_factor must be in (0, 1]");
  POINTING_CHECK(options.redetection.confirm_frames >= 0,
                 "redetection.confirm_frames must be >= 0");
  POINTING_CHECK(options.redetection.max_tracked_reach_m >= 0.0,
                 "redetection.max_tracked_reach_m must be >= 0");
  std::string why;
  POINTING_CHECK(options.skin.IsValid(&why), "SkinModelOptions: " + why);
  POINTING_CHECK(options.elbows.IsValid(&why), "ElbowOptions: " + why);
  POINTING_CHECK(options.torso.IsValid(&why), "TorsoOptions: " + why);
  impl_ = std::make_unique<Impl>(camera, options);
}

BodyTracker::~BodyTracker() = default;

const std::optional<detect::SkinModel>& BodyTracker::skin_model() const { return impl_->skin; }

void BodyTracker::Reset() {
  for (auto& p : impl_->parts) {
    p.tracked = false;
    p.failing = 0;
    p.has_previous = false;
    p.has_memory = false;
    p.has_detection = false;
  }
  impl_->have_person = false;
  impl_->hands_ambiguous = false;
  impl_->wrong_side_frames = 0;
  impl_->skin.reset();
  impl_->skin_from_cascade = false;
}

namespace {

/// Shoulders (left, right) placed from the face (paper: "using the face"), drop_m below it
/// (ShoulderOptions::drop_m for the regions, joint_drop_m for the reported joints), the pair
/// turned by the trunk's yaw_rad (0 = square to the camera's axis; track/torso.h).
std::pair<Eigen::Vector3d, Eigen::Vector3d> Shoulders(const Eigen::Vector3d& face, double drop_m,
                                                      const ShoulderOptions& o, double half_width_m,
                                                      bool faces_camera, double yaw_rad = 0.0) {
  const Eigen::Vector3d centre = face + Eigen::Vector3d(0.0, drop_m, o.depth_offset_m);
  return TurnedShoulders(centre, yaw_rad, half_width_m, faces_camera);
}

/// p is farther than reach_m from both shoulders of the pair: no hand can be there.
bool BeyondReachOfBoth(const Eigen::Vector3d& p,
                       const std::pair<Eigen::Vector3d, Eigen::Vector3d>& shoulders,
                       double reach_m) {
  return (p - shoulders.first).norm() > reach_m && (p - shoulders.second).norm() > reach_m;
}

/// The person's left, a horizontal unit vector in the camera frame: facing the camera centre
/// (the paper's side rule), or facing where they walk while the face moves across the view.
Eigen::Vector3d PersonLeft(const Eigen::Vector3d& face, const Eigen::Vector3d& velocity_mps,
                           const HandRedetectionOptions& o, bool faces_camera) {
  Eigen::Vector3d ray(face.x(), 0.0, face.z());
  ray = ray.norm() > 1e-6 ? ray.normalized() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d v(velocity_mps.x(), 0.0, velocity_mps.z());
  const double radial = v.dot(ray);
  const double lateral = (v - radial * ray).norm();
  // Facing f (horizontal): left = up x f = (-f_z, 0, f_x) with up = -y.
  if (v.norm() > o.walking_speed_mps && lateral > std::abs(radial)) {
    const Eigen::Vector3d f = v.normalized();
    return Eigen::Vector3d(-f.z(), 0.0, f.x());
  }
  const Eigen::Vector3d left(ray.z(), 0.0, -ray.x());
  return faces_camera ? left : Eigen::Vector3d(-left);
}

/// A hand lost at most memory_frames ago still remembers where it was.
bool Remembers(const Part& p, const HandRedetectionOptions& o) {
  return p.has_memory && p.frames_since_good <= o.memory_frames;
}

/// A hand lost with no memory left: the paper's side rule would name a blob for it afresh.
bool Forgotten(const Part& p, const HandRedetectionOptions& o) {
  return !p.tracked && !Remembers(p, o);
}

/// p is at least front_of_face_m nearer the camera than the face: a raised or crossed hand.
bool InFrontOfFace(const Eigen::Vector3d& face, const Eigen::Vector3d& p,
                   const HandRedetectionOptions& o) {
  return face.z() - p.z() >= o.front_of_face_m;
}

/// +1 (-1): the tracked, not failing hand lies at least margin_m on the person's left (right) of
/// the face's vertical line, raised (in front of the face) or not as asked; 0 otherwise.
int SideOfFace(const Part& p, const Eigen::Vector3d& face, const Eigen::Vector3d& person_left,
               const HandRedetectionOptions& o, bool raised, double margin_m) {
  if (!p.tracked || p.failing > 0 || InFrontOfFace(face, p.estimate, o) != raised) return 0;
  const double along = person_left.dot(p.estimate - face);
  return along >= margin_m ? 1 : (along <= -margin_m ? -1 : 0);
}

/// The side of a resting hand (not in front of the face), min_side_m off the face's line.
int RestSide(const Part& p, const Eigen::Vector3d& face, const Eigen::Vector3d& person_left,
             const HandRedetectionOptions& o) {
  return SideOfFace(p, face, person_left, o, false, o.min_side_m);
}

/// Window of a part at p_camera, pixels.
cv::Rect WindowOf(const detect::StereoCamera& camera, const Eigen::Vector3d& p, double radius_m) {
  const Eigen::Vector2d uv = camera.Project(p);
  const double h = camera.Pixels(radius_m, p.z());
  return cv::Rect(
      cv::Point(static_cast<int>(std::floor(uv.x() - h)), static_cast<int>(std::floor(uv.y() - h))),
      cv::Point(static_cast<int>(std::ceil(uv.x() + h)) + 1,
                static_cast<int>(std::ceil(uv.y() + h)) + 1));
}

/// Skin scores and depth of the pixels around a part's particles.
void Observe(const detect::StereoCamera& camera, const LikelihoodOptions& o,
             const detect::SkinModel& skin, const cv::Mat& bgr, detect::DepthProvider* depth,
             Part* part) {
  double u0 = std::numeric_limits<double>::max(), v0 = u0, u1 = -u0, v1 = -u0;
  double z0 = std::numeric_limits<double>::max(), z1 = 0.0;
  for (const auto& p : part->filter.particles()) {
    if (p.z() < 0.2) continue;
    const Eigen::Vector2d uv = camera.Project(p);
    const double h = camera.Pixels(part->radius_m, p.z());
    u0 = std::min(u0, uv.x() - h), u1 = std::max(u1, uv.x() + h);
    v0 = std::min(v0, uv.y() - h), v1 = std::max(v1, uv.y() + h);
    z0 = std::min(z0, p.z()), z1 = std::max(z1, p.z());
  }
  if (z1 <= 0.0) {
    part->roi = cv::Rect();
    return;
  }
  // A scattered cloud is capped at 4 window sizes around the prediction.
  const Eigen::Vector2d c = camera.Project(part->predicted);
  const double cap = 4.0 * camera.Pixels(part->radius_m, std::max(0.3, part->predicted.z()));
  u0 = std::max(u0, c.x() - cap), u1 = std::min(u1, c.x() + cap);
  v0 = std::max(v0, c.y() - cap), v1 = std::min(v1, c.y() + cap);
  const cv::Rect wanted(
      cv::Point(static_cast<int>(std::floor(u0)), static_cast<int>(std::floor(v0))),
      cv::Point(static_cast<int>(std::ceil(u1)) + 1, static_cast<int>(std::ceil(v1)) + 1));
  const cv::Rect clipped = wanted & cv::Rect(0, 0, camera.width, camera.height);
  if (clipped.empty()) {
    part->roi = cv::Rect();
    return;
  }
  if (part->scores_buffer.empty()) {
    part->scores_buffer.create(camera.height, camera.width, CV_8UC1);
    part->depth_buffer.create(camera.height, camera.width, CV_32FC1);
  }
  const cv::Rect local(0, 0, clipped.width, clipped.height);
  part->scores = part->scores_buffer(local);
  part->depth = part->depth_buffer(local);
  part->roi = skin.Classify(bgr, clipped, &part->scores);
  cv::Mat z;
  depth->Roi(part->roi, z0 - o.depth_search_near_m, z1 + o.depth_search_far_m, &z);
  z.copyTo(part->depth);
}

/// Likelihood of a part at p_camera: mean over a grid in its window of skin score x depth
/// consistency (paper: skin colour observation, depth difference in the observation). With
/// `stereo_noise` the depth sigma is at least the stereo noise at p_camera's depth (the
/// confidence tests), else depth_sigma_m (the particle weights, which must tell depths apart).
double Likelihood(const detect::StereoCamera& camera, const LikelihoodOptions& o, const Part& part,
                  const Eigen::Vector3d& p, bool stereo_noise = false) {
  if (part.roi.empty() || p.z() < 0.2) return 0.0;
  const Eigen::Vector2d uv = camera.Project(p);
  const double h = camera.Pixels(part.radius_m, p.z());
  // Stereo depth noise grows with z^2: sigma_z = z^2 sigma_d / (f b).
  const double stereo_sigma_m =
      stereo_noise && camera.baseline_m > 0.0
          ? p.z() * p.z() * o.disparity_sigma_px / (camera.focal_px * camera.baseline_m)
          : 0.0;
  const double sigma_m = std::max(o.depth_sigma_m, stereo_sigma_m);
  const double inv_two_sigma2 = 1.0 / (2.0 * sigma_m * sigma_m);
  const int g = o.grid;
  double sum = 0.0;
  for (int i = 0; i < g; ++i) {
    const int v =
        static_cast<int>(std::floor(uv.y() + h * ((2.0 * i + 1.0) / g - 1.0))) - part.roi.y;
    if (v < 0 || v >= part.roi.height) continue;
    const auto* s_row = part.scores.ptr<std::uint8_t>(v);
    const float* z_row = part.depth.ptr<float>(v);
    for (int j = 0; j < g; ++j) {
      const int u =
          static_cast<int>(std::floor(uv.x() + h * ((2.0 * j + 1.0) / g - 1.0))) - part.roi.x;
      if (u < 0 || u >= part.roi.width || s_row[u] == 0) continue;
      const float z = z_row[u];
      const double dz = z - p.z();
      const double k =
          std::isfinite(z) ? std::exp(-dz * dz * inv_two_sigma2) : o.missing_depth_factor;
      sum += s_row[u] * (1.0 / 255.0) * k;
    }
  }
  return sum / (g * g);
}

/// Share of skin pixels of a window inside the part's observation.
double Fill(const Part& part, const cv::Rect& window, std::uint8_t threshold) {
  const cv::Rect w = window & part.roi;
  if (window.area() <= 0) return 0.0;
  int n = 0;
  for (int r = w.y; r < w.br().y; ++r) {
    const auto* s = part.scores.ptr<std::uint8_t>(r - part.roi.y);
    for (int c = w.x; c < w.br().x; ++c) n += s[c - part.roi.x] >= threshold;
  }
  return static_cast<double>(n) / window.area();
}

}  // namespace

BodyState BodyTracker::Process(const FrameInput& input) {
  POINTING_CHECK(input.left.type() == CV_8UC3,
                 "BodyTracker::Process needs a CV_8UC3 BGR left image");
  POINTING_CHECK(input.left.cols == camera_.width && input.left.rows == camera_.height,
                 "BodyTracker::Process: image size differs from the camera's");
  Impl& m = *impl_;
  if (!input.depth_mm.empty()) {
    m.depth.SetDepthImage(input.depth_mm);
  } else {
    m.depth.SetStereo(input.left, input.right);
  }
  BodyState state;
  state.frame = input.frame;
  state.time_s = input.time_s;
  ++summary_.frames;
  const double frame_dt_s = m.last_time_s && input.time_s > *m.last_time_s
                                ? input.time_s - *m.last_time_s
                                : 1.0 / options_.reference_fps;
  for (auto& p : m.parts) {
    p.detected_now = false;
    ++p.frames_since_good;
    ++p.frames_since_detection;
  }

  const auto& lo = options_.likelihood;
  // The confidence a part needs (SimilarityOptions): a hand well in front of the tracked face is
  // told from the body and the background by its depth, and needs less skin colour.
  const auto MinConfidence = [&](int index, const Eigen::Vector3d& p) {
    const auto& so = options_.similarity;
    const bool raised = index != kHead && m.parts[kHead].tracked &&
                        InFrontOfFace(m.parts[kHead].estimate, p, options_.redetection);
    return raised ? so.min_confidence * so.raised_confidence_factor : so.min_confidence;
  };
  const auto init_part = [&](int index, const Eigen::Vector3d& p, bool depth_measured) {
    Part& part = m.parts[index];
    // Motion prior of a re-detected hand: from its track when it was lost a moment ago, else the
    // face's (a walking person carries the hands along).
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
    if (index != kHead) {
      // The later of its last good estimate and its last detection.
      const bool detection_later =
          part.has_detection && part.frames_since_detection < part.frames_since_good;
      const Eigen::Vector3d& last = detection_later ? part.detected_at : part.good_estimate;
      const int frames = detection_later ? part.frames_since_detection : part.frames_since_good;
      const Eigen::Vector3d continued = (p - last) / std::max(1, frames);
      // A jump faster than a hand moves is no continuation (the last start was on something
      // else): the face's velocity instead.
      if ((part.has_memory || part.has_detection) && frames >= 1 && frames <= 3 &&
          continued.norm() <= options_.redetection.max_hand_speed_mps * frame_dt_s) {
        velocity = continued;
      } else if (m.parts[kHead].tracked) {
        velocity = m.parts[kHead].filter.velocity();
      }
    }
    part.filter.Initialize(p, 0.015, depth_measured ? 0.03 : 0.15, velocity);
    part.estimate = p;
    part.predicted = p;
    part.tracked = true;
    part.failing = 0;
    part.detected_now = true;
    Observe(camera_, lo, *m.skin, input.left, &m.depth, &part);
    part.confidence = Likelihood(camera_, lo, part, p, true);
    const cv::Rect w = WindowOf(camera_, p, part.radius_m);
    part.previous_fill = Fill(part, w, m.skin->threshold());
    part.previous_histogram = m.skin->Histogram(input.left, w);
    part.has_previous = true;
    // A hand's continuity memory is of tracked frames that passed the check, not of its
    // detection: a start on a blob that is no hand, lost at once, leaves it as it was.
    part.has_detection = true;
    part.detected_at = p;
    part.frames_since_detection = 0;
    if (index == kHead) {
      part.has_memory = true;
      part.good_estimate = p;
      part.good_velocity.setZero();
      part.frames_since_good = 0;
    }
    // Hands of a full detection are reported at once; a hand re-detected while the face is
    // tracked waits for confirmation.
    part.frames_tracked = state.detection_ran ? options_.redetection.confirm_frames : 0;
  };

  // Hand (re)detection for the hands that are not tracked, inside the person region moved with
  // the face, away from the face's own skin and the tracked hand; a lost hand takes the blob that
  // continues its track (paper 3.1 restricted to the lost part).
  const auto detect_hands = [&]() {
    if (!m.skin || !m.parts[kHead].tracked || !m.have_person) return;
    const auto& ro = options_.redetection;
    const Eigen::Vector3d& face = m.parts[kHead].estimate;
    const Eigen::Vector2d face_px = camera_.Project(face);
    const Eigen::Vector2d shift = face_px - m.face_px_at_detection;
    detect::PersonRegion person;
    person.box = m.person_box + cv::Point(static_cast<int>(shift.x()), static_cast<int>(shift.y()));
    // The mask of the last full detection is stale once the person moved their arms (a hand
    // hanging where the stretched arm was not); the gates below keep background skin out.
    if (ro.use_person_mask) person.mask = m.person_mask;
    person.depth_m = face.z();
    m.exclude.clear();
    for (int i : {kLeft, kRight}) {
      if (m.parts[i].tracked)
        m.exclude.push_back(WindowOf(camera_, m.parts[i].estimate, 2.5 * m.parts[i].radius_m));
    }
    // The head's skin: an ellipse around the face reaching down over the chin and the neck.
    const Eigen::Vector2d head_px = camera_.Project(face + Eigen::Vector3d(0, ro.face_drop_m, 0));
    const double hw = camera_.Pixels(ro.face_half_width_m, face.z());
    const double hh = camera_.Pixels(ro.face_half_height_m, face.z());
    const cv::Rect head(static_cast<int>(std::lround(head_px.x() - hw)),
                        static_cast<int>(std::lround(head_px.y() - hh)),
                        static_cast<int>(std::lround(2 * hw)),
                        static_cast<int>(std::lround(2 * hh)));
    std::vector<detect::HandBlob>& blobs = m.blobs;
    blobs = m.hands.Blobs(input.left, *m.skin, person, m.exclude, camera_, &m.depth,
                          std::span<const cv::Rect>(&head, 1));
    ++summary_.hand_detections;
    state.hand_detection_ran = true;
    m.frames_since_hand_detection = 0;
    const bool faces_camera = options_.hands.person_faces_camera;
    // Indexed by part (kLeft, kRight); the face stands in for the head.
    const auto shoulder_pair = Shoulders(face, options_.shoulders.drop_m, options_.shoulders,
                                         m.shoulder_half_width_m, faces_camera);
    const Eigen::Vector3d shoulder[3] = {face, shoulder_pair.first, shoulder_pair.second};
    // Gates: not a tracked hand, not behind the body, within an arm's reach of a shoulder.
    const auto rejected = [&](const detect::HandBlob& b) -> const char* {
      for (int i : {kLeft, kRight}) {
        if (m.parts[i].tracked && (b.p_camera - m.parts[i].estimate).norm() < 0.2)
          return "a tracked hand";
      }
      // The face's own skin (a hand started there merges with the face at once).
      if ((b.p_camera - face).norm() < m.parts[kHead].repulsion_m) return "the face";
      if (b.depth_measured && b.p_camera.z() > face.z() + ro.max_behind_face_m)
        return "behind the face";
      if (BeyondReachOfBoth(b.p_camera, shoulder_pair, ro.max_reach_m)) return "out of reach";
      return nullptr;
    };
    std::erase_if(blobs, [&](const detect::HandBlob& b) {
      const char* why = rejected(b);
      spdlog::debug("frame {}: blob ({:.2f} {:.2f} {:.2f}) px ({:.0f} {:.0f}) area {} depth {}{}{}",
                    input.frame, b.p_camera.x(), b.p_camera.y(), b.p_camera.z(), b.centre_px.x,
                    b.centre_px.y, b.area_px, b.depth_measured ? "measured" : "assumed",
                    why ? ": dropped, " : "", why ? why : "");
      return why != nullptr;
    });
    if (blobs.empty()) return;
    const bool left_lost = !m.parts[kLeft].tracked, right_lost = !m.parts[kRight].tracked;
    const auto remembers = [&](int i) { return Remembers(m.parts[i], ro); };
    // Position of a blob along the person's left (> 0: their left side), metres.
    const Eigen::Vector3d person_left = PersonLeft(face, m.face_velocity_mps, ro, faces_camera);
    const auto side = [&](const detect::HandBlob& b) { return person_left.dot(b.p_camera - face); };
    // A raised hand: a blob well in front of the face, whose other hand is tracked resting on its
    // own side away from it, is the lost hand whatever its side (pointing across the body) or
    // memory (a hand raised in 2-3 frames leaves its memory at the hanging position).
    const auto raised = [&](int i, const detect::HandBlob& b) {
      if (!ro.raised_hand_any_side || m.hands_ambiguous || !b.depth_measured ||
          !InFrontOfFace(face, b.p_camera, ro))
        return false;
      const Part& o = m.parts[i == kLeft ? kRight : kLeft];
      if (!o.tracked || (b.p_camera - o.estimate).norm() < ro.ambiguity_distance_m) return false;
      return RestSide(o, face, person_left, ro) == (i == kLeft ? -1 : 1);
    };
    // Score of blob b for hand i: area x continuity; 0 outside the hand's own reach.
    const auto score = [&](int i, const detect::HandBlob& b) {
      if ((b.p_camera - shoulder[i]).norm() > ro.max_reach_m) return 0.0;
      double s = b.area_px;
      if (raised(i, b)) return s * ro.own_side_prior;
      if (remembers(i)) {
        const Part& p = m.parts[i];
        const int k = p.frames_since_good;
        // The filters' motion mixture: the hand went on moving or stopped where it was.
        const Eigen::Vector3d moved = p.good_estimate + std::min(k, 2) * p.good_velocity;
        const double d2 = std::min((b.p_camera - moved).squaredNorm(),
                                   (b.p_camera - p.good_estimate).squaredNorm());
        const double sigma = ro.continuity_sigma_m + k * ro.continuity_growth_m;
        // Inside the gate the memory decides; beyond it the memory says nothing about the blob.
        const double gate = ro.memory_gate_sigmas * sigma;
        if (ro.memory_gate_sigmas <= 0.0 || d2 <= gate * gate)
          return s * std::exp(-d2 / (2.0 * sigma * sigma));
      }
      // No memory (or the blob beyond its gate): the paper's side rule as a prior, so that a
      // blob near the other hand's memory goes to that hand.
      // Near the face's vertical line (the floor seen between the legs, hands together in
      // front) the side is a guess: such a blob is not taken without memory.
      const double own = i == kLeft ? side(b) : -side(b);
      return s * (own >= ro.min_side_m ? ro.own_side_prior
                                       : (own <= -ro.min_side_m ? ro.other_side_prior : 0.0));
    };
    // A blob whose centre scores below min_confidence (little skin there, or depth off) is no
    // hand: the part stays lost and keeps its memory.
    const auto take = [&](int i, const detect::HandBlob& b) {
      Part& part = m.parts[i];
      part.predicted = b.p_camera;
      part.filter.Initialize(b.p_camera, 0.0, 0.0);
      Observe(camera_, lo, *m.skin, input.left, &m.depth, &part);
      const double likelihood = Likelihood(camera_, lo, part, b.p_camera, true);
      // A raised hand's blob needs the lower bar of a raised hand; any other, min_confidence.
      const double bar =
          raised(i, b) ? MinConfidence(i, b.p_camera) : options_.similarity.min_confidence;
      if (likelihood < bar) {
        spdlog::debug("frame {}: hand {} rejects blob ({:.2f} {:.2f} {:.2f}), likelihood {:.3f}",
                      input.frame, i, b.p_camera.x(), b.p_camera.y(), b.p_camera.z(), likelihood);
        ++summary_.rejected_detections;
        return false;
      }
      spdlog::debug("frame {}: hand {} starts on blob ({:.2f} {:.2f} {:.2f})", input.frame, i,
                    b.p_camera.x(), b.p_camera.y(), b.p_camera.z());
      init_part(i, b.p_camera, b.depth_measured);
      return true;
    };
    if (left_lost && right_lost && !remembers(kLeft) && !remembers(kRight)) {
      // Paper: the two largest blobs, left or right relative to the face.
      if (blobs.size() >= 2) {
        const bool first_left = side(blobs[0]) > side(blobs[1]);
        take(kLeft, first_left ? blobs[0] : blobs[1]);
        take(kRight, first_left ? blobs[1] : blobs[0]);
      } else if (std::abs(side(blobs[0])) >= ro.min_side_m) {
        take(side(blobs[0]) > 0.0 ? kLeft : kRight, blobs[0]);
      }
      return;
    }
    // Greedy by score: the best (hand, blob) pair first, then the other lost hand.
    std::array<bool, 3> wants{false, left_lost, right_lost};
    std::array<bool, detect::HandDetector::kMaxBlobs> used{};
    for (int round = 0; round < 4; ++round) {
      double best = 0.0;
      int best_hand = -1, best_blob = -1;
      for (int i : {kLeft, kRight}) {
        if (!wants[i]) continue;
        for (std::size_t b = 0; b < blobs.size(); ++b) {
          if (used[b]) continue;
          const double s = score(i, blobs[b]);
          if (s > best) best = s, best_hand = i, best_blob = static_cast<int>(b);
        }
      }
      if (best_hand < 0) break;
      spdlog::debug("frame {}: hand {} takes blob ({:.2f} {:.2f} {:.2f}) area {} score {:.3g}",
                    input.frame, best_hand, blobs[best_blob].p_camera.x(),
                    blobs[best_blob].p_camera.y(), blobs[best_blob].p_camera.z(),
                    blobs[best_blob].area_px, best);
      // A hand with memory takes only a blob that continues its track somewhat.
      if (remembers(best_hand) && best < 1e-3 * blobs[best_blob].area_px) {
        wants[best_hand] = false;
        continue;
      }
      used[best_blob] = 1;
      // A rejected blob is used up; the hand may still take another one next round.
      if (take(best_hand, blobs[best_blob])) wants[best_hand] = false;
    }
  };

  // The tracked person's depth component again (coarse depth, persons), the candidate holding
  // the tracked face; the face and skin model stay.
  const auto refresh_person = [&]() {
    detect::StereoCamera coarse_camera;
    m.depth.Coarse(&m.coarse, &coarse_camera);
    const Eigen::Vector3d& face = m.parts[kHead].estimate;
    const Eigen::Vector2d face_px = camera_.Project(face);
    for (const auto& person : m.persons.Segment(m.coarse, coarse_camera, camera_)) {
      if (!person.box.contains(
              cv::Point(static_cast<int>(face_px.x()), static_cast<int>(face_px.y()))) ||
          std::abs(person.depth_m - face.z()) > options_.redetection.person_gate_m) {
        continue;
      }
      m.person_box = person.box;
      person.mask.copyTo(m.person_mask);
      m.person_depth_m = person.depth_m;
      m.face_px_at_detection = face_px;
      ++summary_.person_refreshes;
      return;
    }
  };

  // Full detection: person, face (Algorithm 1), skin model, hands.
  const auto full_detection = [&]() {
    ++summary_.full_detections;
    state.detection_ran = true;
    detect::StereoCamera coarse_camera;
    m.depth.Coarse(&m.coarse, &coarse_camera);
    const std::span<const detect::PersonRegion> people =
        m.persons.Segment(m.coarse, coarse_camera, camera_);
    state.person_candidates = static_cast<int>(people.size());
    if (people.empty()) return;
    // A face lost a moment ago is looked for near where it was: other candidates (furniture at
    // the far wall, another person) are not the tracked person.
    const auto& ro = options_.redetection;
    const Part& head = m.parts[kHead];
    const bool remembers = head.has_memory && head.frames_since_good <= ro.person_memory_frames;
    const double reach = ro.person_gate_m + ro.person_gate_growth_m * head.frames_since_good;
    std::array<const detect::PersonRegion*, 3> candidates{};
    std::size_t n_candidates = 0;
    for (const auto& person : people) {
      if (remembers) {
        const Eigen::Vector3d& f = head.good_estimate;
        const double u = camera_.Project(f).x();
        const double dx_px = std::max({0.0, person.box.x - u, u - person.box.br().x});
        const double dx_m = dx_px * person.depth_m / camera_.focal_px;
        if (std::hypot(dx_m, person.depth_m - f.z()) > reach) continue;
      }
      candidates[n_candidates++] = &person;
      if (n_candidates == candidates.size()) break;
    }
    cv::cvtColor(input.left, m.gray, cv::COLOR_BGR2GRAY);
    std::optional<detect::FaceDetection> chosen_face;
    const detect::PersonRegion* chosen = nullptr;
    for (std::size_t c = 0; c < n_candidates; ++c) {
      const detect::PersonRegion* person = candidates[c];
      auto face = m.face.Detect(m.gray, *person, camera_);
      if (!face) continue;
      // Algorithm 1's N = 0 rule guesses the face; a guess without skin colour is no face.
      if (face->source == detect::FaceSource::kUpperMostPart &&
          detect::GenericSkinShare(input.left, face->box) < ro.fallback_min_skin_share) {
        continue;
      }
      if (face->source == detect::FaceSource::kViolaJones) {
        chosen_face = face;
        chosen = person;
        break;
      }
      if (!chosen_face) {
        chosen_face = face;
        chosen = person;
      }
    }
    if (!chosen_face) return;
    // Face in 3D: centre of the box, median depth of its central half.
    const cv::Rect& fb = chosen_face->box;
    const cv::Rect inner(fb.x + fb.width / 4, fb.y + fb.height / 4, fb.width / 2, fb.height / 2);
    cv::Mat z;
    const cv::Rect zr = m.depth.Roi(inner, chosen->depth_m - 0.6, chosen->depth_m + 0.6, &z);
    std::vector<float>& values = m.face_depths;
    values.clear();
    for (int r = 0; r < zr.height; ++r) {
      for (int c = 0; c < zr.width; ++c) {
        if (std::isfinite(z.at<float>(r, c))) values.push_back(z.at<float>(r, c));
      }
    }
    double face_z = chosen->depth_m;
    const bool measured = values.size() >= 8;
    if (measured) {
      std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
      face_z = values[values.size() / 2];
    }
    const Eigen::Vector3d p_face =
        camera_.Backproject(fb.x + 0.5 * fb.width, fb.y + 0.5 * fb.height, face_z);
    const bool guessed = chosen_face->source != detect::FaceSource::kViolaJones;
    if (guessed && ro.fallback_face_front_m > 0.0 &&
        p_face.z() < chosen->depth_m - ro.fallback_face_front_m) {
      spdlog::debug(
          "frame {}: face ({:.2f} {:.2f} {:.2f}) upper-most: dropped, {:.2f} m in front "
          "of the person",
          input.frame, p_face.x(), p_face.y(), p_face.z(), chosen->depth_m - p_face.z());
      return;
    }
    // A new skin model from this face (refitted in place after the first: no allocation),
    // unless a guess would replace a cascade face's model.
    const bool keep = guessed && m.skin && m.skin_from_cascade && ro.fallback_keeps_cascade_skin;
    if (!keep) {
      const bool fitted =
          m.skin
              ? m.skin->Refit(input.left, chosen_face->box)
              : (m.skin = detect::SkinModel::FromFace(input.left, chosen_face->box, options_.skin))
                    .has_value();
      if (!fitted) return;
      m.skin_from_cascade = !guessed;
    }
    if (guessed) {
      ++summary_.face_fallback;
    } else {
      ++summary_.face_viola_jones;
    }
    spdlog::debug(
        "frame {}: face ({:.2f} {:.2f} {:.2f}) {}, skin{} (Cr, Cb) ({:.1f} {:.1f}) sd ({:.1f} "
        "{:.1f}) at luma {:.0f}, per luma ({:.2f} {:.2f})",
        input.frame, p_face.x(), p_face.y(), p_face.z(), guessed ? "upper-most" : "cascade",
        keep ? " kept" : "", m.skin->mean().x(), m.skin->mean().y(),
        std::sqrt(m.skin->covariance()(0, 0)), std::sqrt(m.skin->covariance()(1, 1)),
        m.skin->luma_centre(), m.skin->luma_slope().x(), m.skin->luma_slope().y());
    if (!m.parts[kHead].tracked) {
      init_part(kHead, p_face, measured);
      m.face_velocity_mps.setZero();
    }
    m.have_person = true;
    m.person_box = chosen->box;
    chosen->mask.copyTo(m.person_mask);
    m.frames_since_mask = 0;
    m.person_depth_m = chosen->depth_m;
    m.face_px_at_detection = camera_.Project(m.parts[kHead].estimate);
    // Shoulder breadth from the person mask at the shoulder row.
    const auto& so = options_.shoulders;
    m.shoulder_half_width_m = so.half_width_m;
    const int row =
        static_cast<int>(camera_.Project(p_face + Eigen::Vector3d(0, so.drop_m, 0)).y()) -
        chosen->box.y;
    if (row >= 0 && row < chosen->mask.rows) {
      const int centre = std::clamp(static_cast<int>(fb.x + 0.5 * fb.width) - chosen->box.x, 0,
                                    chosen->mask.cols - 1);
      const auto* mr = chosen->mask.ptr<std::uint8_t>(row);
      int a = centre, b = centre;
      while (a > 0 && mr[a - 1]) --a;
      while (b + 1 < chosen->mask.cols && mr[b + 1]) ++b;
      if (mr[centre]) {
        const double width_m = (b - a + 1) * chosen->depth_m / camera_.focal_px;
        // Joint centres lie ~0.8 of the outer breadth apart (deltoids outside).
        m.shoulder_half_width_m =
            std::clamp(0.4 * width_m, so.min_half_width_m, so.max_half_width_m);
      }
    }
    detect_hands();
  };

  ++m.frames_since_mask;
  if (!m.parts[kHead].tracked) {
    for (auto& p : m.parts) p.tracked = false;
    m.steady_since_ambiguity.fill(false);  // dropped hands were not tracked on every frame
    full_detection();
  } else {
    // Tracking: predict and weigh every tracked part, then repulsion, estimates, similarity.
    double sigma_scale = 1.0;
    if (m.last_time_s && input.time_s > *m.last_time_s) {
      sigma_scale = std::clamp(std::sqrt((input.time_s - *m.last_time_s) * options_.reference_fps),
                               1.0, options_.max_diffusion_scale);
    }
    std::array<int, 3> active{};
    int n_active = 0;
    for (int i = 0; i < 3; ++i) {
      Part& part = m.parts[i];
      if (!part.tracked) continue;
      active[n_active++] = i;
      part.predicted = part.filter.Predicted();
      part.filter.Predict(sigma_scale);
      Observe(camera_, lo, *m.skin, input.left, &m.depth, &part);
      part.filter.Weigh(
          [&](const Eigen::Vector3d& p) { return Likelihood(camera_, lo, part, p) + lo.floor; });
    }
    if (options_.repulsion.enabled) {
      for (int a = 0; a < n_active; ++a) {
        Part& pa = m.parts[active[a]];
        for (int b = 0; b < n_active; ++b) {
          if (a == b) continue;
          const Part& pb = m.parts[active[b]];
          const double r2 = pb.repulsion_m * pb.repulsion_m;
          // Particles of a inside b's sphere and nearer b than a's own prediction: overlap.
          summary_.removed_particles += pa.filter.Remove([&](const Eigen::Vector3d& p) {
            const double db = (p - pb.predicted).squaredNorm();
            return db < r2 && db < (p - pa.predicted).squaredNorm();
          });
        }
      }
    }
    const auto& so = options_.similarity;
    std::array<bool, 3> lost_now{};
    for (int k = 0; k < n_active; ++k) {
      Part& part = m.parts[active[k]];
      part.estimate = part.filter.Estimate();
      part.confidence = Likelihood(camera_, lo, part, part.estimate, true);
      const cv::Rect w = WindowOf(camera_, part.estimate, part.radius_m);
      const double fill = Fill(part, w, m.skin->threshold());
      const detect::ChromaHistogram histogram = m.skin->Histogram(input.left, w);
      double similarity = 1.0;
      if (part.has_previous) {
        const double hi = std::max(fill, part.previous_fill);
        const double size_ratio = hi > 0.0 ? std::min(fill, part.previous_fill) / hi : 0.0;
        similarity = size_ratio * detect::Bhattacharyya(histogram, part.previous_histogram);
      }
      part.previous_fill = fill;
      part.previous_histogram = histogram;
      part.has_previous = true;
      const bool failing = similarity < so.min_similarity ||
                           part.confidence < MinConfidence(active[k], part.estimate);
      part.failing = failing ? part.failing + 1 : 0;
      spdlog::debug(
          "frame {}: part {} at ({:.2f} {:.2f} {:.2f}) confidence {:.2f} similarity {:.2f}",
          input.frame, active[k], part.estimate.x(), part.estimate.y(), part.estimate.z(),
          part.confidence, similarity);
      if (part.failing >= so.failure_frames) {
        part.tracked = false;
        part.has_previous = false;
        ++summary_.failures;
        lost_now[active[k]] = true;
        spdlog::debug("frame {}: part {} lost (similarity {:.2f}, confidence {:.2f})", input.frame,
                      active[k], similarity, part.confidence);
        continue;
      }
      part.filter.Resample(part.estimate);
      ++part.frames_tracked;
      if (!failing) {
        part.has_memory = true;
        part.good_estimate = part.estimate;
        part.good_velocity = part.filter.velocity();
        part.frames_since_good = 0;
      }
    }
    // The face's smoothed velocity (the head's last displacement over the frame time).
    if (m.parts[kHead].tracked) {
      const double alpha =
          1.0 - std::exp(-frame_dt_s / std::max(1e-3, options_.redetection.heading_smoothing_s));
      m.face_velocity_mps +=
          alpha * (m.parts[kHead].filter.velocity() / frame_dt_s - m.face_velocity_mps);
    }
    // A tracked hand given up is re-detected.
    const auto give_up = [&](int i, std::string_view why) {
      spdlog::debug("frame {}: hand {} {}", input.frame, i, why);
      m.parts[i].tracked = false;
      m.parts[i].has_previous = false;
      ++summary_.failures;
      lost_now[i] = true;
    };
    // Merged trackers: a hand whose estimate lies inside the face's sphere follows the face
    // (repulsion cannot separate coinciding trackers).
    for (int i : {kLeft, kRight}) {
      const Part& hand = m.parts[i];
      const Part& face = m.parts[kHead];
      if (hand.tracked && face.tracked && (hand.estimate - face.estimate).norm() < face.repulsion_m)
        give_up(i, "merged with the face");
    }
    // Merged hands: two hand trackers inside each other's sphere follow one hand. The one named
    // for the other side of the face's line gives up (the left on the person's right, and the
    // other way round) and is looked for again.
    if (m.parts[kLeft].tracked && m.parts[kRight].tracked && m.parts[kHead].tracked &&
        (m.parts[kLeft].estimate - m.parts[kRight].estimate).norm() < m.parts[kLeft].repulsion_m) {
      const Eigen::Vector3d& face = m.parts[kHead].estimate;
      const Eigen::Vector3d left = PersonLeft(face, m.face_velocity_mps, options_.redetection,
                                              options_.hands.person_faces_camera);
      const Eigen::Vector3d mid = 0.5 * (m.parts[kLeft].estimate + m.parts[kRight].estimate);
      give_up(left.dot(mid - face) >= 0.0 ? kRight : kLeft, "merged with the other hand");
    }
    // Out of reach (HandRedetectionOptions::max_tracked_reach_m): the detection gate's shoulders.
    if (options_.redetection.max_tracked_reach_m > 0.0 && m.parts[kHead].tracked) {
      const auto pair =
          Shoulders(m.parts[kHead].estimate, options_.shoulders.drop_m, options_.shoulders,
                    m.shoulder_half_width_m, options_.hands.person_faces_camera);
      const double reach = options_.redetection.max_tracked_reach_m;
      for (int i : {kLeft, kRight}) {
        const Part& hand = m.parts[i];
        if (hand.tracked && BeyondReachOfBoth(hand.estimate, pair, reach))
          give_up(i, "out of reach");
      }
    }
    // A hand lost near the other one (or two hands on top of each other) may come back as the
    // other: identities are ambiguous until the hands rest apart again.
    {
      const double d = options_.redetection.ambiguity_distance_m;
      const Part& l = m.parts[kLeft];
      const Part& r = m.parts[kRight];
      // A hand lost longer than memory_frames ago is nowhere in particular (Forgotten): where it
      // was last seen says nothing of whether a blob near there is it.
      const auto last = [&](const Part& p) -> std::optional<Eigen::Vector3d> {
        if (p.tracked) return p.estimate;
        if (Remembers(p, options_.redetection)) return p.good_estimate;
        return std::nullopt;
      };
      bool near = false;
      if (lost_now[kLeft] || lost_now[kRight]) {
        const auto a = lost_now[kLeft] ? l.estimate : last(l);
        const auto b = lost_now[kRight] ? r.estimate : last(r);
        near = a && b && (*a - *b).norm() < d;
        // Both hands lost within memory_frames of each other (fast moves, such as arms crossing at
        // 10 frames/s, lose both): which blob is which is a guess, wherever they were.
        const auto lost_recently = [&](const Part& p) {
          return !p.tracked && Remembers(p, options_.redetection);
        };
        near =
            near || (lost_now[kLeft] && lost_recently(r)) || (lost_now[kRight] && lost_recently(l));
      }
      // Two tracked hands closer than they move against each other in a frame may have
      // exchanged places (hands crossing fast at 10 frames/s); slow hands passing each other
      // keep their tracks.
      if (l.tracked && r.tracked) {
        const double gap = (l.estimate - r.estimate).norm();
        const double relative_step_m = (l.filter.velocity() - r.filter.velocity()).norm();
        near = near || (gap < d && relative_step_m >= gap);
      }
      if (d > 0.0 && near && !m.hands_ambiguous) {
        spdlog::debug("frame {}: hands ambiguous (lost near each other)", input.frame);
        m.hands_ambiguous = true;
        ++summary_.ambiguities;
        for (int i : {kLeft, kRight}) {
          m.steady_since_ambiguity[i] = m.parts[i].tracked && !lost_now[i];
          m.ambiguity_anchor[i] = m.parts[i].estimate;
        }
      } else if (m.hands_ambiguous) {
        for (int i : {kLeft, kRight}) {
          const Part& p = m.parts[i];
          m.steady_since_ambiguity[i] =
              m.steady_since_ambiguity[i] && p.tracked && !lost_now[i] &&
              (p.estimate - m.ambiguity_anchor[i]).norm() <= options_.redetection.steady_hand_m;
        }
      }
    }
    if (!m.parts[kHead].tracked) {
      full_detection();
    } else if (!m.parts[kLeft].tracked || !m.parts[kRight].tracked) {
      // A lost hand may be where the person's depth component of the last full detection was
      // not (an arm stretched then, hanging now): while a hand is lost the component is
      // segmented again, every mask_refresh_frames frames at most.
      if (m.frames_since_mask >= options_.redetection.mask_refresh_frames) {
        m.frames_since_mask = 0;
        refresh_person();
      }
      if (++m.frames_since_hand_detection >= options_.hand_redetect_interval) detect_hands();
    }
  }

  // Both side rules below read the face and the person's left of this frame.
  const auto& ro = options_.redetection;
  const Eigen::Vector3d face = m.parts[kHead].estimate;
  const Eigen::Vector3d person_left =
      m.parts[kHead].tracked
          ? PersonLeft(face, m.face_velocity_mps, ro, options_.hands.person_faces_camera)
          : Eigen::Vector3d::Zero();
  // Everything kept per hand changes sides with the tracks.
  const auto swap_hands = [&] {
    std::swap(m.parts[kLeft], m.parts[kRight]);
    std::swap(m.hand_raised[0], m.hand_raised[1]);
    ++summary_.identity_swaps;
  };
  // Ambiguous hands are told apart again by the paper's side rule once it cannot be wrong: each
  // tracked hand rests (not front_of_face_m or more in front of the face, where crossed or
  // raised hands are) clearly on one side, the two on different sides; or one so while the
  // other is lost without memory. A pair on the wrong sides is swapped. Also when a hand that
  // stayed still since the ambiguity began rests on its own side and the other is raised in
  // front of the face at least ambiguity_distance_m from it (a hand pointing across the body
  // beside one hanging still).
  if (m.hands_ambiguous && m.parts[kHead].tracked) {
    const auto raised_apart = [&](int raised, int resting) {
      const Part& a = m.parts[raised];
      const Part& b = m.parts[resting];
      return ro.steady_hand_m > 0.0 && m.steady_since_ambiguity[resting] && a.tracked &&
             a.failing == 0 && InFrontOfFace(face, a.estimate, ro) &&
             (a.estimate - b.estimate).norm() >= ro.ambiguity_distance_m;
    };
    const Part& left = m.parts[kLeft];
    const Part& right = m.parts[kRight];
    // A raised hand raised_side_m or more to one side of the face is that side's: the other
    // hand, reaching across the body, does not get that far.
    const auto side_of = [&](const Part& p) {
      if (const int rest = RestSide(p, face, person_left, ro);
          rest != 0 || !(ro.raised_side_m > 0.0))
        return rest;
      return SideOfFace(p, face, person_left, ro, true, ro.raised_side_m);
    };
    const int l = side_of(left);
    const int r = side_of(right);
    const bool by_sides = (l != 0 && r != 0 && l != r) || (l != 0 && Forgotten(right, ro)) ||
                          (r != 0 && Forgotten(left, ro));
    // The still hand kept its track, so it is told apart only on its own side, never swapped
    // (on the other side it is more likely a false blob than the other hand).
    const bool by_still_hand =
        (l > 0 && raised_apart(kRight, kLeft)) || (r < 0 && raised_apart(kLeft, kRight));
    if (by_sides || by_still_hand) {
      const bool swap = by_sides && (l < 0 || r > 0);
      if (swap) swap_hands();
      spdlog::debug("frame {}: hands told apart again{}{}", input.frame,
                    by_sides ? "" : " by the still hand", swap ? " (swapped)" : "");
      m.hands_ambiguous = false;
    }
  }
  // Hands resting on the wrong sides (HandRedetectionOptions::wrong_side_frames).
  if (ro.wrong_side_frames > 0 && !m.hands_ambiguous && m.parts[kHead].tracked) {
    const int l = RestSide(m.parts[kLeft], face, person_left, ro);
    const int r = RestSide(m.parts[kRight], face, person_left, ro);
    const bool wrong = (l < 0 && (r > 0 || Forgotten(m.parts[kRight], ro))) ||
                       (r > 0 && Forgotten(m.parts[kLeft], ro));
    m.wrong_side_frames = wrong ? m.wrong_side_frames + 1 : 0;
    if (m.wrong_side_frames >= ro.wrong_side_frames) {
      swap_hands();
      m.wrong_side_frames = 0;
      spdlog::debug("frame {}: hands rest on the wrong sides (swapped)", input.frame);
    }
  } else {
    m.wrong_side_frames = 0;
  }

  m.last_time_s = input.time_s;
  // Output.
  const auto fill_state = [&](int index, PartState* out) {
    const Part& part = m.parts[index];
    if (!part.tracked || (index != kHead && m.hands_ambiguous) ||
        (!part.detected_now && part.confidence < MinConfidence(index, part.estimate)) ||
        (index != kHead && part.frames_tracked < options_.redetection.confirm_frames)) {
      return;
    }
    out->status = part.detected_now ? PartStatus::kDetected : PartStatus::kTracked;
    out->p_camera = part.estimate;
    out->confidence = std::min(1.0, part.confidence);
    ++summary_.observed_frames[index];
  };
  fill_state(kHead, &state.head);
  fill_state(kLeft, &state.left_hand);
  fill_state(kRight, &state.right_hand);
  if (state.head.observed()) {
    double yaw_rad = 0.0;
    if (options_.torso.enabled) {
      // A hand raised in front of the trunk spoils the fit: hold the turn from before.
      const Eigen::Vector3d down = -options_.hands.floor_normal.normalized();
      const double cos_rest = std::cos(options_.elbows.min_elevation_deg * M_PI / 180.0);
      const auto square =
          Shoulders(state.head.p_camera, options_.shoulders.drop_m, options_.shoulders,
                    m.shoulder_half_width_m, options_.hands.person_faces_camera);
      const auto raised = [&](const PartState& hand, const Eigen::Vector3d& shoulder,
                              bool* was_raised) {
        if (!hand.observed()) return *was_raised;
        const Eigen::Vector3d axis = hand.p_camera - shoulder;
        *was_raised = axis.norm() > 1e-3 && axis.normalized().dot(down) <= cos_rest;
        return *was_raised;
      };
      const bool left_raised = raised(state.left_hand, square.first, &m.hand_raised[0]);
      const bool hold = raised(state.right_hand, square.second, &m.hand_raised[1]) || left_raised;
      const auto held = hold ? m.torso.Hold(input.time_s) : std::nullopt;
      if (held) {
        spdlog::debug("frame {}: torso yaw {:.1f} deg held (a hand is raised)", input.frame,
                      held->yaw_rad * 180.0 / M_PI);
        yaw_rad = held->yaw_rad;
      } else if (const auto t = m.torso.Update(camera_, &m.depth, state.head.p_camera,
                                               options_.shoulders.drop_m, m.shoulder_half_width_m,
                                               input.time_s)) {
        spdlog::debug(
            "frame {}: torso yaw {:.1f} deg, surface z {:.2f} m, {} samples, rms {:.3f} m",
            input.frame, t->yaw_rad * 180.0 / M_PI, t->surface_camera.z(), t->samples, t->rms_m);
        yaw_rad = t->yaw_rad;
      }
    }
    // The reported joints (and the elbows' root) sit joint_drop_m below the face.
    const auto [left_shoulder, right_shoulder] =
        Shoulders(state.head.p_camera, options_.shoulders.joint_drop_m, options_.shoulders,
                  m.shoulder_half_width_m, options_.hands.person_faces_camera, yaw_rad);
    state.left_shoulder = left_shoulder;
    state.right_shoulder = right_shoulder;
    // Elbows: the body height from the head's height above the floor plane.
    const Eigen::Vector3d up = options_.hands.floor_normal.normalized();
    const double height_m = up.dot(state.head.p_camera - options_.hands.floor_point) /
                            options_.elbows.head_height_ratio;
    if (options_.elbows.enabled && height_m > 0.5) {
      const auto elbow = [&](const PartState& hand, const Eigen::Vector3d& shoulder) {
        std::optional<Eigen::Vector3d> p;
        if (!hand.observed()) return p;
        if (const auto e = EstimateElbow(camera_, &m.depth, shoulder, hand.p_camera, height_m, -up,
                                         options_.elbows)) {
          p = e->p_camera;
        }
        return p;
      };
      state.left_elbow = elbow(state.left_hand, left_shoulder);
      state.right_elbow = elbow(state.right_hand, right_shoulder);
    }
    const Eigen::Vector2d shift = camera_.Project(state.head.p_camera) - m.face_px_at_detection;
    state.person_box =
        m.person_box + cv::Point(static_cast<int>(shift.x()), static_cast<int>(shift.y()));
  } else {
    m.torso.Reset();
    m.hand_raised = {false, false};
  }
  return state;
}

}  // namespace pointing::track
