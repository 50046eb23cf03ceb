#include "pipeline/evaluate.h"

#include <algorithm>
#include <numeric>
#include <variant>

#include "common/stats.h"
#include "direction/task.h"

namespace pointing::pipeline {

using dataset::Phase;
using dataset::Task;

std::optional<double> Sample::Mean() const {
  if (values.empty()) return std::nullopt;
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

std::optional<double> Sample::Median() const { return pointing::Median(values); }

std::optional<double> EstimatorScores::TargetSelectionRate() const {
  if (target_frames == 0) return std::nullopt;
  return static_cast<double>(target_correct) / static_cast<double>(target_frames);
}

namespace {

nlohmann::json Opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json SampleJson(const Sample& s) {
  return {{"mean", Opt(s.Mean())}, {"median", Opt(s.Median())}, {"n", s.values.size()}};
}

nlohmann::json Rate(std::int64_t num, std::int64_t den) {
  return den ? nlohmann::json(static_cast<double>(num) / static_cast<double>(den))
             : nlohmann::json(nullptr);
}

struct LabelledGesture {
  double start_s = 0, end_s = 0;
  Task task = Task::kNone;
  std::string target;
  dataset::OptionalPoint target_point;
};

// Runs of move_to/point_to frames (split where the optional gesture id changes).
std::vector<LabelledGesture> Gestures(const dataset::Take& take) {
  std::map<std::int64_t, double> time_of;
  for (const auto& r : take.tracks) time_of[r.frame] = r.time_s;
  std::vector<LabelledGesture> out;
  bool open = false;
  std::optional<std::int64_t> id;
  for (const auto& l : *take.labels) {
    const auto t = time_of.find(l.frame);
    if (t == time_of.end()) continue;
    const bool in = l.phase != Phase::kNonGesture;
    if (in && (!open || l.gesture != id)) {
      out.push_back({t->second, t->second, l.task, l.target, l.target_point});
      open = true;
      id = l.gesture;
    } else if (in) {
      out.back().end_s = t->second;
      if (l.phase == Phase::kPointTo && l.target_point) out.back().target_point = l.target_point;
    } else {
      open = false;
    }
  }
  return out;
}

}  // namespace

nlohmann::json EvaluationReport::ToJson() const {
  nlohmann::json j;
  j["takes"] = takes;
  j["frames"] = frames;
  j["provider"] = provider;
  nlohmann::json est = nlohmann::json::object();
  for (const auto& [name, s] : estimators) {
    nlohmann::json dir = nlohmann::json::object();
    for (const auto& [scale, sample] : s.direction_error_deg) dir[scale] = SampleJson(sample);
    est[name] = {{"target_selection_rate", Opt(s.TargetSelectionRate())},
                 {"target_frames", s.target_frames},
                 {"guidance_error_m", SampleJson(s.guidance_error_m)},
                 {"guidance_frames", s.guidance_frames},
                 {"cursor_error_cm", SampleJson(s.cursor_error_cm)},
                 {"cursor_frames", s.cursor_frames},
                 {"frames_without_ray", s.frames_without_ray},
                 {"direction_error_deg", dir}};
  }
  j["estimators"] = est;
  const GestureScores& g = gestures;
  j["gestures"] = {{"selection_gestures", g.selection_gestures},
                   {"selection_correct_rate", Rate(g.selection_correct, g.selection_gestures)},
                   {"selection_wrong", g.selection_wrong},
                   {"spurious_selections", g.spurious_selections},
                   {"selections_outside_gestures", g.selections_outside_gestures},
                   {"spurious_guidance", g.spurious_guidance},
                   {"guidance_gestures", g.guidance_gestures},
                   {"guidance_ok_rate", Rate(g.guidance_ok, g.guidance_gestures)},
                   {"guidance_error_m", SampleJson(g.guidance_error_m)},
                   {"cursor_gestures", g.cursor_gestures},
                   {"cursor_ok_rate", Rate(g.cursor_ok, g.cursor_gestures)}};
  return j;
}

bool EvaluateTake(const dataset::Take& take, const dataset::Scene& scene,
                  const ProviderFactory& make_provider, const EvaluationOptions& options,
                  EvaluationReport& report) {
  if (!take.labels) return false;
  std::map<std::int64_t, const dataset::LabelRow*> label_of;
  for (const auto& l : *take.labels) label_of[l.frame] = &l;

  auto provider = make_provider(take, scene);
  report.provider = std::string(provider->name());
  Recognizer recognizer(scene, nullptr, options.recognizer);
  std::vector<std::pair<std::string, std::unique_ptr<direction::DirectionEstimator>>> estimators;
  for (auto name : direction::EstimatorNames())
    estimators.emplace_back(std::string(name),
                            direction::MakeEstimator(name, options.recognizer.estimators));

  std::vector<Event> events;
  for (const auto& row : take.tracks) {
    const PhaseEstimate estimate = provider->Step(row);
    const auto& frame = recognizer.Process(row, estimate);
    events.insert(events.end(), frame.events.begin(), frame.events.end());
    ++report.frames;

    const auto it = label_of.find(row.frame);
    if (it == label_of.end() || it->second->phase != Phase::kPointTo) continue;
    const dataset::LabelRow& label = *it->second;
    const direction::DirectionInput in =
        MakeDirectionInput(row, estimate, options.recognizer.estimators, &scene);
    for (const auto& [name, estimator] : estimators) {
      EstimatorScores& s = report.estimators[name];
      const auto ray = estimator->Estimate(in);
      if (label.task == Task::kTargetSelection) ++s.target_frames;
      if (label.task == Task::kRobotGuidance) ++s.guidance_frames;
      if (label.task == Task::kVirtualMouse) ++s.cursor_frames;
      if (!ray) {
        ++s.frames_without_ray;
        continue;
      }
      if (label.target_point) {
        const double err = direction::AngleDeg(ray->direction, *label.target_point - ray->origin);
        s.direction_error_deg["all"].values.push_back(err);
        if (label.scale != dataset::Scale::kNone)
          s.direction_error_deg[std::string(dataset::ToString(label.scale))].values.push_back(err);
      }
      const auto task = direction::ResolveTask(*ray, scene, options.recognizer.task);
      if (label.task == Task::kTargetSelection && task.target() &&
          task.target()->id == label.target)
        ++s.target_correct;
      if (label.task == Task::kRobotGuidance && label.target_point && task.floor_point_camera)
        s.guidance_error_m.values.push_back(
            (*task.floor_point_camera - *label.target_point).norm());
      if (label.task == Task::kVirtualMouse && label.target_point) {
        const dataset::SceneObject* screen = scene.Find(label.target);
        const auto hit = screen ? direction::IntersectScreen(*ray, *screen) : std::nullopt;
        if (hit)
          s.cursor_error_cm.values.push_back(100.0 * (hit->p_camera - *label.target_point).norm());
      }
    }
  }

  // Gesture level.
  GestureScores& g = report.gestures;
  const auto gestures = Gestures(take);
  auto in_gesture = [&](const Event& e, const LabelledGesture& lg) {
    return e.time_s >= lg.start_s - 1e-9 && e.time_s <= lg.end_s + options.gesture_slack_s;
  };
  for (const auto& lg : gestures) {
    bool selected_right = false, selected_wrong = false, guided = false, cursor = false;
    std::optional<double> guidance_error;
    for (const auto& e : events) {
      if (!in_gesture(e, lg)) continue;
      if (const auto* s = std::get_if<TargetSelectedEvent>(&e.body)) {
        (s->target == lg.target ? selected_right : selected_wrong) = true;
      }
      if (const auto* gu = std::get_if<GuidanceEvent>(&e.body)) {
        if (gu->floor_point_camera && lg.target_point && !guidance_error) {
          guidance_error = (*gu->floor_point_camera - *lg.target_point).norm();
          guided = *guidance_error <= options.guidance_ok_m;
        }
      }
      if (const auto* c = std::get_if<CursorEvent>(&e.body))
        cursor |= c->cursor.screen == lg.target;
    }
    if (lg.task == Task::kTargetSelection) {
      ++g.selection_gestures;
      g.selection_correct += selected_right;
      g.selection_wrong += selected_wrong;
    } else {
      g.spurious_selections += selected_right || selected_wrong;
    }
    if (lg.task == Task::kRobotGuidance) {
      ++g.guidance_gestures;
      g.guidance_ok += guided;
      if (guidance_error) g.guidance_error_m.values.push_back(*guidance_error);
    }
    if (lg.task == Task::kVirtualMouse) {
      ++g.cursor_gestures;
      g.cursor_ok += cursor;
    }
  }
  for (const auto& e : events) {
    const bool selection = std::holds_alternative<TargetSelectedEvent>(e.body);
    const bool guidance = std::holds_alternative<GuidanceEvent>(e.body);
    if (!selection && !guidance) continue;
    bool in_any = false, in_guidance = false;
    for (const auto& lg : gestures) {
      if (!in_gesture(e, lg)) continue;
      in_any = true;
      in_guidance = in_guidance || lg.task == Task::kRobotGuidance;
    }
    g.selections_outside_gestures += selection && !in_any;
    g.spurious_guidance += guidance && !in_guidance;
  }
  ++report.takes;
  return true;
}

}  // namespace pointing::pipeline
