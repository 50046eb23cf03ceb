#include "training/training.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "common/atomic_file.h"
#include "common/check.h"
#include "hmm/body.h"
#include "hmm/model_io.h"
#include "pipeline/cascade_provider.h"

namespace pointing::training {
namespace {

std::unordered_map<std::int64_t, const dataset::LabelRow*> LabelsByFrame(
    const dataset::Take& take) {
  std::unordered_map<std::int64_t, const dataset::LabelRow*> by_frame;
  if (take.labels)
    for (const auto& l : *take.labels) by_frame[l.frame] = &l;
  return by_frame;
}

// Where the line from `head` towards `target` leaves the sphere (centre, radius); nullopt if the
// head lies outside the sphere and the line misses it.
std::optional<Eigen::Vector3d> ExitPoint(const Eigen::Vector3d& head, const Eigen::Vector3d& target,
                                         const Eigen::Vector3d& centre, double radius) {
  Eigen::Vector3d d = target - head;
  if (d.norm() < 1e-9) return std::nullopt;
  d.normalize();
  const Eigen::Vector3d m = head - centre;
  const double b = m.dot(d);
  const double c = m.squaredNorm() - radius * radius;
  const double disc = b * b - c;
  if (disc < 0) return std::nullopt;
  const double s = -b + std::sqrt(disc);
  if (s <= 0) return std::nullopt;
  return head + s * d;
}

}  // namespace

std::string FeatureSetName(const hmm::SpottingOptions& o) {
  if (!o.observed_hand) return "paper";
  if (!o.observed_velocity) return "observed_hand";
  if (!o.observed_speed) return "observed_velocity";
  return o.observed_lookahead ? "observed_lookahead" : "observed_speed";
}

bool SetFeatureSet(const std::string& name, hmm::SpottingOptions* o) {
  POINTING_CHECK(o != nullptr, "SetFeatureSet: null options");
  int rows = 0;
  for (const char* n :
       {"paper", "observed_hand", "observed_velocity", "observed_speed", "observed_lookahead"}) {
    if (name == n) break;
    ++rows;
  }
  if (rows == 5) return false;
  o->observed_hand = rows >= 1;
  o->observed_velocity = rows >= 2;
  o->observed_speed = rows >= 3;
  o->observed_lookahead = rows >= 4;
  return true;
}

std::optional<std::array<int, hmm::kPhaseCount>> ParseClassComponents(const std::string& text) {
  std::array<int, hmm::kPhaseCount> out{};
  std::stringstream ss(text);
  std::string item;
  int n = 0;
  while (std::getline(ss, item, ',')) {
    if (n == hmm::kPhaseCount || item.empty()) return std::nullopt;
    std::size_t used = 0;
    try {
      out[n] = std::stoi(item, &used);
    } catch (const std::exception&) {
      return std::nullopt;
    }
    if (used != item.size() || out[n] < 0) return std::nullopt;
    ++n;
  }
  if (n != hmm::kPhaseCount || (!text.empty() && text.back() == ',')) return std::nullopt;
  return out;
}

hmm::Phase ToPhase(dataset::Phase phase) {
  return static_cast<hmm::Phase>(static_cast<int>(phase));
}

hmm::Hand ToHand(dataset::Hand hand) {
  switch (hand) {
    case dataset::Hand::kLeft:
      return hmm::Hand::kLeft;
    case dataset::Hand::kRight:
      return hmm::Hand::kRight;
    default:
      return hmm::Hand::kNone;
  }
}

hmm::BodyOptions BodyOptionsFor(const dataset::Dataset& data, const dataset::Take& take,
                                const TrainOptions& options) {
  hmm::BodyOptions body = pipeline::BodyOptionsFor(data.SceneOf(take), options.body);
  if (take.meta) {
    if (options.use_meta_height && take.meta->height_m) body.height_m = take.meta->height_m;
    if (options.use_meta_handedness) body.handedness = ToHand(take.meta->handedness);
    // SEPO's protocol: the other hand raised over the shoulder confirms (docs/dataset-format.md).
    if (const auto it = take.meta->extra.find("confirm");
        it != take.meta->extra.end() && it->second == "raise-other-hand")
      body.confirming_raise_deg = hmm::kSepoConfirmingRaiseDeg;
  }
  return body;
}

std::vector<const dataset::Take*> SelectTakes(const dataset::Dataset& data,
                                              const TrainOptions& options,
                                              std::vector<std::string>* skipped) {
  const std::set<std::string> want(options.subjects.begin(), options.subjects.end());
  const std::set<std::string> drop(options.exclude_subjects.begin(),
                                   options.exclude_subjects.end());
  // A misspelt name would silently select nothing, or (excluded) leave a test subject in the
  // training set.
  std::set<std::string> present;
  for (const auto& take : data.takes) present.insert(take.subject);
  for (const auto& [field, names] : {std::pair{"subjects", &want}, {"exclude_subjects", &drop}}) {
    for (const auto& name : *names) {
      if (present.count(name)) continue;
      std::string has;
      for (const auto& p : present) has += (has.empty() ? "" : ", ") + p;
      throw std::invalid_argument("TrainOptions." + std::string(field) + ": no subject '" + name +
                                  "' in the dataset " + data.root.string() + " (it has: " + has +
                                  ")");
    }
  }
  std::vector<const dataset::Take*> out;
  for (const auto& take : data.takes) {
    if (!want.empty() && !want.count(take.subject)) continue;
    if (drop.count(take.subject)) continue;
    if (!take.labels) {
      if (skipped)
        skipped->push_back(take.subject + "/" + take.name + ": no labels.csv (unlabelled)");
      continue;
    }
    out.push_back(&take);
  }
  return out;
}

std::vector<hmm::HemisphereSample> HemisphereSamples(const dataset::Take& take,
                                                     const hmm::BodyOptions& body,
                                                     const hmm::HemisphereOptions& options) {
  std::vector<hmm::HemisphereSample> samples;
  if (!take.labels) return samples;
  const auto labels = LabelsByFrame(take);
  const hmm::HemisphereGrid grid;
  hmm::BodyEstimator estimator(body);
  for (const auto& row : take.tracks) {
    const hmm::BodyFrame frame = pipeline::ToBodyFrame(row);
    const auto est = estimator.Update(frame);  // every row, so the height filter sees them all
    const auto it = labels.find(row.frame);
    if (!est || it == labels.end()) continue;
    const dataset::LabelRow& label = *it->second;
    if (label.phase != dataset::Phase::kPointTo || !label.target_point) continue;
    const hmm::Hand hand = ToHand(label.hand);
    if (hand == hmm::Hand::kNone || !frame.head_camera) continue;
    const auto& observed =
        hand == hmm::Hand::kLeft ? frame.left_hand_camera : frame.right_hand_camera;
    if (!observed) continue;
    const Eigen::Vector3d& shoulder = est->Shoulder(hand);
    const Eigen::Matrix3d r = est->ArmFrame(hand);
    const double radius = est->arm_length_m;
    const Eigen::Vector3d head = est->head_camera.value_or(*frame.head_camera);
    const auto ideal =
        ExitPoint(head, *label.target_point, shoulder, options.direction_radius * radius);
    if (!ideal) continue;
    hmm::HemisphereSample s;
    s.observation_arm = r.transpose() * (*observed - shoulder) / radius;
    s.state = grid.Nearest(r.transpose() * (*ideal - shoulder));
    s.small = label.scale == dataset::Scale::kSmall;
    samples.push_back(s);
  }
  return samples;
}

void SpottingWindows(const dataset::Take& take, const hmm::BodyOptions& body,
                     const std::shared_ptr<const hmm::HemisphereModel>& stage1,
                     const hmm::SpottingOptions& options,
                     std::array<std::vector<hmm::Sequence>, hmm::kPhaseCount>* windows,
                     bool whole_windows_only) {
  if (!take.labels) return;
  const auto labels = LabelsByFrame(take);
  hmm::CascadeOptions co;
  co.body = body;
  hmm::Cascade cascade(stage1, nullptr, co, options);
  // Time of the latest phase change (or unlabelled frame) seen so far.
  double segment_start_s = -std::numeric_limits<double>::infinity();
  std::optional<dataset::Phase> previous;
  const double window_s = options.window_frames() / options.model_fps;
  // (phase, segment start) of the rows by time: a lookahead window is about an older frame.
  std::map<double, std::pair<std::optional<dataset::Phase>, double>> by_time;
  for (const auto& row : take.tracks) {
    hmm::CascadeOutput out = cascade.Process(pipeline::ToBodyFrame(row));
    const auto it = labels.find(row.frame);
    const std::optional<dataset::Phase> phase =
        it == labels.end() ? std::nullopt : std::optional(it->second->phase);
    if (phase != previous) segment_start_s = row.time_s;
    previous = phase;
    by_time[row.time_s] = {phase, segment_start_s};
    if (!out.window) continue;
    const auto about = by_time.find(out.window_time_s);
    if (about == by_time.end() || !about->second.first) continue;
    // The window's first sample lies window_s before its frame (its velocity one step more).
    if (whole_windows_only && out.window_time_s - window_s < about->second.second - 1e-6) continue;
    (*windows)[static_cast<int>(ToPhase(*about->second.first))].push_back(std::move(*out.window));
  }
}

std::string TrainingSummary::Report() const {
  std::ostringstream os;
  os << "takes used: " << takes_used << ", skipped: " << skipped.size()
     << ", subjects: " << subjects.size() << "\n";
  os << "gestures per phase:";
  for (const auto& [k, v] : gestures_per_phase) os << " " << k << "=" << v;
  os << "\npoint_to gestures per scale:";
  for (const auto& [k, v] : gestures_per_scale) os << " " << k << "=" << v;
  os << "\nstage 1: " << hemisphere_samples << " point_to samples, " << hemisphere.message << ", "
     << hemisphere.total_iterations << " EM iterations, log-likelihood "
     << hemisphere.log_likelihood
     << (shoulder_columns ? ", shoulders from the rows" : ", shoulders from the head")
     << "\nstage 2: " << spotting.BriefReport() << "\n";
  for (int c = 0; c < hmm::kPhaseCount; ++c) {
    const auto& bw = spotting.baum_welch[c];
    os << "  " << hmm::PhaseName(static_cast<hmm::Phase>(c)) << ": " << bw.iterations
       << " Baum-Welch iterations, final log-likelihood "
       << (bw.log_likelihood.empty() ? 0.0 : bw.log_likelihood.back()) << "\n";
  }
  os << "time: " << seconds << " s";
  return os.str();
}

Models Train(const dataset::Dataset& data, const TrainOptions& options, TrainingSummary* summary,
             const std::function<void(int, int)>& progress) {
  const auto start = std::chrono::steady_clock::now();
  TrainingSummary local;
  TrainingSummary& s = summary ? *summary : local;
  s = TrainingSummary{};
  const std::vector<const dataset::Take*> takes = SelectTakes(data, options, &s.skipped);
  POINTING_CHECK(!takes.empty(), "no labelled take selected for training");
  s.takes_used = static_cast<int>(takes.size());
  std::set<std::string> subjects;
  for (const auto* t : takes) subjects.insert(t->subject);
  s.subjects.assign(subjects.begin(), subjects.end());
  for (const auto* t : takes) {
    const auto& labels = *t->labels;
    for (size_t i = 0; i < labels.size(); ++i) {
      if (i > 0 && labels[i].phase == labels[i - 1].phase &&
          labels[i].frame == labels[i - 1].frame + 1)
        continue;  // inside a segment
      s.gestures_per_phase[std::string(dataset::ToString(labels[i].phase))]++;
      if (labels[i].phase == dataset::Phase::kPointTo)
        s.gestures_per_scale[std::string(dataset::ToString(labels[i].scale))]++;
    }
  }
  const int total = 2 * static_cast<int>(takes.size()) + 2;
  int done = 0;
  auto tick = [&] {
    ++done;
    if (progress) progress(done, total);
  };

  std::vector<hmm::HemisphereSample> samples;
  for (const auto* t : takes) {
    auto more = HemisphereSamples(*t, BodyOptionsFor(data, *t, options), options.hemisphere);
    samples.insert(samples.end(), more.begin(), more.end());
    tick();
  }
  s.hemisphere_samples = static_cast<int>(samples.size());
  hmm::HemisphereModel trained =
      hmm::HemisphereModel::Train(samples, options.hemisphere, &s.hemisphere);
  // The body estimate took the rows' shoulders wherever they had them (HemisphereSamples); the
  // models say so, and the cascade below and at run time then uses them as well.
  trained.set_shoulder_columns(std::any_of(takes.begin(), takes.end(), [](const auto* t) {
    return std::any_of(t->tracks.begin(), t->tracks.end(), [](const dataset::TrackRow& row) {
      return (row.left_shoulder && row.left_shoulder->allFinite()) ||
             (row.right_shoulder && row.right_shoulder->allFinite());
    });
  }));
  s.shoulder_columns = trained.shoulder_columns();
  auto stage1 = std::make_shared<const hmm::HemisphereModel>(std::move(trained));
  tick();

  std::array<std::vector<hmm::Sequence>, hmm::kPhaseCount> windows;
  for (const auto* t : takes) {
    SpottingWindows(*t, BodyOptionsFor(data, *t, options), stage1, options.spotting, &windows,
                    options.whole_windows_only);
    tick();
  }
  if (options.max_windows_per_class > 0) {
    for (auto& w : windows) {
      const size_t limit = static_cast<size_t>(options.max_windows_per_class);
      if (w.size() <= limit) continue;
      std::vector<hmm::Sequence> kept;
      kept.reserve(limit);
      for (size_t i = 0; i < limit; ++i) kept.push_back(std::move(w[i * w.size() / limit]));
      w = std::move(kept);
    }
  }
  hmm::SpottingOptions spotting = options.spotting;
  if (options.class_prior_from_data) {
    std::array<double, hmm::kPhaseCount> frames{};
    for (const auto* t : takes)
      for (const auto& l : *t->labels) frames[static_cast<int>(l.phase)] += 1.0;
    const double total = frames[0] + frames[1] + frames[2];
    for (int c = 0; c < hmm::kPhaseCount; ++c)
      spotting.log_prior[c] = std::log(std::max(frames[c], 1.0) / std::max(total, 1.0));
  }
  if (options.network_from_data) {
    // Segment lengths and class switches of the training labels (the network decision).
    std::array<double, hmm::kPhaseCount> seconds{}, segments{};
    std::array<std::array<double, hmm::kPhaseCount>, hmm::kPhaseCount> switches{};
    for (const auto* t : takes) {
      const auto& labels = *t->labels;
      if (t->tracks.size() < 2) continue;
      const double period = (t->tracks.back().time_s - t->tracks.front().time_s) /
                            static_cast<double>(t->tracks.size() - 1);
      for (std::size_t i = 0; i < labels.size(); ++i) {
        const int c = static_cast<int>(labels[i].phase);
        seconds[c] += period;
        const bool last = i + 1 == labels.size() || labels[i + 1].phase != labels[i].phase;
        if (!last) continue;
        segments[c] += 1.0;
        if (i + 1 < labels.size()) switches[c][static_cast<int>(labels[i + 1].phase)] += 1.0;
      }
    }
    for (int c = 0; c < hmm::kPhaseCount; ++c) {
      if (segments[c] > 0) spotting.network.mean_segment_s[c] = seconds[c] / segments[c];
      double row = 0.0;
      for (int d = 0; d < hmm::kPhaseCount; ++d) row += d == c ? 0.0 : switches[c][d];
      if (row <= 0) continue;
      for (int d = 0; d < hmm::kPhaseCount; ++d)
        spotting.network.switch_probability[c][d] = d == c ? 0.0 : switches[c][d] / row;
    }
  }
  auto stage2 = std::make_shared<const hmm::SpottingModel>(
      hmm::SpottingModel::Train(windows, spotting, &s.spotting));
  tick();
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Models{stage1, stage2};
}

void SaveModels(const std::filesystem::path& models_dir, const Models& models) {
  POINTING_CHECK(models.hemisphere && models.spotting, "both stages are needed to save models");
  CreateOutputFolder(models_dir, "models");
  hmm::SaveHemisphereModel(models_dir / hmm::kHemisphereFile, *models.hemisphere);
  hmm::SaveSpottingModel(models_dir / hmm::kSpottingFile, *models.spotting);
}

Models LoadModels(const std::filesystem::path& models_dir) {
  Models m;
  m.hemisphere = std::make_shared<const hmm::HemisphereModel>(
      hmm::LoadHemisphereModel(models_dir / hmm::kHemisphereFile));
  m.spotting = std::make_shared<const hmm::SpottingModel>(
      hmm::LoadSpottingModel(models_dir / hmm::kSpottingFile));
  return m;
}

std::vector<hmm::CascadeOutput> RunCascade(const dataset::Dataset& data, const dataset::Take& take,
                                           const Models& models, const TrainOptions& options,
                                           const hmm::CascadeOptions& run) {
  hmm::CascadeOptions co = run;
  co.body = BodyOptionsFor(data, take, options);
  hmm::Cascade cascade(models.hemisphere, models.spotting, co);
  std::vector<hmm::CascadeOutput> out;
  out.reserve(take.tracks.size());
  for (const auto& row : take.tracks) {
    out.push_back(cascade.Process(pipeline::ToBodyFrame(row)));
    out.back().window.reset();  // keep memory small
  }
  return out;
}

}  // namespace pointing::training
