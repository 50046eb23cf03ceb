#include "eval/sepo.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <set>
#include <sstream>

#include "common/atomic_file.h"
#include "common/check.h"
#include "direction/estimators.h"

namespace pointing::eval {
namespace {

constexpr std::array<const char*, 3> kScenarios = {"wall", "table", "floor"};
constexpr std::array<const char*, 3> kSizes = {"big", "medium", "small"};

std::string SizeClass(const std::string& id) {
  for (const char* c : kSizes) {
    const std::string prefix = std::string(c) + "_";
    if (id.rfind(prefix, 0) == 0) return c;
  }
  return {};
}

bool IsGridTarget(const std::string& id) {
  return id.rfind("square_", 0) == 0 || id.rfind("cross_", 0) == 0;
}

// Slab method: entry distance of a ray into an axis-aligned box, or +inf.
double BoxEntry(const dataset::SceneObject& o, const Eigen::Vector3d& d) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d lo = o.center - 0.5 * o.size, hi = o.center + 0.5 * o.size;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (0.0 < lo[i] || 0.0 > hi[i]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double a = lo[i] / d[i], b = hi[i] / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0 > 0 ? t0 : std::numeric_limits<double>::infinity();
}

// What the camera at the origin sees of the scene: the nearest object box or floor point per
// pixel of the cloud camera.
std::vector<Eigen::Vector3f> SceneCloud(const dataset::Scene& scene, const SepoEvalOptions& o) {
  std::vector<Eigen::Vector3f> cloud;
  cloud.reserve(static_cast<std::size_t>(o.cloud_width_px) * o.cloud_height_px);
  const Eigen::Vector3d n = scene.floor_normal.normalized();
  const double cx = 0.5 * (o.cloud_width_px - 1), cy = 0.5 * (o.cloud_height_px - 1);
  for (int v = 0; v < o.cloud_height_px; ++v) {
    for (int u = 0; u < o.cloud_width_px; ++u) {
      const Eigen::Vector3d d =
          Eigen::Vector3d((u - cx) / o.cloud_focal_px, (v - cy) / o.cloud_focal_px, 1.0)
              .normalized();
      double t = std::numeric_limits<double>::infinity();
      const double dn = d.dot(n);
      if (dn < -1e-9) t = scene.floor_point.dot(n) / dn;  // floor plane (camera above it)
      for (const auto& object : scene.objects) t = std::min(t, BoxEntry(object, d));
      if (std::isfinite(t) && t > 0) cloud.push_back((t * d).cast<float>());
    }
  }
  return cloud;
}

bool OnBox(const dataset::SceneObject& o, const Eigen::Vector3d& p, double tol) {
  return (((p - o.center).cwiseAbs() - 0.5 * o.size).array() <= tol).all();
}

struct Selection {
  std::string subject, target;
  Eigen::Vector3d target_point;
  std::optional<Eigen::Vector3d> hit;
};

}  // namespace

bool SepoEvalOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (cloud_width_px < 2 || cloud_height_px < 2 || !(cloud_focal_px > 0))
    return fail("cloud camera must have >= 2x2 pixels and f > 0");
  std::string sub;
  if (!hit.IsValid(&sub)) return fail("hit: " + sub);
  if (!selection.IsValid(&sub)) return fail("selection: " + sub);
  if (!(object_tolerance_m >= 0)) return fail("object_tolerance_m must be >= 0");
  return true;
}

SepoReport EvaluateSepo(const dataset::Dataset& dataset, const EvalSummary& summary,
                        const EvalOptions& options, const SepoEvalOptions& sepo) {
  std::string why;
  POINTING_CHECK(sepo.IsValid(&why), "SepoEvalOptions: " + why);
  const std::map<std::string, int> estimators = {
      {"head_hand", EstimatorIndex("head_hand")},
      {"elbow_hand", EstimatorIndex("elbow_hand")},
      {"default", EstimatorIndex(options.default_estimator)}};
  std::map<std::string, std::unique_ptr<direction::DirectionEstimator>> lines;
  lines["head_hand"] = direction::MakeEstimator("head_hand", options.estimators);
  lines["elbow_hand"] = direction::MakeEstimator("elbow_hand", options.estimators);
  std::map<std::string, int> cascade_selections;
  std::map<std::pair<std::string, std::string>, const TakeRecord*> records;
  for (const auto& fold : summary.folds)
    for (const auto& r : fold.takes) records[{r.subject, r.take}] = &r;

  // scenario -> estimator -> selections; scenario -> gestures
  std::map<std::string, std::map<std::string, std::vector<Selection>>> selected;
  std::map<std::string, int> gestures;
  std::map<std::string, std::map<std::string, int>> object_gestures_by_size;
  for (const dataset::Take& take : dataset.takes) {
    if (!take.meta || !take.labels) continue;
    const auto it = take.meta->extra.find("sepo_scenario");
    if (it == take.meta->extra.end()) continue;
    const std::string scenario = it->second;
    if (scenario != "wall" && scenario != "table" && scenario != "floor") continue;
    const auto rec = records.find({take.subject, take.name});
    if (rec == records.end()) continue;
    const dataset::Scene& scene = dataset.SceneOf(take);
    const direction::VoxelGrid grid(SceneCloud(scene, sepo), sepo.hit.sphere_radius_m);
    std::map<std::int64_t, const FrameRecord*> frames;
    for (const auto& f : rec->second->frames) frames[f.frame] = &f;
    std::map<std::int64_t, const dataset::LabelRow*> labels;
    std::set<std::int64_t> ids;
    for (const auto& l : *take.labels) {
      labels[l.frame] = &l;
      if (l.gesture && (l.phase != dataset::Phase::kNonGesture)) {
        if (ids.insert(*l.gesture).second) {
          ++gestures[scenario];
          if (!SizeClass(l.target).empty())
            ++object_gestures_by_size[scenario][SizeClass(l.target)];
        }
      }
    }
    // SEPO's protocol: the dominant hand points (meta.yml handedness, else the label's hand).
    const dataset::Hand dominant = take.meta->handedness;
    sepo::SelectionStateMachine machine(sepo.selection), cascade_machine(sepo.selection);
    std::set<std::int64_t> done, done_cascade;  // gestures already selected
    // The label of the last gesture seen, so a confirmation just after the labelled hold still
    // belongs to its gesture.
    const dataset::LabelRow* last_gesture = nullptr;
    for (std::size_t i = 0; i < take.tracks.size(); ++i) {
      const auto& row = take.tracks[i];
      const auto f = frames.find(row.frame);
      const auto l = labels.find(row.frame);
      if (f == frames.end() || l == labels.end()) continue;
      if (l->second->gesture) last_gesture = l->second;
      const dataset::Hand hand = dominant != dataset::Hand::kNone ? dominant : l->second->hand;
      sepo::SelectionInput in;
      in.parts = direction::BodyParts::FromTrackRow(row);
      in.pointing_hand = hand;
      // The cascade's phase drives a second machine whose selections are only counted.
      in.phase = f->second->phase;
      in.pointing_hand = f->second->pointing_hand;
      if (cascade_machine.Step(in).event == sepo::SelectionEvent::kSelectionConfirmed &&
          last_gesture && last_gesture->gesture)
        done_cascade.insert(*last_gesture->gesture);
      in.phase = l->second->phase;
      in.pointing_hand = hand;
      const sepo::SelectionResult r = machine.Step(in);
      if (r.event != sepo::SelectionEvent::kSelectionConfirmed || last_gesture == nullptr) continue;
      const dataset::LabelRow& label = *last_gesture;
      if (!label.target_point || !done.insert(*label.gesture).second) continue;
      direction::DirectionInput input;
      input.parts = in.parts;
      input.pointing_hand = hand;
      for (const auto& [name, index] : estimators) {
        Selection s;
        s.subject = take.subject;
        s.target = label.target;
        s.target_point = *label.target_point;
        // head_hand and elbow_hand with the dominant hand (SEPO's LHH, LEH); `default` as the
        // runner computed it (its hand and mapped hand come from the cascade).
        std::optional<direction::Ray> ray;
        if (const auto e = lines.find(name); e != lines.end()) {
          ray = e->second->Estimate(input);
        } else if (index >= 0) {
          ray = f->second->rays[index];
        }
        if (ray) {
          if (const auto hit = direction::FindHitPoint(grid, *ray, sepo.hit)) s.hit = hit->p;
        }
        selected[scenario][name].push_back(s);
      }
    }
    cascade_selections[scenario] += static_cast<int>(done_cascade.size());
  }

  // Object boxes by id (object ids with a size class are unique per SEPO scene).
  std::map<std::string, const dataset::SceneObject*> boxes;
  for (const dataset::Take& take : dataset.takes) {
    for (const auto& o : dataset.SceneOf(take).objects) boxes.emplace(o.id, &o);
  }
  auto score = [&](const std::vector<const Selection*>& sel, int n_gestures,
                   const std::map<std::string, int>& objects_by_size) {
    SepoFigures out;
    out.gestures = n_gestures;
    out.selections = static_cast<int>(sel.size());
    double sum = 0;
    std::map<std::pair<std::string, std::string>, std::vector<Eigen::Vector3d>> groups;
    std::map<std::string, int> hits;
    int object_hits = 0;
    for (const Selection* s : sel) {
      if (IsGridTarget(s->target) && s->hit) {
        ++out.grid_hits;
        sum += (*s->hit - s->target_point).norm();
        groups[{s->subject, s->target}].push_back(*s->hit);
      }
      const std::string size = SizeClass(s->target);
      const auto box = boxes.find(s->target);
      if (!size.empty() && s->hit && box != boxes.end() &&
          OnBox(*box->second, *s->hit, sepo.object_tolerance_m)) {
        ++hits[size];
        ++object_hits;
      }
    }
    if (out.grid_hits > 0) out.accuracy_cm = 100.0 * sum / out.grid_hits;
    // SEPO's precision: the mean distance of repeated hits from their mean.
    double spread = 0;
    int n_groups = 0;
    for (const auto& [key, points] : groups) {
      if (points.size() < 2) continue;
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& h : points) mean += h;
      mean /= static_cast<double>(points.size());
      double d = 0;
      for (const auto& h : points) d += (h - mean).norm();
      spread += d / static_cast<double>(points.size());
      ++n_groups;
    }
    if (n_groups > 0) out.precision_cm = 100.0 * spread / n_groups;
    // Hit rate over the labelled object gestures: an unselected gesture is a miss.
    for (const auto& [size, n] : objects_by_size) out.object_gestures += n;
    if (out.object_gestures > 0)
      out.hit_rate = static_cast<double>(object_hits) / out.object_gestures;
    for (const char* size : kSizes) {
      const auto n = objects_by_size.find(size);
      out.hit_rate_by_size[size] =
          n != objects_by_size.end() && n->second > 0
              ? std::optional<double>(static_cast<double>(hits[size]) / n->second)
              : std::nullopt;
    }
    return out;
  };
  SepoReport report;
  std::map<std::string, std::vector<const Selection*>> overall;
  int all_gestures = 0;
  std::map<std::string, int> all_by_size;
  for (const char* scenario : kScenarios) {
    if (!gestures.count(scenario)) continue;
    all_gestures += gestures[scenario];
    for (const auto& [size, n] : object_gestures_by_size[scenario]) all_by_size[size] += n;
    for (const auto& entry : estimators) {
      const std::string& name = entry.first;
      std::vector<const Selection*> sel;
      for (const auto& s : selected[scenario][name]) sel.push_back(&s);
      overall[name].insert(overall[name].end(), sel.begin(), sel.end());
      report[scenario][name] = score(sel, gestures[scenario], object_gestures_by_size[scenario]);
      report[scenario][name].cascade_selections = cascade_selections[scenario];
    }
  }
  if (!report.empty()) {
    int all_cascade = 0;
    for (const auto& [scenario, n] : cascade_selections) all_cascade += n;
    for (const auto& [name, sel] : overall) {
      report["overall"][name] = score(sel, all_gestures, all_by_size);
      report["overall"][name].cascade_selections = all_cascade;
    }
  }
  return report;
}

nlohmann::json SepoToJson(const SepoReport& report) {
  if (report.empty()) return nullptr;
  auto opt = [](const std::optional<double>& v) {
    return v ? nlohmann::json(std::round(*v * 1000) / 1000) : nlohmann::json(nullptr);
  };
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [scenario, by_estimator] : report) {
    for (const auto& [name, f] : by_estimator) {
      nlohmann::json e;
      e["accuracy_cm"] = opt(f.accuracy_cm);
      e["precision_cm"] = opt(f.precision_cm);
      e["hit_rate"] = opt(f.hit_rate);
      nlohmann::json sizes;
      for (const auto& [size, v] : f.hit_rate_by_size) sizes[size] = opt(v);
      e["hit_rate_by_size"] = sizes;
      e["gestures"] = f.gestures;
      e["selections"] = f.selections;
      e["cascade_selections"] = f.cascade_selections;
      e["grid_hits"] = f.grid_hits;
      e["object_gestures"] = f.object_gestures;
      j[scenario][name] = e;
    }
  }
  return j;
}

nlohmann::json AddSepoToReport(const std::filesystem::path& report_dir,
                               const dataset::Dataset& dataset, const EvalSummary& summary,
                               const EvalOptions& options) {
  const nlohmann::json sepo = SepoToJson(EvaluateSepo(dataset, summary, options));
  if (sepo.is_null()) return sepo;
  const std::filesystem::path path = report_dir / "report.json";
  std::ifstream in(path);
  if (!in) throw FileError(path.string(), "", "cannot read the report to add `sepo`");
  nlohmann::json report;
  try {
    in >> report;
  } catch (const std::exception& e) {
    throw FileError(path.string(), "", std::string("not JSON: ") + e.what());
  }
  report["sepo"] = sepo;
  WriteFileAtomically(path, report.dump(2) + "\n");
  return sepo;
}

}  // namespace pointing::eval
