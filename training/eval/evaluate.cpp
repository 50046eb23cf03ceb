#include "eval/evaluate.h"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <mutex>
#include <numbers>
#include <set>
#include <sstream>
#include <thread>

#include "common/check.h"
#include "pipeline/cascade_provider.h"
#include "pipeline/recognizer.h"

namespace pointing::eval {
namespace {

using dataset::Phase;
using dataset::Task;
using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

bool Labelled(const dataset::Take& take) { return take.labels && !take.labels->empty(); }

std::string SessionOf(const dataset::Take& take) {
  if (!take.meta) return {};
  const auto it = take.meta->extra.find("session");
  return it == take.meta->extra.end() ? std::string() : it->second;
}

// The screen a virtual-mouse label points at: the named one, else the only screen of the scene.
const dataset::SceneObject* ScreenOf(const dataset::LabelRow& label, const dataset::Scene& scene) {
  if (const auto* named = scene.Find(label.target);
      named && named->kind == dataset::SceneObject::Kind::kScreen) {
    return named;
  }
  const dataset::SceneObject* only = nullptr;
  for (const auto& object : scene.objects) {
    if (object.kind != dataset::SceneObject::Kind::kScreen) continue;
    if (only) return nullptr;
    only = &object;
  }
  return only;
}

}  // namespace

bool EvalOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& msg) {
    if (why) *why = msg;
    return false;
  };
  if (EstimatorIndex(default_estimator) < 0) {
    std::string known;
    for (auto n : kEstimators) known += (known.empty() ? "" : ", ") + std::string(n);
    return fail("default_estimator '" + default_estimator + "' is not one of " + known);
  }
  if (threads < 1) return fail("threads must be >= 1");
  if (!(bin_deg > 0 && bin_deg <= 180)) return fail("bin_deg must be in (0, 180]");
  std::string sub;
  if (!estimators.IsValid(&sub)) return fail("estimators: " + sub);
  if (!task.IsValid(&sub)) return fail("task: " + sub);
  if (!training.hemisphere.IsValid(&sub)) return fail("stage 1: " + sub);
  if (!(cascade.decision_lag_s >= 0 && cascade.decision_lag_s <= 10))
    return fail("cascade.decision_lag_s must be in [0, 10] s");
  return true;
}

TakeRecord EvaluateTake(const dataset::Dataset& data, const dataset::Take& take,
                        const Models& models, const EvalOptions& options) {
  POINTING_CHECK(Labelled(take), "EvaluateTake: take " + take.dir.string() + " has no labels");
  POINTING_CHECK(models.hemisphere && models.spotting, "EvaluateTake: both models are needed");
  const dataset::Scene& scene = data.SceneOf(take);
  std::string why;
  POINTING_CHECK(options.IsValid(&why), "EvalOptions: " + why);
  const int default_index = EstimatorIndex(options.default_estimator);

  std::array<std::unique_ptr<direction::DirectionEstimator>, kEstimatorCount> estimators;
  for (int e = 0; e < kEstimatorCount; ++e) {
    estimators[e] = direction::MakeEstimator(kEstimators[e], options.estimators);
  }
  std::map<std::int64_t, const dataset::LabelRow*> labels;
  for (const auto& label : *take.labels) labels[label.frame] = &label;

  const std::vector<hmm::CascadeOutput> outputs =
      training::RunCascade(data, take, models, options.training, options.cascade);
  // Each decision is about the frame at its phase_time_s (later than that with a decision lag):
  // a frame takes the newest decision about the latest decided frame at or before it.
  std::map<double, std::pair<Phase, double>> decisions;  // phase_time_s -> (phase, known at)
  for (const hmm::CascadeOutput& out : outputs)
    decisions[out.phase_time_s] = {static_cast<Phase>(static_cast<int>(out.phase)), out.time_s};
  TakeRecord record;
  record.subject = take.subject;
  record.take = take.name;
  record.session = SessionOf(take);
  record.has_elbows = take.has_elbows;
  record.frames.reserve(labels.size());

  for (std::size_t r = 0; r < take.tracks.size(); ++r) {
    const dataset::TrackRow& row = take.tracks[r];
    const hmm::CascadeOutput& out = outputs[r];
    const auto it = labels.find(row.frame);
    if (it == labels.end()) continue;
    const dataset::LabelRow& label = *it->second;

    FrameRecord f;
    f.frame = row.frame;
    f.time_s = row.time_s;
    f.label = label;
    // The robot's view of the cascade's output and its input rule, so both score the same rays.
    const pipeline::PhaseEstimate estimate = pipeline::ToPhaseEstimate(out);
    f.phase = Phase::kNonGesture;
    if (auto d = decisions.upper_bound(row.time_s + 1e-9); d != decisions.begin()) {
      --d;
      f.phase = d->second.first;
      f.phase_known_s = std::max(row.time_s, d->second.second);
    }
    f.carried = out.carried;
    f.pointing_hand = estimate.pointing_hand;
    f.log_likelihoods = estimate.log_likelihoods;

    direction::DirectionInput input =
        pipeline::MakeDirectionInput(row, estimate, options.estimators, &scene);
    if (options.oracle_hand && label.hand != dataset::Hand::kNone) input.pointing_hand = label.hand;
    for (int e = 0; e < kEstimatorCount; ++e) f.rays[e] = estimators[e]->Estimate(input);

    if (label.target_point && out.body) {
      // Fig. 15's axis: the true direction from the (estimated) pointing shoulder, arm frame.
      const Eigen::Vector3d d_arm =
          out.body->camera_R_arm.transpose() * (*label.target_point - out.body->shoulder_camera);
      if (d_arm.norm() > 1e-9) {
        const Eigen::Vector3d u = d_arm.normalized();
        f.true_azimuth_arm_deg = std::atan2(u.z(), u.x()) * 180.0 / std::numbers::pi;
        f.true_elevation_arm_deg =
            std::acos(std::clamp(-u.y(), -1.0, 1.0)) * 180.0 / std::numbers::pi;
      }
    }

    if (label.phase == Phase::kPointTo) {
      const std::optional<direction::Ray>& ray = f.rays[default_index];
      if (label.task == Task::kTargetSelection) {
        f.selected_target = std::string();
        if (ray) {
          const direction::TaskResolution resolved =
              direction::ResolveTask(*ray, scene, options.task);
          if (const auto* target = resolved.target()) f.selected_target = target->id;
        }
      } else if (label.task == Task::kVirtualMouse && ray && label.target_point) {
        if (const auto* screen = ScreenOf(label, scene)) {
          // Distance on the screen's plane (through the labelled point, which lies on its face).
          if (const auto hit = direction::IntersectPlane(*ray, *label.target_point, screen->normal,
                                                         options.task.max_object_distance_m)) {
            f.cursor_error_m = (*hit - *label.target_point).norm();
          }
        }
      } else if (label.task == Task::kRobotGuidance && ray && label.target_point) {
        if (const auto hit = direction::IntersectPlane(*ray, scene.floor_point, scene.floor_normal,
                                                       options.task.max_floor_distance_m)) {
          f.guidance_error_m = (*hit - *label.target_point).norm();
        }
      }
    }
    record.frames.push_back(std::move(f));
  }
  return record;
}

std::vector<std::string> CheckDataset(const dataset::Dataset& dataset) {
  std::vector<std::string> warnings;
  std::map<std::string, int> labelled_takes;
  for (const auto& take : dataset.takes) {
    if (!Labelled(take)) {
      warnings.push_back("skipping " + take.dir.string() +
                         ": no labels.csv (or no labelled frame)");
      continue;
    }
    ++labelled_takes[take.subject];
  }
  POINTING_CHECK(!labelled_takes.empty(),
                 "dataset " + dataset.root.string() + " has no labelled take to evaluate");
  for (const auto& [subject, n] : labelled_takes) {
    if (n == 1) {
      warnings.push_back("subject " + subject + " has a single labelled take (" +
                         (dataset.root / subject).string() +
                         "); its fold tests on that take alone");
    }
  }
  return warnings;
}

namespace {

std::vector<std::string> LabelledSubjects(const dataset::Dataset& dataset) {
  std::set<std::string> subjects;
  for (const auto& take : dataset.takes) {
    if (Labelled(take)) subjects.insert(take.subject);
  }
  return {subjects.begin(), subjects.end()};
}

// Runs `work(i)` for i in [0, n) on `threads` threads; rethrows the first exception.
void ParallelFor(int n, int threads, const std::function<void(int)>& work) {
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex mutex;
  auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        work(i);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  const int count = std::max(1, std::min(threads, n));
  for (int t = 1; t < count; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

FoldResult TestSubject(const dataset::Dataset& dataset, const std::string& subject,
                       const Models& models, const EvalOptions& options) {
  FoldResult fold;
  fold.subject = subject;
  const auto t0 = Clock::now();
  for (const auto& take : dataset.takes) {
    if (take.subject != subject || !Labelled(take)) continue;
    fold.takes.push_back(EvaluateTake(dataset, take, models, options));
  }
  fold.test_s = SecondsSince(t0);
  MetricsOptions mo;
  mo.default_estimator = EstimatorIndex(options.default_estimator);
  fold.metrics = ComputeMetrics(fold.takes, mo);
  return fold;
}

void Finish(EvalSummary* summary, const EvalOptions& options) {
  std::vector<const TakeRecord*> all;
  for (const auto& fold : summary->folds) {
    for (const auto& take : fold.takes) all.push_back(&take);
  }
  MetricsOptions mo;
  mo.default_estimator = EstimatorIndex(options.default_estimator);
  summary->overall = ComputeMetrics(all, mo);
  summary->per_direction = PerDirection(all, options.bin_deg);
}

void Validate(const EvalOptions& options) {
  std::string why;
  POINTING_CHECK(options.IsValid(&why), "EvalOptions: " + why);
}

}  // namespace

Trainer MakeTrainer(const training::TrainOptions& options) {
  return [options](const dataset::Dataset& data, const std::vector<std::string>& subjects) {
    training::TrainOptions fold = options;
    fold.subjects = subjects;
    fold.exclude_subjects.clear();
    training::TrainingSummary summary;
    return training::Train(data, fold, &summary);
  };
}

EvalSummary CrossValidate(const dataset::Dataset& dataset, const Trainer& train,
                          const EvalOptions& options) {
  Validate(options);
  POINTING_CHECK(static_cast<bool>(train), "CrossValidate needs a trainer");
  const auto t0 = Clock::now();
  EvalSummary summary;
  summary.cross_validation = true;
  summary.warnings = CheckDataset(dataset);
  summary.subjects = LabelledSubjects(dataset);
  POINTING_CHECK(summary.subjects.size() >= 2,
                 "leave-one-subject-out needs at least 2 subjects with labelled takes in " +
                     dataset.root.string() + " (found " + std::to_string(summary.subjects.size()) +
                     ")");
  const int n = static_cast<int>(summary.subjects.size());
  summary.folds.resize(n);
  ParallelFor(n, options.threads, [&](int i) {
    const std::string& held_out = summary.subjects[i];
    std::vector<std::string> training;
    for (const auto& s : summary.subjects) {
      if (s != held_out) training.push_back(s);
    }
    const auto t_train = Clock::now();
    const Models models = train(dataset, training);
    const double train_s = SecondsSince(t_train);
    summary.folds[i] = TestSubject(dataset, held_out, models, options);
    summary.folds[i].train_s = train_s;
    spdlog::info("fold {}: trained in {:.1f} s, tested in {:.1f} s, prr {}", held_out, train_s,
                 summary.folds[i].test_s,
                 summary.folds[i].metrics.prr ? fmt::format("{:.3f}", *summary.folds[i].metrics.prr)
                                              : "null");
  });
  Finish(&summary, options);
  summary.seconds = SecondsSince(t0);
  return summary;
}

EvalSummary ScoreModels(const dataset::Dataset& dataset, const Models& models,
                        const EvalOptions& options) {
  Validate(options);
  POINTING_CHECK(models.hemisphere && models.spotting, "ScoreModels needs both models");
  const auto t0 = Clock::now();
  EvalSummary summary;
  summary.warnings = CheckDataset(dataset);
  summary.subjects = LabelledSubjects(dataset);
  const int n = static_cast<int>(summary.subjects.size());
  summary.folds.resize(n);
  ParallelFor(n, options.threads, [&](int i) {
    summary.folds[i] = TestSubject(dataset, summary.subjects[i], models, options);
  });
  Finish(&summary, options);
  summary.seconds = SecondsSince(t0);
  return summary;
}

std::string EvalSummary::BriefReport() const {
  auto pct = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.1f} %", 100.0 * *v) : std::string("null");
  };
  auto num = [](const std::optional<double>& v, const char* unit) {
    return v ? fmt::format("{:.2f} {}", *v, unit) : std::string("null");
  };
  const auto& d = overall.direction_error_deg;
  std::ostringstream s;
  s << (cross_validation ? "leave-one-subject-out" : "given models") << ", " << subjects.size()
    << " subjects, " << overall.frames << " frames, " << fmt::format("{:.1f}", seconds)
    << " s: prr " << pct(overall.prr) << ", tsr " << pct(overall.tsr) << ", move_to recall "
    << pct(overall.confusion[1][1]) << ", default error large "
    << num(d.at("large").at("default"), "deg") << " / small "
    << num(d.at("small").at("default"), "deg") << ", delay " << num(overall.delay_s, "s");
  return s.str();
}

}  // namespace pointing::eval
