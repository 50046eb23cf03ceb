#include "pipeline/events.h"

#include <cmath>

#include "common/check.h"

namespace pointing::pipeline {

using dataset::Phase;
using dataset::Task;

namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

nlohmann::json Vec(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

nlohmann::json Point(const Eigen::Vector3d& p_camera,
                     const std::optional<Eigen::Isometry3d>& X_robot_camera) {
  nlohmann::json j = {{"camera", Vec(p_camera)}};
  if (X_robot_camera) j["robot"] = Vec(*X_robot_camera * p_camera);
  return j;
}

nlohmann::json Direction(const Eigen::Vector3d& d_camera,
                         const std::optional<Eigen::Isometry3d>& X_robot_camera) {
  nlohmann::json j = {{"camera", Vec(d_camera)}};
  if (X_robot_camera) j["robot"] = Vec(X_robot_camera->linear() * d_camera);
  return j;
}

nlohmann::json RayJson(const direction::Ray& ray_camera,
                       const std::optional<Eigen::Isometry3d>& X_robot_camera) {
  auto one = [](const direction::Ray& r) {
    return nlohmann::json{{"origin", Vec(r.origin)}, {"direction", Vec(r.direction)}};
  };
  nlohmann::json j = {{"camera", one(ray_camera)}};
  if (X_robot_camera) j["robot"] = one(direction::Transform(*X_robot_camera, ray_camera));
  return j;
}

}  // namespace

std::string_view Event::type() const {
  return std::visit(
      Overloaded{[](const PhaseEvent&) { return std::string_view("phase"); },
                 [](const TargetSelectedEvent&) { return std::string_view("target_selected"); },
                 [](const GuidanceEvent&) { return std::string_view("guidance"); },
                 [](const CursorEvent&) { return std::string_view("cursor"); }},
      body);
}

nlohmann::json ToJson(const Event& event, const std::optional<Eigen::Isometry3d>& X_robot_camera) {
  nlohmann::json j = {{"type", std::string(event.type())},
                      {"frame", event.frame},
                      {"time_s", event.time_s},
                      {"gesture", event.gesture}};
  std::visit(Overloaded{[&](const PhaseEvent& e) {
                          j["phase"] = std::string(dataset::ToString(e.phase));
                          j["previous"] = std::string(dataset::ToString(e.previous));
                        },
                        [&](const TargetSelectedEvent& e) {
                          j["target"] = e.target;
                          j["confidence"] = e.confidence;
                          j["angle_deg"] = e.angle_deg;
                          j["ray"] = RayJson(e.ray_camera, X_robot_camera);
                        },
                        [&](const GuidanceEvent& e) {
                          if (e.floor_point_camera) {
                            j["floor_point"] = Point(*e.floor_point_camera, X_robot_camera);
                          } else {
                            j["direction"] = Direction(e.direction_camera, X_robot_camera);
                          }
                          j["ray"] = RayJson(e.ray_camera, X_robot_camera);
                        },
                        [&](const CursorEvent& e) {
                          j["screen"] = e.cursor.screen;
                          j["u"] = e.cursor.u;
                          j["v"] = e.cursor.v;
                          j["u_m"] = e.cursor.u_m;
                          j["v_m"] = e.cursor.v_m;
                          j["point"] = Point(e.cursor.p_camera, X_robot_camera);
                        }},
             event.body);
  return j;
}

bool EventGeneratorOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(stable_s >= 0.0 && std::isfinite(stable_s))) return fail("stable_s must be >= 0");
  if (stable_frames < 1) return fail("stable_frames must be >= 1");
  if (!(min_guidance_reach_m >= 0.0 && std::isfinite(min_guidance_reach_m)))
    return fail("min_guidance_reach_m must be >= 0");
  return true;
}

EventGenerator::EventGenerator(const EventGeneratorOptions& options) : options_(options) {
  std::string why;
  POINTING_CHECK(options_.IsValid(&why), "EventGeneratorOptions: " + why);
}

void EventGenerator::ResetWindow() {
  window_kind_ = WindowKind::kNone;
  window_target_.clear();
  window_frames_ = 0;
  window_confidence_sum_ = 0.0;
  window_sum_.setZero();
}

std::vector<Event> EventGenerator::Update(const FrameState& s) {
  std::vector<Event> out;
  Update(s.frame, s.time_s, s.phase, s.ray_camera ? &*s.ray_camera : nullptr,
         s.task ? &*s.task : nullptr, &out);
  return out;
}

void EventGenerator::Update(std::int64_t frame, double time_s, Phase phase,
                            const direction::Ray* ray_camera, const direction::TaskResolution* task,
                            std::vector<Event>* events) {
  POINTING_CHECK(!last_time_s_ || time_s >= *last_time_s_,
                 "EventGenerator: time_s decreased at frame " + std::to_string(frame));
  last_time_s_ = time_s;
  ++counts_.frames;
  std::vector<Event>& out = *events;
  struct {
    std::int64_t frame;
    double time_s;
    Phase phase;
  } s{frame, time_s, phase};
  auto emit = [&](auto body) {
    out.push_back(Event{s.frame, s.time_s, gesture_, std::move(body)});
  };

  if (s.phase != phase_) {
    if (phase_ == Phase::kNonGesture) {  // a gesture begins
      ++gesture_;
      ++counts_.gestures;
      decided_ = false;
      cursor_gesture_ = false;
    }
    emit(PhaseEvent{s.phase, phase_});
    ++counts_.phase;
    if (s.phase != Phase::kPointTo) ResetWindow();
    phase_ = s.phase;
  }

  const bool resolved = ray_camera && task;
  if (phase_ == Phase::kPointTo && !decided_ &&
      (options_.decide_after_cursor || !cursor_gesture_)) {
    WindowKind kind = WindowKind::kNone;
    if (resolved) {
      if (task->task == Task::kTargetSelection && task->target()) kind = WindowKind::kTarget;
      if (task->task == Task::kRobotGuidance) {
        if (!task->floor_point_camera)
          kind = WindowKind::kDirection;
        else if (task->floor_reach_m >= options_.min_guidance_reach_m)
          kind = WindowKind::kFloor;  // nearer: the person's own feet, no guidance
      }
    }
    const bool same = kind != WindowKind::kNone && kind == window_kind_ &&
                      (kind != WindowKind::kTarget || task->target()->id == window_target_);
    if (!same) {
      ResetWindow();
      if (kind != WindowKind::kNone) {
        window_kind_ = kind;
        window_start_s_ = s.time_s;
        if (kind == WindowKind::kTarget) window_target_ = task->target()->id;
      }
    }
    if (kind != WindowKind::kNone) {
      ++window_frames_;
      if (kind == WindowKind::kTarget) window_confidence_sum_ += task->confidence;
      if (kind == WindowKind::kFloor) window_sum_ += *task->floor_point_camera;
      if (kind == WindowKind::kDirection) window_sum_ += task->direction_camera;
      const bool stable = window_frames_ >= options_.stable_frames &&
                          s.time_s - window_start_s_ >= options_.stable_s - 1e-9;
      if (stable) {
        if (kind == WindowKind::kTarget) {
          emit(TargetSelectedEvent{window_target_, window_confidence_sum_ / window_frames_,
                                   task->target()->angle_deg, *ray_camera});
          ++counts_.target_selected;
        } else {
          GuidanceEvent g;
          g.ray_camera = *ray_camera;
          if (kind == WindowKind::kFloor) {
            g.floor_point_camera = window_sum_ / window_frames_;
            g.direction_camera = ray_camera->direction;
          } else {
            g.direction_camera = window_sum_.normalized();
          }
          emit(std::move(g));
          ++counts_.guidance;
        }
        decided_ = true;
        ResetWindow();
      }
    }
  }

  const bool cursor_phase =
      phase_ == Phase::kPointTo || (phase_ == Phase::kMoveTo && options_.cursor_in_move_to);
  if (cursor_phase && resolved && task->task == Task::kVirtualMouse && task->cursor) {
    emit(CursorEvent{*task->cursor});
    ++counts_.cursor;
    if (phase_ == Phase::kPointTo) cursor_gesture_ = true;
  }
}

}  // namespace pointing::pipeline
