#include "sim/check.h"

#include <Eigen/Geometry>
#include <cmath>
#include <nlohmann/json.hpp>

#include "common/check.h"
#include "dataset/io.h"

namespace pointing::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

double Angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) / kDeg;
}

// |horizontal| + |vertical| angle difference, camera frame (floor plane x-z; elevation from it).
double HorizontalVertical(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double ha = std::atan2(a.x(), a.z()), hb = std::atan2(b.x(), b.z());
  double dh = std::remainder(ha - hb, 2 * M_PI);
  const double va = std::atan2(-a.y(), std::hypot(a.x(), a.z()));
  const double vb = std::atan2(-b.y(), std::hypot(b.x(), b.z()));
  return (std::abs(dh) + std::abs(va - vb)) / kDeg;
}

struct Accumulator {
  std::int64_t gestures = 0, frames = 0;
  double head = 0, shoulder = 0, head_hv = 0, shoulder_hv = 0;
  void Add(const Accumulator& g) {  // g: one gesture's sums over its frames
    if (g.frames == 0) return;
    ++gestures;
    frames += g.frames;
    head += g.head / g.frames;
    shoulder += g.shoulder / g.frames;
    head_hv += g.head_hv / g.frames;
    shoulder_hv += g.shoulder_hv / g.frames;
  }
  LineErrors Result() const {
    LineErrors e;
    e.gestures = gestures;
    e.frames = frames;
    if (gestures > 0) {
      e.head_hand_deg = head / gestures;
      e.shoulder_hand_deg = shoulder / gestures;
      e.head_hand_hv_deg = head_hv / gestures;
      e.shoulder_hand_hv_deg = shoulder_hv / gestures;
    }
    return e;
  }
};

nlohmann::ordered_json ToJsonObject(const LineErrors& e) {
  auto r = [](double x) { return std::round(x * 100) / 100; };
  nlohmann::ordered_json j;
  j["gestures"] = e.gestures;
  j["frames"] = e.frames;
  j["head_hand_deg"] = r(e.head_hand_deg);
  j["shoulder_hand_deg"] = r(e.shoulder_hand_deg);
  j["head_hand_hv_deg"] = r(e.head_hand_hv_deg);
  j["shoulder_hand_hv_deg"] = r(e.shoulder_hand_hv_deg);
  return j;
}

}  // namespace

std::string CheckResult::ToJson() const {
  nlohmann::ordered_json j;
  for (const auto& [scale, e] : per_scale) j[scale] = ToJsonObject(e);
  nlohmann::ordered_json sessions;
  for (const auto& [session, scales] : per_session) {
    for (const auto& [scale, e] : scales) sessions[session][scale] = ToJsonObject(e);
  }
  j["per_session"] = sessions;
  j["paper"] = {{"large", {{"head_hand_deg", 14.6}, {"shoulder_hand_deg", 24.6}}},
                {"small", {{"head_hand_deg", 37.2}, {"shoulder_hand_deg", 48.3}}}};
  return j.dump();
}

CheckResult CheckPointing(const dataset::Dataset& dataset, const CheckOptions& options) {
  std::map<std::string, Accumulator> scale_acc;
  std::map<std::string, std::map<std::string, Accumulator>> session_acc;
  for (const dataset::Take& take : dataset.takes) {
    if (!take.labels) continue;
    std::vector<dataset::TrackRow> truth;
    const std::vector<dataset::TrackRow>* tracks = &take.tracks;
    bool has_shoulders = take.has_shoulders;
    if (options.use_truth) {
      const auto path = take.dir / "tracks_gt.csv";
      if (!std::filesystem::exists(path))
        throw FileError(path.string(), "", "tracks_gt.csv missing");
      truth = dataset::ReadTracks(path, &has_shoulders);
      tracks = &truth;
    }
    std::map<std::int64_t, const dataset::TrackRow*> by_frame;
    for (const auto& row : *tracks) by_frame[row.frame] = &row;
    std::string session = "unknown";
    if (take.meta) {
      const auto it = take.meta->extra.find("session");
      if (it != take.meta->extra.end()) session = it->second;
    }
    std::map<std::pair<std::int64_t, std::string>, Accumulator> gestures;  // (gesture, scale)
    for (const dataset::LabelRow& label : *take.labels) {
      if (label.phase != dataset::Phase::kPointTo || !label.target_point) continue;
      if (label.hand == dataset::Hand::kNone || label.scale == dataset::Scale::kNone) continue;
      const auto it = by_frame.find(label.frame);
      if (it == by_frame.end()) continue;
      const dataset::TrackRow& row = *it->second;
      const bool left = label.hand == dataset::Hand::kLeft;
      const dataset::OptionalPoint& hand = left ? row.left_hand : row.right_hand;
      if (!row.head || !hand) continue;
      Eigen::Vector3d shoulder;
      const dataset::OptionalPoint& tracked_shoulder =
          left ? row.left_shoulder : row.right_shoulder;
      if (has_shoulders && tracked_shoulder) {
        shoulder = *tracked_shoulder;
      } else {
        // A person facing the camera: their left is camera +x.
        shoulder = *row.head + Eigen::Vector3d((left ? 1 : -1) * options.shoulder_beside_face_m,
                                               options.shoulder_below_face_m,
                                               options.shoulder_behind_face_m);
      }
      const Eigen::Vector3d& target = *label.target_point;
      Accumulator& g =
          gestures[{label.gesture.value_or(-1), std::string(dataset::ToString(label.scale))}];
      ++g.frames;
      g.head += Angle(*hand - *row.head, target - *row.head);
      g.shoulder += Angle(*hand - shoulder, target - shoulder);
      g.head_hv += HorizontalVertical(*hand - *row.head, target - *row.head);
      g.shoulder_hv += HorizontalVertical(*hand - shoulder, target - shoulder);
    }
    for (const auto& [key, g] : gestures) {
      scale_acc[key.second].Add(g);
      session_acc[session][key.second].Add(g);
    }
  }
  CheckResult result;
  for (const auto& [scale, acc] : scale_acc) result.per_scale[scale] = acc.Result();
  for (const auto& [session, scales] : session_acc) {
    for (const auto& [scale, acc] : scales) result.per_session[session][scale] = acc.Result();
  }
  return result;
}

}  // namespace pointing::sim
