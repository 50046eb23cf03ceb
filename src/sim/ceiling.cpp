#include "sim/ceiling.h"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>

#include "direction/ray.h"
#include "hmm/hemisphere.h"

namespace pointing::sim {
namespace {

struct Sums {
  std::int64_t target_frames = 0, hits = 0, direction_frames = 0;
  double error_deg = 0;
  LineCeiling Result() const {
    LineCeiling c;
    c.target_frames = target_frames;
    c.direction_frames = direction_frames;
    if (target_frames > 0) c.tsr = static_cast<double>(hits) / static_cast<double>(target_frames);
    if (direction_frames > 0) c.direction_error_deg = error_deg / direction_frames;
    return c;
  }
};

}  // namespace

std::string CeilingResult::ToJson() const {
  auto r = [](double x, double scale) { return std::round(x * scale) / scale; };
  nlohmann::ordered_json j;
  j["tolerance_deg"] = tolerance_deg;
  nlohmann::ordered_json g;
  for (const auto& [session, scales] : groups) {
    for (const auto& [scale, lines] : scales) {
      for (const auto& [line, c] : lines) {
        nlohmann::ordered_json o;
        o["target_frames"] = c.target_frames;
        o["tsr"] = c.target_frames > 0 ? nlohmann::ordered_json(r(c.tsr, 1e4)) : nullptr;
        o["direction_frames"] = c.direction_frames;
        o["direction_error_deg"] = c.direction_frames > 0
                                       ? nlohmann::ordered_json(r(c.direction_error_deg, 100))
                                       : nullptr;
        g[session][scale][line] = o;
      }
    }
  }
  j["groups"] = g;
  return j.dump();
}

CeilingResult AimCeiling(const Simulator& simulator, const CeilingOptions& options) {
  std::string why;
  if (!options.task.IsValid(&why)) throw std::invalid_argument("CeilingOptions::task: " + why);
  std::map<std::string, std::map<std::string, std::map<std::string, Sums>>> sums;
  const hmm::HemisphereGrid grid;
  for (const TakeScript& script : simulator.Scripts()) {
    if (!script.person_present) continue;
    const SimulatedTake take = simulator.Simulate(script);
    const std::string session(ToString(script.session));
    const auto& labels = *take.take.labels;
    for (std::size_t k = 0; k < labels.size(); ++k) {
      const dataset::LabelRow& label = labels[k];
      if (label.phase != dataset::Phase::kPointTo || label.hand == dataset::Hand::kNone) continue;
      const bool large = label.scale == dataset::Scale::kLarge;
      const std::string scale = large ? "large" : "small";
      const BodyPose& pose = take.poses[k];
      const ArmPose& arm = pose.arm(label.hand);
      // Eq. 3's best case: the mapped hand of the one state (of 101) whose ray from the head
      // comes nearest the target, on the sphere of the true arm length around the true shoulder.
      Eigen::Matrix3d R_arm = pose.R_body;
      if (label.hand == dataset::Hand::kLeft) R_arm.col(0) = -R_arm.col(0);
      const double arm_m = script.subject.arm_reach_m();
      Eigen::Vector3d best_mu = arm.hand;
      if (label.target_point) {
        double best = std::numeric_limits<double>::infinity();
        for (const hmm::HemisphereState& state : grid.states()) {
          const Eigen::Vector3d mu = arm.shoulder + arm_m * (R_arm * state.direction_arm);
          const double angle = direction::AngleDeg(mu - pose.face, *label.target_point - pose.face);
          if (angle < best) best = angle, best_mu = mu;
        }
      }
      const std::pair<const char*, std::pair<Eigen::Vector3d, Eigen::Vector3d>> lines[] = {
          {"aim", {large ? pose.aim_eye : arm.wrist, arm.fingertip}},
          {"eye_fingertip", {pose.eye, arm.fingertip}},
          {"forearm", {arm.wrist, arm.fingertip}},
          {"elbow_hand", {arm.elbow, arm.hand}},
          {"head_hand", {pose.face, arm.hand}},
          {"shoulder_hand", {arm.shoulder, arm.hand}},
          {"hmm_best_state", {pose.face, best_mu}}};
      const bool selection = label.task == dataset::Task::kTargetSelection;
      for (const auto& [name, points] : lines) {
        const std::optional<direction::Ray> ray =
            direction::Ray::Through(points.first, points.second);
        bool hit = false;
        if (ray && selection) {
          const direction::TaskResolution resolution =
              direction::ResolveTask(*ray, script.scene, options.task);
          hit = resolution.target() != nullptr && resolution.target()->id == label.target;
        }
        std::optional<double> error_deg;
        if (ray && label.target_point) {
          const Eigen::Vector3d to_target = *label.target_point - ray->origin;
          if (to_target.norm() > 1e-6) error_deg = direction::AngleDeg(ray->direction, to_target);
        }
        for (const std::string& s : {session, std::string("all")}) {
          for (const std::string& c : {scale, std::string("all")}) {
            Sums& acc = sums[s][c][name];
            if (selection) {
              ++acc.target_frames;
              acc.hits += hit ? 1 : 0;
            }
            if (error_deg) {
              ++acc.direction_frames;
              acc.error_deg += *error_deg;
            }
          }
        }
      }
    }
  }
  CeilingResult result;
  result.tolerance_deg = options.task.angular_tolerance_deg;
  for (const auto& [session, scales] : sums)
    for (const auto& [scale, lines] : scales)
      for (const auto& [line, acc] : lines) result.groups[session][scale][line] = acc.Result();
  return result;
}

}  // namespace pointing::sim
