// Track-level simulator: determinism, labels, targets, format and the noise model.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "capture/calibration.h"
#include "dataset/io.h"
#include "sim/check.h"
#include "sim/noise.h"
#include "sim/simulator.h"
#include "support/scratch_dir.h"

namespace pointing::sim {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

SimulatorOptions SmallOptions() {
  SimulatorOptions o;
  o.subjects = 2;
  o.seed = 7;
  o.cascade_takes = 1;
  o.gestures_per_take = 6;
  return o;
}

TEST(Simulator, SameSeedGivesIdenticalFiles) {
  const testing::ScratchDir scratch_a("det_a");
  const fs::path a = scratch_a.path();
  const testing::ScratchDir scratch_b("det_b");
  const fs::path b = scratch_b.path();
  Simulator(SmallOptions()).Write(a);
  Simulator(SmallOptions()).Write(b);
  std::set<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (e.is_regular_file()) files.insert(fs::relative(e.path(), a));
  }
  ASSERT_GT(files.size(), 10u);
  for (const fs::path& f : files) {
    ASSERT_TRUE(fs::exists(b / f)) << f;
    EXPECT_EQ(Slurp(a / f), Slurp(b / f)) << f;
  }
  SimulatorOptions other = SmallOptions();
  other.seed = 8;
  const testing::ScratchDir scratch_c("det_c");
  const fs::path c = scratch_c.path();
  Simulator(other).Write(c);
  EXPECT_NE(Slurp(a / "s01/cascade_01/tracks_gt.csv"), Slurp(c / "s01/cascade_01/tracks_gt.csv"));
}

TEST(Simulator, EveryFilePassesTheFormatReader) {
  const testing::ScratchDir scratch_root("reader");
  const fs::path root = scratch_root.path();
  SimulatorOptions o = SmallOptions();
  o.joints = true;
  const SimulationSummary summary = Simulator(o).Write(root);
  dataset::ReadOptions read;
  read.require_labels = true;
  const dataset::Dataset d = dataset::ReadDataset(root, read);
  EXPECT_EQ(static_cast<int>(d.takes.size()), summary.takes);
  EXPECT_EQ(d.Subjects().size(), 2u);
  for (const dataset::Take& take : d.takes) {
    EXPECT_TRUE(take.has_shoulders && take.has_elbows) << take.name;
    bool gt_shoulders = false, gt_elbows = false;
    const auto truth = dataset::ReadTracks(take.dir / "tracks_gt.csv", &gt_shoulders, &gt_elbows);
    EXPECT_TRUE(gt_shoulders && gt_elbows);
    EXPECT_EQ(truth.size(), take.tracks.size());
    ASSERT_TRUE(take.meta);
    EXPECT_EQ(take.meta->subject, take.subject);
  }
  EXPECT_EQ(d.scene.objects.size(), 8u);
}

TEST(Simulator, FpsChangesOnlyTheSampling) {
  SimulatorOptions slow = SmallOptions(), fast = SmallOptions();
  fast.fps = 30;
  const Simulator a(slow), b(fast);
  const auto sa = a.Scripts(), sb = b.Scripts();
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    ASSERT_EQ(sa[i].gestures.size(), sb[i].gestures.size());
    EXPECT_EQ(sa[i].subject.height_m, sb[i].subject.height_m);
    for (std::size_t g = 0; g < sa[i].gestures.size(); ++g) {
      EXPECT_EQ(sa[i].gestures[g].move_start_s, sb[i].gestures[g].move_start_s);
      EXPECT_EQ(sa[i].gestures[g].target_id, sb[i].gestures[g].target_id);
    }
  }
  // Frames at common instants (every third frame at 30 fps) hold the same truth.
  const SimulatedTake ta = a.Simulate(sa.back()), tb = b.Simulate(sb.back());
  for (std::size_t k = 0; k < ta.truth.size() && 3 * k < tb.truth.size(); ++k) {
    ASSERT_NEAR((*ta.truth[k].right_hand - *tb.truth[3 * k].right_hand).norm(), 0.0, 1e-9);
    EXPECT_EQ((*ta.take.labels)[k].phase, (*tb.take.labels)[3 * k].phase);
  }
}

TEST(Simulator, LabelsFollowTheFormatRules) {
  const Simulator sim(SmallOptions());
  for (const TakeScript& script : sim.Scripts()) {
    const SimulatedTake take = sim.Simulate(script);
    dataset::Phase previous = dataset::Phase::kNonGesture;
    std::set<std::int64_t> seen;
    for (const dataset::LabelRow& l : *take.take.labels) {
      if (l.phase == dataset::Phase::kNonGesture) {
        EXPECT_EQ(l.task, dataset::Task::kNone);
        EXPECT_EQ(l.hand, dataset::Hand::kNone);
        EXPECT_EQ(l.scale, dataset::Scale::kNone);
        EXPECT_FALSE(l.target_point);
      } else {
        EXPECT_NE(l.task, dataset::Task::kNone);
        EXPECT_NE(l.hand, dataset::Hand::kNone);
        EXPECT_NE(l.scale, dataset::Scale::kNone);
        EXPECT_TRUE(l.target_point);
        ASSERT_TRUE(l.gesture);
        seen.insert(*l.gesture);
      }
      // Point_To only follows Move_To (or itself); a gesture starts with Move_To.
      if (l.phase == dataset::Phase::kPointTo) {
        EXPECT_NE(previous, dataset::Phase::kNonGesture);
      }
      previous = l.phase;
    }
    EXPECT_EQ(seen.size(), script.gestures.size()) << script.name;
  }
}

TEST(Simulator, PointToHoldsTheHandStillOnTheTarget) {
  const Simulator sim(SmallOptions());
  const dataset::Scene& scene = sim.world().scene;
  int checked_tasks[4] = {0, 0, 0, 0};
  for (const TakeScript& script : sim.Scripts()) {
    const SimulatedTake take = sim.Simulate(script);
    std::map<std::int64_t, std::vector<Eigen::Vector3d>> hands;
    for (std::size_t k = 0; k < take.truth.size(); ++k) {
      const dataset::LabelRow& l = (*take.take.labels)[k];
      if (l.phase != dataset::Phase::kPointTo) continue;
      const Eigen::Vector3d p = *l.target_point;
      const dataset::Scene& labels_scene = script.own_scene ? script.scene : scene;
      switch (l.task) {
        case dataset::Task::kTargetSelection: {
          const dataset::SceneObject* o = labels_scene.Find(l.target);
          ASSERT_NE(o, nullptr) << l.target;
          EXPECT_TRUE(OnObject(*o, p)) << l.target;
          break;
        }
        case dataset::Task::kRobotGuidance:
          EXPECT_TRUE(l.target.empty());
          EXPECT_NEAR(p.y(), scene.floor_point.y(), 1e-9);
          EXPECT_TRUE(sim.world().room.Contains(p - Eigen::Vector3d(0, 1e-6, 0)));
          break;
        case dataset::Task::kVirtualMouse: {
          const dataset::SceneObject* tv = scene.Find(l.target);
          ASSERT_NE(tv, nullptr);
          EXPECT_EQ(tv->kind, dataset::SceneObject::Kind::kScreen);
          EXPECT_TRUE(OnObject(*tv, p, 1e-9));
          EXPECT_NEAR((p - tv->center).dot(tv->normal), 0.5 * std::abs(tv->size.dot(tv->normal)),
                      1e-9);
          break;
        }
        case dataset::Task::kNone:
          ADD_FAILURE() << "point_to without a task";
      }
      ++checked_tasks[static_cast<int>(l.task)];
      const dataset::OptionalPoint& hand =
          l.hand == dataset::Hand::kLeft ? take.truth[k].left_hand : take.truth[k].right_hand;
      if (l.task != dataset::Task::kVirtualMouse) hands[*l.gesture].push_back(*hand);
    }
    for (const auto& [id, points] : hands) {
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& p : points) mean += p;
      mean /= static_cast<double>(points.size());
      for (const auto& p : points)
        EXPECT_LT((p - mean).norm(), 0.015) << script.name << " gesture " << id;
    }
  }
  EXPECT_GT(checked_tasks[1], 0);
  EXPECT_GT(checked_tasks[2], 0);
  EXPECT_GT(checked_tasks[3], 0);
}

TEST(Simulator, LargeGesturesAlignEyeAndFingertipWithTheTarget) {
  const Simulator sim(SmallOptions());
  const TakeScript script = sim.Scripts().front();  // markers_large
  ASSERT_EQ(script.session, Session::kMarkersLarge);
  for (const GestureSpec& g : script.gestures) {
    const BodyPose pose = EvaluatePose(script, 0.5 * (g.hold_start_s + g.hold_end_s));
    const ArmPose& arm = pose.arm(g.hand);
    const Eigen::Vector3d to_finger = arm.fingertip - pose.eye;
    const Eigen::Vector3d to_target = g.target_start - pose.eye;
    const double angle =
        std::atan2(to_finger.cross(to_target).norm(), to_finger.dot(to_target)) * 180 / M_PI;
    // Per-subject bias (a few degrees), the head turning, tremor: well under 15 deg.
    EXPECT_LT(angle, 15.0) << g.target_id;
    const double reach = (arm.fingertip - arm.shoulder).norm();
    EXPECT_GT(reach, 0.9 * script.subject.arm_reach_m());
  }
}

TEST(Subjects, SpanTheIssueRanges) {
  const auto subjects = MakeSubjects(12, 3);
  int left = 0;
  double lo = 10, hi = 0;
  for (const Subject& s : subjects) {
    left += s.handedness == dataset::Hand::kLeft;
    lo = std::min(lo, s.height_m);
    hi = std::max(hi, s.height_m);
    EXPECT_NEAR(s.upper_arm_m / s.height_m, 0.186, 0.186 * 0.15);
    EXPECT_LE(std::abs(s.home_yaw_deg), 30.0);
  }
  EXPECT_GE(left, 2);
  EXPECT_GE(lo, 1.50);
  EXPECT_LE(hi, 1.95);
  EXPECT_GT(hi - lo, 0.35);
}

TEST(Markers, ThePapersProtocol) {
  const auto large = MarkerDirections(Session::kMarkersLarge);
  const auto small = MarkerDirections(Session::kMarkersSmall);
  const auto test = MarkerDirections(Session::kMarkersTest);
  EXPECT_EQ(large.size(), 101u);  // paper: 101 states
  EXPECT_EQ(small.size(), 37u);   // paper: 37 small gestures per person
  EXPECT_EQ(test.size(), 29u);    // 348 test gestures / 12 people
  std::set<std::pair<int, int>> unique;
  for (const auto& m : large) unique.insert({int(m.h_deg), int(m.v_deg)});
  EXPECT_EQ(unique.size(), 101u);
  for (const auto& m : large) EXPECT_NEAR(HemisphereDirection(m.h_deg, m.v_deg).norm(), 1.0, 1e-12);
  EXPECT_TRUE(HemisphereDirection(90, 90).isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));   // forward
  EXPECT_TRUE(HemisphereDirection(0, 90).isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));    // right
  EXPECT_TRUE(HemisphereDirection(45, 180).isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));  // up
}

// A target the resolver cannot tell from another one (the same box under two ids) could never
// be selected: every marker of a take is one object in one place.
TEST(Markers, EachPlaceIsOneObject) {
  SimulatorOptions o = SmallOptions();
  o.cascade_takes = 0;
  const Simulator sim(o);
  int sessions = 0;
  for (const TakeScript& script : sim.Scripts()) {
    ++sessions;
    const auto& objects = script.scene.objects;
    for (std::size_t i = 0; i < objects.size(); ++i)
      for (std::size_t j = i + 1; j < objects.size(); ++j)
        EXPECT_GT((objects[i].center - objects[j].center).norm(), 1e-3)
            << script.subject.id << "/" << script.name << ": " << objects[i].id << " and "
            << objects[j].id;
    std::set<std::string> targets;
    for (const GestureSpec& g : script.gestures) targets.insert(g.target_id);
    for (const std::string& id : targets)
      EXPECT_NE(script.scene.Find(id), nullptr) << script.name << ": " << id;
  }
  EXPECT_EQ(sessions, 2 * 3);  // two people, three marker sessions
}

TEST(World, CameraAndRoom) {
  const StereoCameraModel cam = StereoCameraModel::FromString("320x240");
  EXPECT_EQ(cam.focal_px, 400.0);
  EXPECT_EQ(StereoCameraModel::FromString("640x480").focal_px, 800.0);
  EXPECT_THROW(StereoCameraModel::FromString("800x600"), std::invalid_argument);
  const testing::ScratchDir scratch_dir("calib");
  const fs::path dir = scratch_dir.path();
  fs::create_directories(dir);
  capture::SaveCalibration(dir / "calibration.yml", cam.ToCalibration());
  const capture::StereoCalibration c = capture::LoadCalibration(dir / "calibration.yml");
  EXPECT_TRUE(c.rectified);
  EXPECT_NEAR(c.baseline_m(), 0.09, 1e-12);
  EXPECT_NEAR(c.K1(0, 0), 400.0, 1e-12);
  const Room room;
  const Eigen::Vector3d hit = room.Intersect(Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(0, 1, 0));
  EXPECT_NEAR(hit.y(), 1.3, 1e-12);
  const Eigen::Vector3d wall = room.Intersect(Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(0, 0, -1));
  EXPECT_NEAR(wall.z(), -1.0, 1e-12);
}

TEST(Simulator, RejectsBadOptions) {
  SimulatorOptions o;
  std::string why;
  o.subjects = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("subjects"), std::string::npos);
  EXPECT_THROW(Simulator{o}, std::invalid_argument);
  o = SimulatorOptions();
  o.resolution = "1024x768";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("1024x768"), std::string::npos);
  o = SimulatorOptions();
  o.tracking.min_hand_surface_offset_m = 0.05;
  o.tracking.max_hand_surface_offset_m = 0.01;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("min_hand_surface_offset_m"), std::string::npos);
}

/// A right hand standing still at depth z (m), observed every 2 s (the slow component
/// decorrelates: independent samples); returns the sd of its depth error, m.
double StillHandDepthErrorSd(const TrackingNoiseOptions& o, double z) {
  const StereoCameraModel cam = StereoCameraModel::ForResolution(320, 240);
  TrackingNoise noise(o, cam, Subject{}, 11);
  BodyPose pose;
  pose.R_head = BodyRotation(0);
  pose.face = Eigen::Vector3d(0.0, -0.3, z);
  for (ArmPose* arm : {&pose.left, &pose.right}) {
    arm->hand = Eigen::Vector3d(0.4, 0.2, z);
    arm->wrist = arm->hand + Eigen::Vector3d(0, 0.05, 0);
    arm->shoulder = arm->elbow = arm->hand;
  }
  double sum = 0, sum2 = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const auto seen = noise.Observe(pose, 2.0 * i);
    if (!seen.right_hand) return -1;
    const double e = seen.right_hand->z() - z;
    sum += e;
    sum2 += e * e;
  }
  // A time off the noise grid is a broken contract.
  if (o.base_rate_hz > 0) {
    EXPECT_THROW(noise.Observe(pose, 2.0 * n + 0.01), std::invalid_argument);
  }
  return std::sqrt(sum2 / n - (sum / n) * (sum / n));
}

/// No drop-outs, and every subject with the same systematic offsets (metres): the hand's centroid
/// along the hand and its depth nearer, the face's centroid up and its depth deeper.
TrackingNoiseOptions FixedOffsetNoise(double hand_along_m, double hand_near_m, double face_up_m,
                                      double face_deep_m) {
  TrackingNoiseOptions o;
  o.dropout_rate_hz = 0;
  o.min_hand_blob_offset_m = o.max_hand_blob_offset_m = hand_along_m;
  o.min_hand_surface_offset_m = o.max_hand_surface_offset_m = hand_near_m;
  o.min_face_blob_offset_m = o.max_face_blob_offset_m = face_up_m;
  o.min_face_depth_offset_m = o.max_face_depth_offset_m = face_deep_m;
  return o;
}

TrackingNoiseOptions StillHandNoise() { return FixedOffsetNoise(0, 0, 0, 0); }

// Property of the noise model: depth error sd = z^2 sigma_d / (f b) (stereo error propagation).
TEST(TrackingNoise, DepthErrorGrowsWithTheSquareOfDistance) {
  const TrackingNoiseOptions o = StillHandNoise();
  const StereoCameraModel cam = StereoCameraModel::ForResolution(320, 240);
  for (double z : {2.0, 4.0}) {
    const double expected = z * z * o.disparity_sigma_px / (cam.focal_px * cam.baseline_m);
    EXPECT_NEAR(StillHandDepthErrorSd(o, z), expected, 0.1 * expected) << "z = " << z;
  }
}

// The systematic offsets (calibrated to the image tracker, docs/simulation.md): the hand's
// centroid moves towards the fingertips and its depth towards the camera, the face's centroid
// towards the crown and its depth away from the camera, each by the subject's amount.
TEST(TrackingNoise, SystematicOffsetsPointTheDocumentedWays) {
  TrackingNoiseOptions o = FixedOffsetNoise(0.02, 0.03, 0.01, 0.04);
  o.disparity_sigma_px = o.lateral_sigma_px = 0;
  const StereoCameraModel cam = StereoCameraModel::ForResolution(320, 240);
  TrackingNoise noise(o, cam, Subject{}, 5);
  BodyPose pose;
  pose.R_head = BodyRotation(0);
  pose.face = Eigen::Vector3d(0.0, -0.3, 3.0);
  for (ArmPose* arm : {&pose.left, &pose.right}) {
    arm->hand = Eigen::Vector3d(arm == &pose.left ? 0.3 : -0.3, 0.5, 3.0);
    arm->wrist = arm->hand + Eigen::Vector3d(0, -0.08, 0);  // a hanging hand: fingers down
    arm->shoulder = arm->elbow = arm->wrist;
  }
  const TrackedParts seen = noise.Observe(pose, 0.0);
  ASSERT_TRUE(seen.head && seen.right_hand);
  const Eigen::Vector3d sight_face = pose.face.normalized(),
                        sight_hand = pose.right.hand.normalized();
  // Expected: 1 cm up the head (R_head's up is camera -y) plus 4 cm away along the line of sight.
  const Eigen::Vector3d face = pose.face + 0.01 * pose.R_head.col(1) + 0.04 * sight_face;
  const Eigen::Vector3d hand = pose.right.hand + Eigen::Vector3d(0, 0.02, 0) - 0.03 * sight_hand;
  EXPECT_LT((*seen.head - face).norm(), 1e-6) << seen.head->transpose();
  EXPECT_LT((*seen.right_hand - hand).norm(), 1e-6) << seen.right_hand->transpose();
  EXPECT_LT(seen.head->y(), pose.face.y());              // above the face's centre
  EXPECT_GT(seen.right_hand->y(), pose.right.hand.y());  // beyond it towards the fingers
}

// base_rate_hz: takes at 10 and 30 frames/s of the same people see the same tracker output at
// the instants they share (common random numbers), and nothing else about the take changes.
TEST(TrackingNoise, GridNoiseIsSharedAcrossFrameRates) {
  SimulatorOptions slow = SmallOptions(), fast = SmallOptions();
  fast.fps = 30;
  slow.tracking.base_rate_hz = fast.tracking.base_rate_hz = 30;
  const Simulator a(slow), b(fast);
  const SimulatedTake ta = a.Simulate(a.Scripts().back()), tb = b.Simulate(b.Scripts().back());
  ASSERT_GT(ta.take.tracks.size(), 50u);
  int observed = 0, dropped = 0;
  for (std::size_t k = 0; k < ta.take.tracks.size() && 3 * k < tb.take.tracks.size(); ++k) {
    const auto& ra = ta.take.tracks[k];
    const auto& rb = tb.take.tracks[3 * k];
    ASSERT_DOUBLE_EQ(ra.time_s, rb.time_s);
    for (auto part : {&dataset::TrackRow::head, &dataset::TrackRow::left_hand,
                      &dataset::TrackRow::right_hand}) {
      ASSERT_EQ((ra.*part).has_value(), (rb.*part).has_value()) << "frame " << k;
      if (ra.*part) {
        EXPECT_EQ(*(ra.*part), *(rb.*part)) << "frame " << k;
        ++observed;
      } else {
        ++dropped;
      }
    }
  }
  EXPECT_GT(observed, 100);
  // Per-frame noise (not a copy of the truth) and per-frame rate (the default) differ.
  const SimulatedTake tc = Simulator(SmallOptions()).Simulate(a.Scripts().back());
  double noise = 0, other = 0;
  for (std::size_t k = 0; k < ta.take.tracks.size(); ++k) {
    const auto& r = ta.take.tracks[k];
    if (r.right_hand && ta.truth[k].right_hand)
      noise += (*r.right_hand - *ta.truth[k].right_hand).norm();
    if (r.right_hand && tc.take.tracks[k].right_hand)
      other += (*r.right_hand - *tc.take.tracks[k].right_hand).norm();
  }
  EXPECT_GT(noise, 0.1);
  EXPECT_GT(other, 0.1);
}

// The grid draw has the per-frame statistics of the default draw: depth error sd as above.
TEST(TrackingNoise, GridNoiseHasTheSameDepthError) {
  TrackingNoiseOptions o = StillHandNoise();
  o.base_rate_hz = 30;
  const StereoCameraModel cam = StereoCameraModel::ForResolution(320, 240);
  const double z = 3.0;
  const double expected = z * z * o.disparity_sigma_px / (cam.focal_px * cam.baseline_m);
  EXPECT_NEAR(StillHandDepthErrorSd(o, z), expected, 0.1 * expected);
}

TEST(Simulator, NoiseSeedChangesOnlyTheNoise) {
  SimulatorOptions base = SmallOptions(), other = SmallOptions();
  other.noise_seed = 12345;
  const Simulator a(base), b(other);
  const SimulatedTake ta = a.Simulate(a.Scripts().back()), tb = b.Simulate(b.Scripts().back());
  ASSERT_EQ(ta.truth.size(), tb.truth.size());
  double differ = 0;
  for (std::size_t k = 0; k < ta.truth.size(); ++k) {
    ASSERT_EQ(*ta.truth[k].right_hand, *tb.truth[k].right_hand);
    EXPECT_EQ((*ta.take.labels)[k].phase, (*tb.take.labels)[k].phase);
    const auto &ha = ta.take.tracks[k].right_hand, &hb = tb.take.tracks[k].right_hand;
    if (ha && hb) differ += (*ha - *hb).norm();
  }
  EXPECT_GT(differ, 0.1);
}

TEST(Simulator, RejectsANoiseGridThatIsNotAMultipleOfTheFrameRate) {
  SimulatorOptions o;
  o.fps = 10;
  o.tracking.base_rate_hz = 25;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("noise-base-rate"), std::string::npos);
  o.tracking.base_rate_hz = 30;
  EXPECT_TRUE(o.IsValid(&why)) << why;
}

}  // namespace
}  // namespace pointing::sim
