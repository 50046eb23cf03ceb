#include "eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/check.h"
#include "common/stats.h"

namespace pointing::eval {
namespace {

using dataset::Phase;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

struct Mean {
  double sum = 0;
  std::int64_t n = 0;
  void Add(double v) {
    sum += v;
    ++n;
  }
  std::optional<double> Value() const {
    return n > 0 ? std::optional<double>(sum / static_cast<double>(n)) : std::nullopt;
  }
};

std::optional<double> Fraction(std::int64_t hits, std::int64_t total) {
  if (total <= 0) return std::nullopt;
  return static_cast<double>(hits) / static_cast<double>(total);
}

int ScaleIndex(dataset::Scale scale) {
  switch (scale) {
    case dataset::Scale::kLarge:
      return 0;
    case dataset::Scale::kSmall:
      return 1;
    default:
      return -1;
  }
}

double WrapDeg(double a) {
  while (a > 180.0) a -= 360.0;
  while (a < -180.0) a += 360.0;
  return a;
}

}  // namespace

int EstimatorIndex(std::string_view name) {
  for (int i = 0; i < kEstimatorCount; ++i) {
    if (kEstimators[i] == name) return i;
  }
  return -1;
}

std::optional<double> RayErrorDeg(const direction::Ray& ray, const Eigen::Vector3d& target_camera) {
  const Eigen::Vector3d to_target = target_camera - ray.origin;
  if (!(to_target.norm() > 1e-9) || !ray.direction.allFinite()) return std::nullopt;
  return direction::AngleDeg(ray.direction, to_target);
}

Eigen::Vector2d AzimuthElevationDeg(const Eigen::Vector3d& d) {
  const double azimuth = std::atan2(d.x(), d.z());
  const double elevation = std::atan2(-d.y(), std::hypot(d.x(), d.z()));
  return Eigen::Vector2d(azimuth, elevation) * kRadToDeg;
}

std::optional<double> RayErrorEq10Deg(const direction::Ray& ray,
                                      const Eigen::Vector3d& target_camera) {
  const Eigen::Vector3d to_target = target_camera - ray.origin;
  if (!(to_target.norm() > 1e-9) || !ray.direction.allFinite()) return std::nullopt;
  const Eigen::Vector2d est = AzimuthElevationDeg(ray.direction);
  const Eigen::Vector2d truth = AzimuthElevationDeg(to_target);
  return std::abs(WrapDeg(est.x() - truth.x())) + std::abs(est.y() - truth.y());
}

namespace {
std::vector<const TakeRecord*> Pointers(std::span<const TakeRecord> takes) {
  std::vector<const TakeRecord*> out;
  out.reserve(takes.size());
  for (const TakeRecord& t : takes) out.push_back(&t);
  return out;
}
}  // namespace

Metrics ComputeMetrics(std::span<const TakeRecord> takes, const MetricsOptions& options) {
  const auto pointers = Pointers(takes);
  return ComputeMetrics(std::span<const TakeRecord* const>(pointers), options);
}

Metrics ComputeMetrics(std::span<const TakeRecord* const> takes, const MetricsOptions& options) {
  POINTING_CHECK(options.default_estimator >= 0 && options.default_estimator < kEstimatorCount,
                 "MetricsOptions.default_estimator must index kEstimators");
  Metrics m;
  std::int64_t correct = 0;
  std::int64_t tsr_hits = 0, tsr_e2e_hits = 0;
  std::int64_t hand_hits = 0, hand_frames = 0;
  // [scale][estimator, then default]
  std::array<std::array<Mean, kEstimatorCount + 1>, 2> angle, eq10;
  Mean cursor, guidance;
  std::vector<double> delays;

  for (const TakeRecord* take : takes) {
    const auto& frames = take->frames;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const FrameRecord& f = frames[i];
      const int truth = static_cast<int>(f.label.phase);
      const int decided = static_cast<int>(f.phase);
      ++m.frames;
      ++m.confusion_counts[truth][decided];
      if (truth == decided) ++correct;

      if (f.label.phase != Phase::kPointTo) continue;
      if (f.label.hand != dataset::Hand::kNone) {
        ++hand_frames;
        if (f.pointing_hand == f.label.hand) ++hand_hits;
      }

      // Delay: at an onset, scan this point_to segment for the first point_to decision.
      const bool onset = i == 0 || frames[i - 1].label.phase != Phase::kPointTo ||
                         frames[i - 1].label.gesture != f.label.gesture;
      if (onset) {
        ++m.onsets;
        std::optional<double> delay;
        for (std::size_t j = i; j < frames.size() && frames[j].label.phase == Phase::kPointTo &&
                                frames[j].label.gesture == f.label.gesture;
             ++j) {
          if (frames[j].phase == Phase::kPointTo) {
            // A decision lag counts in full: the delay runs to when the decision is known.
            delay = frames[j].phase_known_s.value_or(frames[j].time_s) - f.time_s;
            break;
          }
        }
        if (delay) {
          delays.push_back(*delay);
        } else {
          ++m.missed_onsets;
        }
      }

      if (f.label.task == dataset::Task::kTargetSelection && f.selected_target) {
        ++m.tsr_frames;
        if (*f.selected_target == f.label.target) {
          ++tsr_hits;
          if (f.phase == Phase::kPointTo) ++tsr_e2e_hits;
        }
      }
      if (f.cursor_error_m) {
        cursor.Add(*f.cursor_error_m * 100.0);
      }
      if (f.guidance_error_m) {
        guidance.Add(*f.guidance_error_m);
      }

      const int s = ScaleIndex(f.label.scale);
      // Every estimator on the same frames: those where the pointing hand is seen (a carried
      // frame repeats an old ray; TSR, cursor and guidance still count it).
      if (s < 0 || !f.label.target_point || f.carried) continue;
      for (int e = 0; e < kEstimatorCount; ++e) {
        if (!f.rays[e]) continue;
        const auto a = RayErrorDeg(*f.rays[e], *f.label.target_point);
        const auto b = RayErrorEq10Deg(*f.rays[e], *f.label.target_point);
        if (!a || !b) continue;
        angle[s][e].Add(*a);
        eq10[s][e].Add(*b);
        if (e == options.default_estimator) {
          angle[s][kEstimatorCount].Add(*a);
          eq10[s][kEstimatorCount].Add(*b);
        }
      }
    }
  }

  m.prr = Fraction(correct, m.frames);
  for (int r = 0; r < kPhases; ++r) {
    std::int64_t row = 0;
    for (int c = 0; c < kPhases; ++c) row += m.confusion_counts[r][c];
    for (int c = 0; c < kPhases; ++c) m.confusion[r][c] = Fraction(m.confusion_counts[r][c], row);
  }
  m.tsr = Fraction(tsr_hits, m.tsr_frames);
  m.tsr_end_to_end = Fraction(tsr_e2e_hits, m.tsr_frames);
  for (int s = 0; s < 2; ++s) {
    const std::string scale(kScales[s]);
    for (int e = 0; e <= kEstimatorCount; ++e) {
      const std::string name = e < kEstimatorCount ? std::string(kEstimators[e]) : "default";
      m.direction_error_deg[scale][name] = angle[s][e].Value();
      m.direction_error_eq10_deg[scale][name] = eq10[s][e].Value();
      m.direction_frames[scale][name] = angle[s][e].n;
    }
  }
  m.cursor_error_cm = cursor.Value();
  m.cursor_frames = cursor.n;
  m.guidance_error_m = guidance.Value();
  m.guidance_frames = guidance.n;
  m.delay_s = pointing::Median(delays);
  m.hand_accuracy = Fraction(hand_hits, hand_frames);
  return m;
}

std::vector<DirectionBin> PerDirection(std::span<const TakeRecord> takes, double bin_deg) {
  const auto pointers = Pointers(takes);
  return PerDirection(std::span<const TakeRecord* const>(pointers), bin_deg);
}

std::vector<DirectionBin> PerDirection(std::span<const TakeRecord* const> takes, double bin_deg) {
  POINTING_CHECK(bin_deg > 0 && bin_deg <= 180, "PerDirection: bin_deg must be in (0, 180]");
  const int bins = static_cast<int>(std::floor(180.0 / bin_deg + 1e-9)) + 1;
  // [scale][estimator][axis][bin]
  std::vector<Mean> angle(2 * kEstimatorCount * 2 * bins), eq10(angle.size());
  auto at = [&](int s, int e, int axis, int b) {
    return ((s * kEstimatorCount + e) * 2 + axis) * bins + b;
  };
  for (const TakeRecord* take : takes) {
    for (const FrameRecord& f : take->frames) {
      if (f.label.phase != Phase::kPointTo || !f.label.target_point || f.carried) continue;
      const int s = ScaleIndex(f.label.scale);
      if (s < 0 || !f.true_azimuth_arm_deg || !f.true_elevation_arm_deg) continue;
      const std::array<double, 2> angles = {*f.true_azimuth_arm_deg, *f.true_elevation_arm_deg};
      for (int e = 0; e < kEstimatorCount; ++e) {
        if (!f.rays[e]) continue;
        const auto a = RayErrorDeg(*f.rays[e], *f.label.target_point);
        const auto b = RayErrorEq10Deg(*f.rays[e], *f.label.target_point);
        if (!a || !b) continue;
        for (int axis = 0; axis < 2; ++axis) {
          const int bin =
              std::clamp(static_cast<int>(std::lround(angles[axis] / bin_deg)), 0, bins - 1);
          angle[at(s, e, axis, bin)].Add(*a);
          eq10[at(s, e, axis, bin)].Add(*b);
        }
      }
    }
  }
  std::vector<DirectionBin> out;
  for (int s = 0; s < 2; ++s) {
    for (int e = 0; e < kEstimatorCount; ++e) {
      for (int axis = 0; axis < 2; ++axis) {
        for (int b = 0; b < bins; ++b) {
          const Mean& a = angle[at(s, e, axis, b)];
          if (a.n == 0) continue;
          DirectionBin row;
          row.scale = std::string(kScales[s]);
          row.estimator = std::string(kEstimators[e]);
          row.axis = axis == 0 ? "azimuth" : "elevation";
          row.angle_deg = b * bin_deg;
          row.frames = a.n;
          row.error_deg = *a.Value();
          row.error_eq10_deg = *eq10[at(s, e, axis, b)].Value();
          out.push_back(row);
        }
      }
    }
  }
  return out;
}

}  // namespace pointing::eval
