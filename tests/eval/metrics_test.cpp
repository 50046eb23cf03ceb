// Known answers of the metrics on tiny hand-made records (every expected value below is worked out
// by hand in the comment next to it), and properties of the angle measures.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "eval/metrics.h"

namespace pointing::eval {
namespace {

using dataset::Phase;
using dataset::Scale;
using dataset::Task;

constexpr double kDeg = std::numbers::pi / 180.0;

// Direction with azimuth `az` (atan2(x, z)) and elevation `el` (up positive, camera y is down).
Eigen::Vector3d FromAzEl(double az_deg, double el_deg) {
  const double az = az_deg * kDeg, el = el_deg * kDeg;
  return {std::cos(el) * std::sin(az), -std::sin(el), std::cos(el) * std::cos(az)};
}

FrameRecord Frame(std::int64_t frame, Phase truth, Phase decided, double fps = 10.0) {
  FrameRecord f;
  f.frame = frame;
  f.time_s = static_cast<double>(frame) / fps;
  f.label.frame = frame;
  f.label.phase = truth;
  f.phase = decided;
  return f;
}

TEST(Metrics, ConfusionMatrixComputedByHand) {
  TakeRecord take;
  const Phase N = Phase::kNonGesture, M = Phase::kMoveTo, P = Phase::kPointTo;
  // (truth, decided): N row: N N N M -> 3/4, 1/4, 0; M row: N M P P -> 1/4, 1/4, 2/4;
  // P row: P P -> 0, 0, 1.
  const std::vector<std::pair<Phase, Phase>> pairs = {{N, N}, {N, N}, {N, N}, {N, M}, {M, N},
                                                      {M, M}, {M, P}, {M, P}, {P, P}, {P, P}};
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    take.frames.push_back(Frame(static_cast<std::int64_t>(i), pairs[i].first, pairs[i].second));
  }
  const std::vector<TakeRecord> takes = {take};
  const Metrics m = ComputeMetrics(takes);
  EXPECT_EQ(m.frames, 10);
  ASSERT_TRUE(m.prr);
  EXPECT_DOUBLE_EQ(*m.prr, 6.0 / 10.0);  // 3 N + 1 M + 2 P correct
  const double expected[3][3] = {{0.75, 0.25, 0.0}, {0.25, 0.25, 0.5}, {0.0, 0.0, 1.0}};
  for (int r = 0; r < 3; ++r) {
    double row = 0;
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(m.confusion[r][c]) << r << "," << c;
      EXPECT_DOUBLE_EQ(*m.confusion[r][c], expected[r][c]) << r << "," << c;
      row += *m.confusion[r][c];
    }
    EXPECT_NEAR(row, 1.0, 1e-12);
  }
  EXPECT_EQ(m.confusion_counts[1][2], 2);
}

TEST(Metrics, NoSamplesAreNullNeverZero) {
  TakeRecord take;
  for (int i = 0; i < 5; ++i) take.frames.push_back(Frame(i, Phase::kNonGesture, Phase::kMoveTo));
  const std::vector<TakeRecord> takes = {take};
  const Metrics m = ComputeMetrics(takes);
  ASSERT_TRUE(m.prr);
  EXPECT_DOUBLE_EQ(*m.prr, 0.0);  // a real zero: five frames, none right
  for (int c = 0; c < 3; ++c) {
    EXPECT_FALSE(m.confusion[1][c]);  // no move_to truth frame
    EXPECT_FALSE(m.confusion[2][c]);
  }
  EXPECT_FALSE(m.tsr);
  EXPECT_FALSE(m.tsr_end_to_end);
  EXPECT_FALSE(m.cursor_error_cm);
  EXPECT_FALSE(m.guidance_error_m);
  EXPECT_FALSE(m.delay_s);
  for (const auto scale : kScales) {
    for (const auto& [name, value] : m.direction_error_deg.at(std::string(scale))) {
      EXPECT_FALSE(value) << scale << " " << name;
    }
  }
  const Metrics empty = ComputeMetrics(std::span<const TakeRecord>());
  EXPECT_EQ(empty.frames, 0);
  EXPECT_FALSE(empty.prr);
}

TEST(Metrics, RayErrorOfARayBuiltAtAKnownAngle) {
  // Target 3 m straight ahead of the origin; the ray is turned 25 deg about an arbitrary axis
  // perpendicular to the line of sight.
  const Eigen::Vector3d origin(0.2, -0.4, 0.5);
  const Eigen::Vector3d target = origin + Eigen::Vector3d(0.0, 0.0, 3.0);
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, 0.0).normalized();
  const Eigen::Vector3d dir = Eigen::AngleAxisd(25.0 * kDeg, axis) * Eigen::Vector3d::UnitZ();
  const auto ray = direction::Ray::FromDirection(origin, dir);
  const auto error = RayErrorDeg(ray, target);
  ASSERT_TRUE(error);
  EXPECT_NEAR(*error, 25.0, 1e-9);
  EXPECT_FALSE(RayErrorDeg(ray, origin));  // no line to the target
}

TEST(Metrics, Eq10OnAKnownAzimuthAndElevation) {
  // Estimated direction: azimuth 10 deg, elevation 0; truth: azimuth -5, elevation 20.
  // |phi| + |theta| = 15 + 20 = 35 deg.
  const auto ray = direction::Ray::FromDirection(Eigen::Vector3d::Zero(), FromAzEl(10, 0));
  const Eigen::Vector3d target = 2.5 * FromAzEl(-5, 20);
  const auto e = RayErrorEq10Deg(ray, target);
  ASSERT_TRUE(e);
  EXPECT_NEAR(*e, 35.0, 1e-9);
  const Eigen::Vector2d ae = AzimuthElevationDeg(FromAzEl(-5, 20));
  EXPECT_NEAR(ae.x(), -5.0, 1e-12);
  EXPECT_NEAR(ae.y(), 20.0, 1e-12);
  // Across the +-180 deg seam: 175 vs -175 is 10 deg apart, not 350.
  const auto back = direction::Ray::FromDirection(Eigen::Vector3d::Zero(), FromAzEl(175, 0));
  EXPECT_NEAR(*RayErrorEq10Deg(back, FromAzEl(-175, 0)), 10.0, 1e-9);
}

TEST(Metrics, Eq10IsNeverBelowTheTrueAngle) {
  // Going from one direction to another along a meridian (|theta|) and then a parallel
  // (|phi| cos(elevation) <= |phi|) is a path on the sphere, so the great-circle angle cannot
  // exceed |phi| + |theta|.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> az(-180, 180), el(-89, 89);
  for (int i = 0; i < 1000; ++i) {
    const auto ray =
        direction::Ray::FromDirection(Eigen::Vector3d::Zero(), FromAzEl(az(rng), el(rng)));
    const Eigen::Vector3d target = 3.0 * FromAzEl(az(rng), el(rng));
    EXPECT_LE(*RayErrorDeg(ray, target), *RayErrorEq10Deg(ray, target) + 1e-9);
  }
}

TEST(Metrics, DirectionErrorsPerScaleAndEstimator) {
  TakeRecord take;
  const Eigen::Vector3d target(0, 0, 3);
  // Two large frames: head_hand off by 10 and 20 deg (mean 15), hmm off by 4 deg (mean 4).
  // One small frame: head_hand off by 30 deg; hmm has no ray there.
  const double hh[] = {10, 20, 30};
  for (int i = 0; i < 3; ++i) {
    FrameRecord f = Frame(i, Phase::kPointTo, Phase::kPointTo);
    f.label.scale = i < 2 ? Scale::kLarge : Scale::kSmall;
    f.label.target_point = target;
    f.rays[EstimatorIndex("head_hand")] =
        direction::Ray::FromDirection(Eigen::Vector3d::Zero(), FromAzEl(hh[i], 0));
    if (i < 2) {
      f.rays[EstimatorIndex("hmm")] =
          direction::Ray::FromDirection(Eigen::Vector3d::Zero(), FromAzEl(0, -4));
    }
    take.frames.push_back(f);
  }
  // A non_gesture frame with a wild ray is not a point_to frame and does not count.
  FrameRecord idle = Frame(3, Phase::kNonGesture, Phase::kNonGesture);
  idle.label.scale = Scale::kLarge;
  idle.label.target_point = target;
  idle.rays[EstimatorIndex("head_hand")] =
      direction::Ray::FromDirection(Eigen::Vector3d::Zero(), FromAzEl(90, 0));
  take.frames.push_back(idle);

  MetricsOptions options;
  options.default_estimator = EstimatorIndex("head_hand");
  const std::vector<TakeRecord> takes = {take};
  const Metrics m = ComputeMetrics(takes, options);
  EXPECT_NEAR(*m.direction_error_deg.at("large").at("head_hand"), 15.0, 1e-9);
  EXPECT_NEAR(*m.direction_error_deg.at("large").at("hmm"), 4.0, 1e-9);
  EXPECT_NEAR(*m.direction_error_deg.at("small").at("head_hand"), 30.0, 1e-9);
  EXPECT_FALSE(m.direction_error_deg.at("small").at("hmm"));
  EXPECT_FALSE(m.direction_error_deg.at("large").at("elbow_hand"));
  EXPECT_NEAR(*m.direction_error_deg.at("large").at("default"), 15.0, 1e-9);
  EXPECT_NEAR(*m.direction_error_eq10_deg.at("large").at("hmm"), 4.0, 1e-9);
  EXPECT_EQ(m.direction_frames.at("large").at("head_hand"), 2);
}

// Every estimator is scored on the same frames: a frame the cascade carried (the pointing hand not
// seen, its old ray repeated) counts for no estimator's direction error.
TEST(Metrics, CarriedFramesCountForNoDirectionError) {
  TakeRecord take;
  const Eigen::Vector3d target(0, 0, 3);
  for (int i = 0; i < 2; ++i) {
    FrameRecord f = Frame(i, Phase::kPointTo, Phase::kPointTo);
    f.label.scale = Scale::kLarge;
    f.label.target_point = target;
    f.carried = i == 1;
    f.true_azimuth_arm_deg = 90.0;
    f.true_elevation_arm_deg = 90.0;
    f.rays[EstimatorIndex("hmm")] =
        direction::Ray::FromDirection(Eigen::Vector3d::Zero(), FromAzEl(i == 0 ? 4 : 40, 0));
    take.frames.push_back(f);
  }
  const std::vector<TakeRecord> takes = {take};
  const Metrics m = ComputeMetrics(takes);
  EXPECT_NEAR(*m.direction_error_deg.at("large").at("hmm"), 4.0, 1e-9);
  EXPECT_EQ(m.direction_frames.at("large").at("hmm"), 1);
  std::int64_t binned = 0;
  for (const auto& bin : PerDirection(takes)) {
    if (bin.estimator == "hmm" && bin.axis == "azimuth") binned += bin.frames;
  }
  EXPECT_EQ(binned, 1);
}

TEST(Metrics, DelayOnCraftedOnsets) {
  TakeRecord take;
  const Phase N = Phase::kNonGesture, M = Phase::kMoveTo, P = Phase::kPointTo;
  // 10 frames/s. Gesture 1: point_to labelled from frame 10 (t = 1.0 s), decided from frame 13
  // -> 0.3 s. Gesture 2: point_to from frame 30, already decided at frame 29 -> 0 s.
  // Gesture 3: point_to from frame 50, decided from frame 55 -> 0.5 s. Gesture 4: point_to from
  // frame 70 to 74, never decided -> missed. Median of {0.3, 0, 0.5} = 0.3 s.
  for (int i = 0; i < 80; ++i) {
    Phase truth = N, decided = N;
    int gesture = -1;
    if (i >= 5 && i < 10) truth = M;
    if (i >= 10 && i < 20) {
      truth = P;
      gesture = 1;
    }
    if (i >= 13 && i < 20) decided = P;
    if (i >= 30 && i < 40) {
      truth = P;
      gesture = 2;
    }
    if (i >= 29 && i < 40) decided = P;
    if (i >= 50 && i < 60) {
      truth = P;
      gesture = 3;
    }
    if (i >= 55 && i < 60) decided = P;
    if (i >= 70 && i < 75) {
      truth = P;
      gesture = 4;
    }
    FrameRecord f = Frame(i, truth, decided);
    if (gesture > 0) f.label.gesture = gesture;
    take.frames.push_back(f);
  }
  const std::vector<TakeRecord> takes = {take};
  const Metrics m = ComputeMetrics(takes);
  ASSERT_TRUE(m.delay_s);
  EXPECT_NEAR(*m.delay_s, 0.3, 1e-9);
  EXPECT_EQ(m.onsets, 4);
  EXPECT_EQ(m.missed_onsets, 1);

  // The same decisions known 0.2 s after their frames (a decision lag): every delay grows by it.
  TakeRecord lagged = take;
  for (FrameRecord& f : lagged.frames) f.phase_known_s = f.time_s + 0.2;
  const Metrics ml = ComputeMetrics(std::vector<TakeRecord>{lagged});
  ASSERT_TRUE(ml.delay_s);
  EXPECT_NEAR(*ml.delay_s, 0.5, 1e-9);
}

TEST(Metrics, TargetSelectionRateAndEndToEnd) {
  TakeRecord take;
  // Four labelled target-selection point_to frames on "tv_stand": selected tv_stand, tv_stand,
  // lamp, nothing -> tsr 2/4. Of the two right ones, one is decided point_to -> end-to-end 1/4.
  const char* selected[] = {"tv_stand", "tv_stand", "lamp", ""};
  const Phase decided[] = {Phase::kPointTo, Phase::kMoveTo, Phase::kPointTo, Phase::kPointTo};
  for (int i = 0; i < 4; ++i) {
    FrameRecord f = Frame(i, Phase::kPointTo, decided[i]);
    f.label.task = Task::kTargetSelection;
    f.label.target = "tv_stand";
    f.selected_target = selected[i];
    take.frames.push_back(f);
  }
  // A guidance frame with cursor/guidance errors does not enter the TSR.
  FrameRecord g = Frame(4, Phase::kPointTo, Phase::kPointTo);
  g.label.task = Task::kRobotGuidance;
  g.guidance_error_m = 0.4;
  take.frames.push_back(g);
  FrameRecord c = Frame(5, Phase::kPointTo, Phase::kPointTo);
  c.label.task = Task::kVirtualMouse;
  c.cursor_error_m = 0.05;
  take.frames.push_back(c);
  const std::vector<TakeRecord> takes = {take};
  const Metrics m = ComputeMetrics(takes);
  EXPECT_EQ(m.tsr_frames, 4);
  EXPECT_DOUBLE_EQ(*m.tsr, 0.5);
  EXPECT_DOUBLE_EQ(*m.tsr_end_to_end, 0.25);
  EXPECT_DOUBLE_EQ(*m.guidance_error_m, 0.4);
  EXPECT_DOUBLE_EQ(*m.cursor_error_cm, 5.0);
}

TEST(Metrics, RejectsABadDefaultEstimator) {
  MetricsOptions options;
  options.default_estimator = kEstimatorCount;
  EXPECT_THROW(ComputeMetrics(std::span<const TakeRecord>(), options), std::invalid_argument);
}

TEST(PerDirection, BinsByTheTrueAzimuth) {
  TakeRecord take;
  const Eigen::Vector3d target(0, 0, 3);
  // Azimuths 88 and 92 fall in the 90 deg bin (errors 10 and 20 -> 15); 41 in the 40 deg bin.
  const double az[] = {88, 92, 41};
  const double err[] = {10, 20, 5};
  for (int i = 0; i < 3; ++i) {
    FrameRecord f = Frame(i, Phase::kPointTo, Phase::kPointTo);
    f.label.scale = Scale::kLarge;
    f.label.target_point = target;
    f.true_azimuth_arm_deg = az[i];
    f.true_elevation_arm_deg = 90;
    f.rays[EstimatorIndex("hmm")] =
        direction::Ray::FromDirection(Eigen::Vector3d::Zero(), FromAzEl(err[i], 0));
    take.frames.push_back(f);
  }
  const std::vector<TakeRecord> takes = {take};
  const auto bins = PerDirection(takes, 10.0);
  int found = 0;
  for (const auto& b : bins) {
    EXPECT_EQ(b.estimator, "hmm");
    EXPECT_EQ(b.scale, "large");
    if (b.axis == "azimuth" && b.angle_deg == 90) {
      EXPECT_EQ(b.frames, 2);
      EXPECT_NEAR(b.error_deg, 15.0, 1e-9);
      ++found;
    }
    if (b.axis == "azimuth" && b.angle_deg == 40) {
      EXPECT_NEAR(b.error_deg, 5.0, 1e-9);
      ++found;
    }
    if (b.axis == "elevation") {
      EXPECT_EQ(b.angle_deg, 90);
      EXPECT_EQ(b.frames, 3);
    }
  }
  EXPECT_EQ(found, 2);
  EXPECT_EQ(bins.size(), 3u);  // two azimuth bins, one elevation bin
}

}  // namespace
}  // namespace pointing::eval
