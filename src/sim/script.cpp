#include "sim/script.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "common/check.h"
#include "sim/random.h"

namespace pointing::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr int kLeft = 0, kRight = 1;

// Minimum-jerk position profile (Flash & Hogan 1985) for s in [0, 1].
double MinJerk(double s) {
  s = std::clamp(s, 0.0, 1.0);
  return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
}

double Smoothstep(double edge0, double edge1, double x) {
  const double s = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return s * s * (3 - 2 * s);
}

// Rotation of `dir` by h about the body up axis and by v about the body right axis.
Eigen::Vector3d Bias(const Eigen::Vector3d& dir, const Eigen::Matrix3d& R_body, double h_deg,
                     double v_deg) {
  const Eigen::Vector3d up = R_body.col(1);
  Eigen::Vector3d d = Eigen::AngleAxisd(h_deg * kDeg, up) * dir;
  Eigen::Vector3d axis = d.cross(up);
  if (axis.norm() < 1e-6) return d;
  return Eigen::AngleAxisd(v_deg * kDeg, axis.normalized()) * d;
}

struct BodyState {
  Eigen::Vector2d xz;
  double yaw_deg = 0;
  double distance_m = 0;  // walked so far
  double speed_mps = 0;
};

BodyState EvaluateBody(const TakeScript& script, double t) {
  BodyState state;
  const BodySegment* seg = nullptr;
  for (const BodySegment& b : script.body) {
    if (t >= b.t0) seg = &b;
  }
  if (seg == nullptr) seg = &script.body.front();
  const double dt = std::max(seg->t1 - seg->t0, 1e-9);
  const double u = std::clamp((t - seg->t0) / dt, 0.0, 1.0);
  const double s = MinJerk(u);
  state.xz = seg->from_xz + s * (seg->to_xz - seg->from_xz);
  state.yaw_deg = seg->from_yaw_deg + s * (seg->to_yaw_deg - seg->from_yaw_deg);
  const double length = (seg->to_xz - seg->from_xz).norm();
  state.distance_m = seg->distance_before_m + s * length;
  const double ds = 30.0 * u * u * (1 - u) * (1 - u);  // d MinJerk / du
  state.speed_mps = (u > 0 && u < 1) ? ds * length / dt : 0.0;
  // Idle sway: small, slow shifts of weight (about 1 cm at 0.2-0.3 Hz).
  state.xz.x() += 0.008 * std::sin(2 * M_PI * 0.23 * t + script.sway[0]);
  state.xz.y() += 0.006 * std::sin(2 * M_PI * 0.17 * t + script.sway[1]);
  state.yaw_deg += 1.5 * std::sin(2 * M_PI * 0.11 * t + script.sway[2]);
  return state;
}

Eigen::Vector3d EyeOf(const Torso& torso) {
  return torso.head_center + torso.R_body * Eigen::Vector3d(0, 0.01, 0.08);
}

// The arm posture that points at `target` (camera frame).
ArmTarget AimTarget(const Subject& s, const Torso& torso, const GestureSpec& g,
                    const Eigen::Vector3d& target) {
  const bool left = g.hand == dataset::Hand::kLeft;
  const Eigen::Vector3d shoulder = left ? torso.left_shoulder : torso.right_shoulder;
  const Eigen::Matrix3d& R = torso.R_body;
  const Eigen::Vector3d up = R.col(1), outward = left ? Eigen::Vector3d(-R.col(0)) : R.col(0);
  ArmTarget out;
  if (g.scale == dataset::Scale::kLarge) {
    // Eye-fingertip alignment with the subject's bias; the arm nearly straight.
    const Eigen::Vector3d eye = EyeOf(torso);
    const Eigen::Vector3d dir =
        Bias((target - eye).normalized(), R, s.aim_bias_h_deg, s.aim_bias_v_deg);
    const double reach = 0.985 * (s.upper_arm_m + s.forearm_m) + s.hand_m;
    const Eigen::Vector3d es = eye - shoulder;
    const double b = dir.dot(es);
    const double step = -b + std::sqrt(std::max(0.0, b * b - es.squaredNorm() + reach * reach));
    const Eigen::Vector3d fingertip = eye + step * dir;
    out.hand_dir = (fingertip - shoulder).normalized();
    out.wrist = fingertip - s.hand_m * out.hand_dir;
    out.pole = (-up + 0.6 * outward).normalized();
  } else {
    // Small gesture: the upper arm stays near the body, the forearm and hand point.
    Eigen::Vector3d to_target = target - shoulder;
    Eigen::Vector3d horizontal = to_target - to_target.dot(up) * up;
    Eigen::Vector3d forward = R.col(2);
    horizontal = horizontal.norm() > 1e-6 ? Eigen::Vector3d(horizontal.normalized()) : forward;
    horizontal = (horizontal + forward).normalized();
    const double a = s.small_elevation_deg * kDeg;
    const Eigen::Vector3d upper_dir = -std::cos(a) * up + std::sin(a) * horizontal;
    const Eigen::Vector3d elbow = shoulder + s.upper_arm_m * upper_dir + 0.03 * outward;
    const Eigen::Vector3d dir =
        Bias((target - elbow).normalized(), R, s.forearm_bias_h_deg, s.forearm_bias_v_deg);
    out.hand_dir = dir;
    out.wrist = elbow + s.forearm_m * dir;
    const Eigen::Vector3d sw = (out.wrist - shoulder).normalized();
    out.pole = (elbow - shoulder) - (elbow - shoulder).dot(sw) * sw;
    if (out.pole.norm() < 1e-6) out.pole = -up;
  }
  return out;
}

ArmTarget ModeTarget(const TakeScript& script, const Torso& torso, int side, ArmMode mode,
                     int gesture, double t) {
  const Subject& s = script.subject;
  const Eigen::Matrix3d& R = torso.R_body;
  const double sign = side == kRight ? 1.0 : -1.0;  // towards this arm's side
  const Eigen::Vector3d shoulder = side == kRight ? torso.right_shoulder : torso.left_shoulder;
  auto local = [&](double right, double up, double forward) {
    return Eigen::Vector3d(R * Eigen::Vector3d(right, up, forward));
  };
  ArmTarget out;
  switch (mode) {
    case ArmMode::kRest: {
      const double arm = s.upper_arm_m + s.forearm_m;
      out.wrist = shoulder + local(sign * 0.03, -0.965 * arm, 0.05);
      out.hand_dir = local(0, -1, 0.15).normalized();
      out.pole = local(0, 0, -1);
      break;
    }
    case ArmMode::kClasp:
      out.wrist = torso.pelvis + local(sign * 0.04, 0.02, 0.2);
      out.hand_dir = local(-sign, -0.6, 0.3).normalized();
      out.pole = local(sign, -0.3, -0.5).normalized();
      break;
    case ArmMode::kChest:
      out.wrist = torso.chest + local(-sign * 0.02, -0.04, 0.17);
      out.hand_dir = local(-sign, 0.3, 0.1).normalized();
      out.pole = local(sign, -1, 0).normalized();
      break;
    case ArmMode::kScratch: {
      // Hand at the side of the head, fingers moving (3 Hz, 1 cm).
      out.wrist = torso.head_center + local(sign * 0.13, -0.12, 0.02);
      out.wrist += local(0, 0.01 * std::sin(2 * M_PI * 3.0 * t), 0);
      out.hand_dir = local(-sign * 0.3, 1, 0).normalized();
      out.pole = local(sign, -1, 0).normalized();
      break;
    }
    case ArmMode::kWave: {
      out.wrist = shoulder + local(sign * 0.3, 0.3, 0.12);
      out.wrist += local(sign * 0.12 * std::sin(2 * M_PI * 1.8 * t), 0, 0);
      out.hand_dir = local(0, 1, 0);
      out.pole = local(sign, -1, 0).normalized();
      break;
    }
    case ArmMode::kAim: {
      const GestureSpec& g = script.gestures.at(gesture);
      out = AimTarget(s, torso, g, g.TargetAt(t));
      break;
    }
    case ArmMode::kCross:
      // Wrist in front of the other side of the chest; the right hand higher and further
      // forward, so the two pass each other without touching.
      out.wrist = torso.chest + local(-sign * 0.16, sign > 0 ? 0.08 : 0.0, sign > 0 ? 0.3 : 0.22);
      out.hand_dir = local(-sign, 0.2, 0.4).normalized();
      out.pole = local(sign, -1, 0).normalized();
      break;
    case ArmMode::kReachOut: {
      // The arm stretched out sideways at shoulder height.
      const double arm = s.upper_arm_m + s.forearm_m;
      out.wrist = shoulder + local(sign * 0.97 * arm, 0.05, 0.1);
      out.hand_dir = local(sign, 0.05, 0.1).normalized();
      out.pole = local(0, -1, -0.3).normalized();
      break;
    }
    case ArmMode::kCoverFace: {
      // The hand centroid 10 cm in front of the face on its line of sight to the camera,
      // fingers up: the palm hides the middle of the face.
      const Eigen::Vector3d to_camera = (-torso.head_center).normalized();
      const Eigen::Vector3d centroid = torso.head_center + 0.195 * to_camera;
      out.hand_dir = local(-sign * 0.15, 1, 0).normalized();
      out.wrist = centroid - 0.35 * s.hand_m * out.hand_dir;
      out.pole = local(sign, -1, 0).normalized();
      break;
    }
  }
  return out;
}

ArmTarget Lerp(const ArmTarget& a, const ArmTarget& b, double s) {
  ArmTarget out;
  out.wrist = (1 - s) * a.wrist + s * b.wrist;
  out.hand_dir = ((1 - s) * a.hand_dir + s * b.hand_dir).normalized();
  out.pole = (1 - s) * a.pole.normalized() + s * b.pole.normalized();
  return out;
}

ArmPose EvaluateArm(const TakeScript& script, const Torso& torso, int side, double t,
                    const BodyState& body) {
  const std::vector<ArmSegment>& segments = script.arms[side];
  const ArmSegment* seg = &segments.front();
  for (const ArmSegment& a : segments) {
    if (t >= a.t0) seg = &a;
  }
  const double u = std::clamp((t - seg->t0) / std::max(seg->t1 - seg->t0, 1e-9), 0.0, 1.0);
  const double s = seg->from == seg->to ? 1.0 : MinJerk(u);
  ArmTarget target = ModeTarget(script, torso, side, seg->to, seg->gesture, t);
  if (seg->from != seg->to) {
    target = Lerp(ModeTarget(script, torso, side, seg->from, seg->gesture, t), target, s);
  }
  const Subject& subject = script.subject;
  // Arm swing while walking, in counter-phase to the legs.
  if (body.speed_mps > 0.05) {
    const double phase = 2 * M_PI * body.distance_m / 1.3 + (side == kLeft ? 0 : M_PI);
    const double rest =
        (seg->from == ArmMode::kRest ? 1 - s : 0) + (seg->to == ArmMode::kRest ? s : 0);
    target.wrist +=
        rest * std::min(1.0, body.speed_mps) * 0.15 * std::sin(phase) * torso.R_body.col(2);
  }
  // Physiological tremor while aiming (two incommensurate components per axis).
  const double aim = (seg->from == ArmMode::kAim ? 1 - s : 0) + (seg->to == ArmMode::kAim ? s : 0);
  if (aim > 0) {
    const double a = subject.tremor_amplitude_m, f = subject.tremor_hz;
    const double ph = script.sway[3] + side;
    const Eigen::Vector3d tremor(a * std::sin(2 * M_PI * f * t + ph),
                                 a * std::sin(2 * M_PI * 1.13 * f * t + 2 * ph),
                                 a * std::sin(2 * M_PI * 0.91 * f * t + 3 * ph));
    // Slow postural drift of the arm while holding (about 5 mm at 0.4 Hz).
    const Eigen::Vector3d drift(0.004 * std::sin(2 * M_PI * 0.41 * t + script.sway[4]),
                                0.004 * std::sin(2 * M_PI * 0.37 * t + script.sway[5]), 0);
    target.wrist += aim * (tremor + drift);
  }
  const Eigen::Vector3d shoulder = side == kRight ? torso.right_shoulder : torso.left_shoulder;
  return SolveArm(subject, shoulder, target, side == kLeft);
}

// Which gesture (if any) the head attends to at time t, with a weight 0..1.
std::pair<const GestureSpec*, double> Attention(const TakeScript& script, double t) {
  for (const GestureSpec& g : script.gestures) {
    if (t < g.move_start_s - 0.4 || t > g.return_end_s) continue;
    const double w = Smoothstep(g.move_start_s - 0.4, g.hold_start_s, t) *
                     (1.0 - Smoothstep(g.hold_end_s, g.return_end_s, t));
    return {&g, w};
  }
  return {nullptr, 0.0};
}

class ScriptBuilder {
 public:
  ScriptBuilder(const World& world, const Subject& subject, std::uint64_t seed,
                const MotionOptions& options)
      : world_(world), options_(options), rng_(seed) {
    script_.subject = subject;
    script_.scene = world.scene;
    for (double& p : script_.sway) p = rng_.Uniform(0, 2 * M_PI);
    xz_ = subject.home_xz;
    yaw_ = subject.home_yaw_deg;
    script_.arms[kLeft].push_back({0, 0, ArmMode::kRest, ArmMode::kRest, -1});
    script_.arms[kRight].push_back({0, 0, ArmMode::kRest, ArmMode::kRest, -1});
    script_.body.push_back({0, 0, xz_, xz_, yaw_, yaw_, 0});
  }

  TakeScript& script() { return script_; }
  Rng& rng() { return rng_; }
  double now() const { return t_; }
  const Eigen::Vector2d& place() const { return xz_; }
  double yaw() const { return yaw_; }
  Torso CurrentTorso() const {
    return MakeTorso(script_.subject, Eigen::Vector3d(xz_.x(), world_.room.floor_y(), xz_.y()),
                     BodyRotation(yaw_));
  }

  // Body moves (min-jerk) to a place and yaw over `duration`.
  void MoveBody(const Eigen::Vector2d& to_xz, double to_yaw, double duration) {
    BodySegment b{t_, t_ + duration, xz_, to_xz, yaw_, to_yaw, walked_};
    walked_ += (to_xz - xz_).norm();
    script_.body.push_back(b);
    xz_ = to_xz;
    yaw_ = to_yaw;
    Idle(duration, /*allow_action=*/false);
  }

  // Walks to a place: turn towards the heading, walk, turn to the final yaw.
  void WalkTo(const Eigen::Vector2d& to_xz, double final_yaw) {
    const Eigen::Vector2d d = to_xz - xz_;
    if (d.norm() < 0.05) return;
    // yaw: forward = (sin yaw, -cos yaw) in (x, z).
    double heading = std::atan2(d.x(), -d.y()) / kDeg;
    // Walking away from the camera is shown as walking backwards a little: clamp the turn.
    heading = std::clamp(heading, -70.0, 70.0);
    const double speed = rng_.Uniform(options_.min_walk_speed_mps, options_.max_walk_speed_mps);
    MoveBody(xz_, heading, 0.5);
    MoveBody(to_xz, heading, d.norm() / speed * 1.3);
    MoveBody(to_xz, final_yaw, 0.5);
  }

  // Non-gesture time: rest, or an idle action on one arm.
  void Idle(double duration, bool allow_action) {
    if (allow_action && duration > 1.6 && rng_.Bernoulli(options_.idle_action_probability)) {
      const int side = rng_.Int(0, 1);
      const double r = rng_.Uniform(0, 1);
      const ArmMode mode = r < 0.35   ? ArmMode::kScratch
                           : r < 0.55 ? ArmMode::kWave
                           : r < 0.8  ? ArmMode::kChest
                                      : ArmMode::kClasp;
      const double go = rng_.Uniform(0.5, 0.9), back = rng_.Uniform(0.5, 0.9);
      const double hold = std::max(0.2, duration - go - back);
      ArmAction(side, mode == ArmMode::kClasp, mode, go, hold, back);  // clasp: both hands
      return;
    }
    t_ += duration;
    Rest(0.0);
  }

  // From now: the arm `side` (and the other one if `both`) goes from rest to `mode` over `go`
  // seconds, holds it for `hold` and returns over `back`; the builder's time moves past it.
  void ArmAction(int side, bool both, ArmMode mode, double go, double hold, double back) {
    const double t0 = t_;
    for (int s : {side, 1 - side}) {
      if (s != side && !both) continue;
      AddArm(s, {t0, t0 + go, ArmMode::kRest, mode, -1});
      AddArm(s, {t0 + go, t0 + go + hold, mode, mode, -1});
      AddArm(s, {t0 + go + hold, t0 + go + hold + back, mode, ArmMode::kRest, -1});
    }
    t_ = t0 + go + hold + back;
    Rest(0.0);
  }

  void Rest(double duration) {
    for (int side : {kLeft, kRight}) {
      if (script_.arms[side].back().t1 < t_ + duration) {
        AddArm(side,
               {script_.arms[side].back().t1, t_ + duration, ArmMode::kRest, ArmMode::kRest, -1});
      }
    }
    t_ += duration;
  }

  // Adds a gesture starting now; returns its index.
  int AddGesture(GestureSpec g, bool mouse) {
    const int index = static_cast<int>(script_.gestures.size());
    g.id = index + 1;
    const double move = rng_.Uniform(options_.min_move_s, options_.max_move_s);
    const double hold = mouse ? rng_.Uniform(options_.min_mouse_hold_s, options_.max_mouse_hold_s)
                              : rng_.Uniform(options_.min_hold_s, options_.max_hold_s);
    const double back = rng_.Uniform(options_.min_return_s, options_.max_return_s);
    g.move_start_s = t_;
    g.hold_start_s = t_ + move;
    g.hold_end_s = g.hold_start_s + hold;
    g.return_end_s = g.hold_end_s + back;
    script_.gestures.push_back(g);
    const int side = g.hand == dataset::Hand::kLeft ? kLeft : kRight;
    AddArm(side, {g.move_start_s, g.hold_start_s, ArmMode::kRest, ArmMode::kAim, index});
    AddArm(side, {g.hold_start_s, g.hold_end_s, ArmMode::kAim, ArmMode::kAim, index});
    AddArm(side, {g.hold_end_s, g.return_end_s, ArmMode::kAim, ArmMode::kRest, index});
    t_ = g.return_end_s;
    Rest(0.0);
    return index;
  }

  TakeScript Finish(double tail_s) {
    Rest(tail_s);
    script_.duration_s = t_;
    BodySegment last{t_, t_ + 1.0, xz_, xz_, yaw_, yaw_, walked_};
    script_.body.push_back(last);
    return script_;
  }

 private:
  void AddArm(int side, const ArmSegment& seg) {
    std::vector<ArmSegment>& arm = script_.arms[side];
    if (arm.back().t1 < seg.t0 - 1e-12) {
      arm.push_back({arm.back().t1, seg.t0, ArmMode::kRest, ArmMode::kRest, -1});
    }
    arm.push_back(seg);
  }

  const World& world_;
  MotionOptions options_;
  Rng rng_;
  TakeScript script_;
  double t_ = 0;
  double walked_ = 0;
  Eigen::Vector2d xz_;
  double yaw_ = 0;
};

// markers_test has one marker per direction: its small gestures (20 deg steps) point at the
// large gestures' markers (10 deg steps), as the paper's test markers are one set.
std::string MarkerId(const MarkerSpec& m, Session session) {
  char id[40];
  const char* set = session == Session::kMarkersTest    ? "test"
                    : m.scale == dataset::Scale::kLarge ? "large"
                                                        : "small";
  std::snprintf(id, sizeof(id), "marker_%s_h%03d_v%03d", set,
                static_cast<int>(std::lround(m.h_deg)), static_cast<int>(std::lround(m.v_deg)));
  return id;
}

}  // namespace

Eigen::Vector3d GestureSpec::TargetAt(double time_s) const {
  if (time_s <= hold_start_s || hold_end_s <= hold_start_s) return target_start;
  const double s = MinJerk((time_s - hold_start_s) / (hold_end_s - hold_start_s));
  return target_start + s * (target_end - target_start);
}

std::string_view ToString(Session session) {
  switch (session) {
    case Session::kMarkersLarge:
      return "markers_large";
    case Session::kMarkersSmall:
      return "markers_small";
    case Session::kMarkersTest:
      return "markers_test";
    case Session::kCascade:
      return "cascade";
  }
  return "cascade";
}

Eigen::Vector3d HemisphereDirection(double h_deg, double v_deg) {
  const double h = h_deg * kDeg, v = v_deg * kDeg;
  return {std::sin(v) * std::cos(h), -std::cos(v), std::sin(v) * std::sin(h)};
}

std::vector<MarkerSpec> MarkerDirections(Session session) {
  const std::vector<double> grid = {0, 20, 40, 60, 80, 90, 100, 120, 140, 160, 180};
  std::vector<MarkerSpec> out;
  using dataset::Scale;
  switch (session) {
    case Session::kMarkersLarge:
      out.push_back({90, 0, Scale::kLarge});
      for (double v : grid) {
        if (v == 0 || v == 180) continue;
        for (double h : grid) out.push_back({h, v, Scale::kLarge});
      }
      out.push_back({90, 180, Scale::kLarge});
      break;
    case Session::kMarkersSmall:
      for (double v : {80.0, 90.0, 100.0}) {
        for (double h : grid) out.push_back({h, v, Scale::kSmall});
      }
      for (double v : {40.0, 60.0, 120.0, 140.0}) out.push_back({90, v, Scale::kSmall});
      break;
    case Session::kMarkersTest:
      for (int h = 0; h <= 180; h += 10) out.push_back({double(h), 90, Scale::kLarge});
      for (int h = 0; h <= 180; h += 20) out.push_back({double(h), 90, Scale::kSmall});
      break;
    case Session::kCascade:
      break;
  }
  return out;
}

TakeScript MakeMarkerTake(const World& world, const Subject& subject, Session session,
                          std::uint64_t seed, const MotionOptions& options) {
  POINTING_CHECK(session != Session::kCascade, "MakeMarkerTake needs a marker session");
  ScriptBuilder builder(world, subject, seed, options);
  TakeScript& script = builder.script();
  script.name = std::string(ToString(session));
  script.session = session;
  script.own_scene = true;
  builder.Rest(builder.rng().Uniform(1.0, 2.0));
  const Torso torso = builder.CurrentTorso();
  for (const MarkerSpec& m : MarkerDirections(session)) {
    GestureSpec g;
    g.task = dataset::Task::kTargetSelection;
    g.scale = m.scale;
    g.hand = subject.handedness;
    g.direction_hv_deg = Eigen::Vector2d(m.h_deg, m.v_deg);
    const Eigen::Vector3d shoulder =
        g.hand == dataset::Hand::kLeft ? torso.left_shoulder : torso.right_shoulder;
    const Eigen::Vector3d dir = torso.R_body * HemisphereDirection(m.h_deg, m.v_deg);
    g.target_start = g.target_end = world.room.Intersect(shoulder, dir);
    g.target_id = MarkerId(m, session);
    if (script.scene.Find(g.target_id) == nullptr) {
      dataset::SceneObject marker;
      marker.id = g.target_id;
      marker.center = g.target_start;
      marker.size = Eigen::Vector3d(0.05, 0.05, 0.05);
      script.scene.objects.push_back(marker);
    }
    builder.AddGesture(g, false);
    builder.Idle(builder.rng().Uniform(options.min_gap_s, options.max_gap_s), true);
  }
  return builder.Finish(1.0);
}

namespace {

// The gestures of a cascade take; `episode(k)` runs before gesture k >= 1 and once after the
// last one (k == gestures), with the arms at rest.
void CascadeGestures(const World& world, const Subject& subject, int gestures,
                     const MotionOptions& options, ScriptBuilder& builder,
                     const std::function<void(int)>& episode) {
  Rng& rng = builder.rng();
  const Room& room = world.room;
  std::vector<const dataset::SceneObject*> objects;
  const dataset::SceneObject* screen = nullptr;
  for (const auto& o : world.scene.objects) {
    if (o.kind == dataset::SceneObject::Kind::kScreen) {
      if (screen == nullptr) screen = &o;
    } else {
      objects.push_back(&o);
    }
  }
  std::array<dataset::Task, 3> first = {
      dataset::Task::kTargetSelection, dataset::Task::kRobotGuidance, dataset::Task::kVirtualMouse};
  std::shuffle(first.begin(), first.end(), rng.engine());
  builder.Rest(rng.Uniform(1.0, 2.0));
  for (int k = 0; k < gestures; ++k) {
    if (k > 0 && episode) episode(k);
    // Where the person stands for this gesture.
    Eigen::Vector2d place = builder.place();
    if (k > 0 && rng.Bernoulli(options.walk_probability)) {
      for (int tries = 0; tries < 20; ++tries) {
        Eigen::Vector2d p(rng.Uniform(-1.2, 1.2), rng.Uniform(2.0, 4.0));
        if ((p - place).norm() > 0.5) {
          place = p;
          break;
        }
      }
    }
    dataset::Task task = k < 3 ? first[k] : [&] {
      const double r = rng.Uniform(0, 1);
      return r < 0.5    ? dataset::Task::kTargetSelection
             : r < 0.75 ? dataset::Task::kRobotGuidance
                        : dataset::Task::kVirtualMouse;
    }();
    if (task == dataset::Task::kVirtualMouse && screen == nullptr)
      task = dataset::Task::kTargetSelection;
    const Eigen::Vector3d stand(place.x(), room.floor_y(), place.y());
    const Eigen::Vector3d chest = stand + Eigen::Vector3d(0, -0.8 * subject.height_m, 0);
    GestureSpec g;
    g.task = task;
    g.scale =
        rng.Bernoulli(options.large_fraction) ? dataset::Scale::kLarge : dataset::Scale::kSmall;
    if (task == dataset::Task::kTargetSelection) {
      std::vector<const dataset::SceneObject*> candidates;
      for (const auto* o : objects) {
        const Eigen::Vector3d d = o->center - chest;
        // Frontal half-space of someone roughly facing the robot, not right next to them.
        if (d.z() < 0.3 && Eigen::Vector2d(d.x(), d.z()).norm() > 0.8) candidates.push_back(o);
      }
      if (candidates.empty()) candidates = objects;
      const auto* o = candidates[rng.Int(0, static_cast<int>(candidates.size()) - 1)];
      g.target_id = o->id;
      g.target_start = g.target_end = o->center;
    } else if (task == dataset::Task::kRobotGuidance) {
      Eigen::Vector3d p;
      for (int tries = 0; tries < 50; ++tries) {
        const double angle = rng.Uniform(-80, 80) * kDeg;  // around "towards the robot"
        const double dist = rng.Uniform(1.0, 2.5);
        p = Eigen::Vector3d(place.x() + dist * std::sin(angle), room.floor_y(),
                            place.y() - dist * std::cos(angle));
        if (room.Contains(p - Eigen::Vector3d(0, 0.01, 0), 0.005) && p.x() > room.min_x() + 0.3 &&
            p.x() < room.max_x() - 0.3 && p.z() > room.min_z() + 0.3)
          break;
      }
      g.target_start = g.target_end = p;
    } else {
      g.target_id = screen->id;
      g.target_start = ScreenPoint(*screen, rng.Uniform(0.1, 0.9), rng.Uniform(0.1, 0.9));
      g.target_end = ScreenPoint(*screen, rng.Uniform(0.1, 0.9), rng.Uniform(0.1, 0.9));
    }
    // Face roughly towards the target, within the +-30 deg of the issue.
    const Eigen::Vector3d to = g.target_start - stand;
    const double toward = std::atan2(to.x(), -to.z()) / kDeg;
    const double yaw = std::clamp(0.4 * toward + rng.Normal(0, 8), -30.0, 30.0);
    // Hand: the dominant one unless the target is well on the other side.
    const double side = BodyRotation(yaw).col(0).dot(to);  // > 0: person's right
    const dataset::Hand dominant = subject.handedness;
    const dataset::Hand other =
        dominant == dataset::Hand::kLeft ? dataset::Hand::kRight : dataset::Hand::kLeft;
    const bool far_side = (dominant == dataset::Hand::kRight ? -side : side) > 0.8;
    g.hand = far_side && rng.Bernoulli(0.7) ? other : dominant;
    if (place != builder.place()) {
      builder.Idle(rng.Uniform(0.3, 1.0), false);
      builder.WalkTo(place, yaw);
    } else if (std::abs(yaw - builder.yaw()) > 3) {
      builder.MoveBody(place, yaw, 0.6);
    }
    builder.Idle(rng.Uniform(options.min_cascade_gap_s, options.max_cascade_gap_s), true);
    builder.AddGesture(g, task == dataset::Task::kVirtualMouse);
  }
  if (gestures > 0 && episode) episode(gestures);
  builder.Idle(rng.Uniform(1.0, 2.0), false);
}

}  // namespace

TakeScript MakeCascadeTake(const World& world, const Subject& subject, const std::string& name,
                           int gestures, std::uint64_t seed, const MotionOptions& options) {
  POINTING_CHECK(gestures >= 0, "gesture count must be >= 0");
  ScriptBuilder builder(world, subject, seed, options);
  TakeScript& script = builder.script();
  script.name = name;
  script.session = Session::kCascade;
  CascadeGestures(world, subject, gestures, options, builder, {});
  return builder.Finish(0.5);
}

std::string_view ToString(Scenario scenario) {
  switch (scenario) {
    case Scenario::kNone:
      return "none";
    case Scenario::kCrossing:
      return "crossing";
    case Scenario::kLeaveView:
      return "leave_view";
    case Scenario::kTwoPeople:
      return "two_people";
    case Scenario::kNoPerson:
      return "no_person";
    case Scenario::kFaceCovered:
      return "face_covered";
    case Scenario::kDepthMissing:
      return "depth_missing";
  }
  return "none";
}

Scenario ParseScenario(std::string_view name) {
  for (Scenario s :
       {Scenario::kNone, Scenario::kCrossing, Scenario::kLeaveView, Scenario::kTwoPeople,
        Scenario::kNoPerson, Scenario::kFaceCovered, Scenario::kDepthMissing}) {
    if (ToString(s) == name) return s;
  }
  throw std::invalid_argument("unknown scenario '" + std::string(name) +
                              "' (expected none, crossing, leave_view, two_people, no_person, "
                              "face_covered or depth_missing)");
}

namespace {

constexpr std::uint64_t kFaultKey = 0x4641554c54ULL;      // "FAULT"
constexpr std::uint64_t kBystanderKey = 0x4259535441ULL;  // "BYSTA"

// Horizontal image fraction (0 left edge, 1 right edge) of a camera-frame point straight ahead
// at depth z: both simulated cameras have f / width = 1.25.
double ImageFractionU(double x_m, double z_m) { return 0.5 + 1.25 * x_m / z_m; }

// A person who never points, idling and walking behind the pointing person (z 4.6-5.2 m, behind
// the 2-4 m the pointing person uses) for `duration_s`.
TakeScript MakeBystander(const World& world, double duration_s, std::uint64_t seed,
                         const MotionOptions& options) {
  Rng rng(seed);
  Subject bystander = MakeSubjects(2, DeriveSeed(seed, {kBystanderKey}))[1];
  bystander.id = "bystander";
  bystander.home_xz = Eigen::Vector2d(rng.Uniform(-1.4, 1.4), rng.Uniform(4.6, 5.2));
  ScriptBuilder builder(world, bystander, DeriveSeed(seed, {2}), options);
  builder.script().name = "bystander";
  while (builder.now() < duration_s) {
    builder.Idle(rng.Uniform(2.0, 5.0), true);
    if (rng.Bernoulli(0.5)) {
      builder.WalkTo(Eigen::Vector2d(rng.Uniform(-1.4, 1.4), rng.Uniform(4.6, 5.2)),
                     rng.Uniform(-25, 25));
    }
  }
  return builder.Finish(0.0);
}

}  // namespace

TakeScript MakeFaultTake(const World& world, const Subject& subject, const std::string& name,
                         Scenario scenario, int gestures, std::uint64_t seed,
                         const MotionOptions& options) {
  POINTING_CHECK(gestures >= 0, "gesture count must be >= 0");
  if (scenario == Scenario::kNone)
    return MakeCascadeTake(world, subject, name, gestures, seed, options);
  ScriptBuilder builder(world, subject, seed, options);
  Rng rng(DeriveSeed(seed, {kFaultKey}));
  TakeScript& script = builder.script();
  script.name = name;
  script.session = Session::kCascade;
  script.scenario = scenario;
  if (scenario == Scenario::kNoPerson) {
    script.person_present = false;
    builder.Rest(15.0);
    script.faults.push_back({"no_person", 0.0, 15.0});
    return builder.Finish(0.0);
  }
  const int dominant = subject.handedness == dataset::Hand::kLeft ? kLeft : kRight;
  // Which of the person's arms is on the camera's +x side: facing the camera, the person's
  // right is the camera's -x.
  auto arm_towards = [](double side_x) { return side_x > 0 ? kLeft : kRight; };
  auto episode = [&](int k) {
    const double t0 = builder.now();
    const Eigen::Vector2d place = builder.place();
    const double side_x = place.x() >= 0 ? 1.0 : -1.0;
    switch (scenario) {
      case Scenario::kCrossing: {
        const double go = rng.Uniform(0.5, 0.8), hold = rng.Uniform(0.8, 1.5),
                     back = rng.Uniform(0.5, 0.8);
        builder.ArmAction(kLeft, /*both=*/true, ArmMode::kCross, go, hold, back);
        script.faults.push_back({"crossing", t0, builder.now()});
        break;
      }
      case Scenario::kLeaveView:
        if (k % 2 == 1) {
          // Out of the side of the view (the view's half-width is 0.4 z) and back.
          builder.WalkTo(Eigen::Vector2d(side_x * 2.0, rng.Uniform(2.3, 2.8)), 0.0);
          builder.Idle(rng.Uniform(2.0, 3.0), false);
          builder.WalkTo(Eigen::Vector2d(side_x * rng.Uniform(0.0, 0.6), rng.Uniform(2.5, 3.2)),
                         rng.Uniform(-15, 15));
          script.faults.push_back({"leave_view", t0, builder.now()});
        } else {
          // Near the edge of the view, the outer arm stretched out of it.
          const double z = rng.Uniform(2.3, 2.8);
          builder.WalkTo(Eigen::Vector2d(side_x * (0.4 * z - 0.3), z), 0.0);
          const double t1 = builder.now();
          builder.ArmAction(arm_towards(side_x), false, ArmMode::kReachOut, rng.Uniform(0.6, 0.9),
                            rng.Uniform(1.5, 2.5), rng.Uniform(0.6, 0.9));
          script.faults.push_back({"hand_out_of_view", t1, builder.now()});
        }
        break;
      case Scenario::kFaceCovered: {
        const double go = rng.Uniform(0.5, 0.8), hold = rng.Uniform(1.5, 3.0),
                     back = rng.Uniform(0.5, 0.8);
        builder.ArmAction(dominant, false, ArmMode::kCoverFace, go, hold, back);
        script.faults.push_back({"face_covered", t0, builder.now()});
        break;
      }
      case Scenario::kDepthMissing: {
        BlankRegion blank;
        blank.t0 = t0;
        blank.t1 = t0 + rng.Uniform(1.5, 3.0);
        if (k % 2 == 1) {
          // A black region over the person's half of the image (lens covered), person included.
          const double u = ImageFractionU(place.x(), place.y());
          blank.u0 = std::clamp(u - 0.3, 0.0, 1.0);
          blank.u1 = std::clamp(u + 0.3, 0.0, 1.0);
          blank.grey = 0;
        } else {
          // A blank white wall behind the person: no texture to match around them.
          blank.background_only = true;
          blank.grey = 235;
        }
        script.blanks.push_back(blank);
        builder.Idle(blank.t1 - t0, false);
        script.faults.push_back(
            {blank.background_only ? "depth_blank_background" : "depth_black", t0, blank.t1});
        break;
      }
      case Scenario::kTwoPeople:
      case Scenario::kNoPerson:
      case Scenario::kNone:
        break;
    }
    // Time to recover before the next gesture.
    builder.Idle(rng.Uniform(1.0, 2.0), false);
  };
  CascadeGestures(world, subject, gestures, options, builder, episode);
  TakeScript out = builder.Finish(0.5);
  if (scenario == Scenario::kTwoPeople) {
    out.bystanders.push_back(
        MakeBystander(world, out.duration_s, DeriveSeed(seed, {kBystanderKey}), options));
    out.faults.push_back({"two_people", 0.0, out.duration_s});
  }
  return out;
}

BodyPose EvaluatePose(const TakeScript& script, double t) {
  const Subject& s = script.subject;
  const BodyState body = EvaluateBody(script, t);
  const double floor_y = script.scene.floor_point.y();
  const Eigen::Vector3d root(body.xz.x(), floor_y, body.xz.y());
  const Eigen::Matrix3d R = BodyRotation(body.yaw_deg);
  const Torso torso = MakeTorso(s, root, R);
  BodyPose pose;
  pose.root = root;
  pose.R_body = R;
  pose.pelvis = torso.pelvis;
  pose.chest = torso.chest;
  pose.neck = torso.neck;
  pose.head_center = torso.head_center;
  const double scale = s.height_m / 1.75;
  pose.head_radii = Eigen::Vector3d(0.078, 0.112, 0.095) * scale;
  // Head: looks at the robot (camera origin) when idle, at the target while gesturing.
  Eigen::Vector3d look = (Eigen::Vector3d::Zero() - torso.head_center).normalized();
  look = (0.6 * look + 0.4 * R.col(2)).normalized();
  const auto [gesture, weight] = Attention(script, t);
  if (gesture != nullptr && weight > 0) {
    const Eigen::Vector3d at = (gesture->TargetAt(t) - torso.head_center).normalized();
    look = ((1 - weight) * look + weight * at).normalized();
  }
  // Head yaw/pitch relative to the body, limited to what a neck does.
  const Eigen::Vector3d local = R.transpose() * look;  // (right, up, forward)
  const double rel_yaw = std::clamp(std::atan2(-local.x(), local.z()) / kDeg, -70.0, 70.0);
  const double pitch = std::clamp(std::asin(std::clamp(local.y(), -1.0, 1.0)) / kDeg, -40.0, 35.0);
  const Eigen::Matrix3d Ry = BodyRotation(body.yaw_deg + rel_yaw);
  const Eigen::Vector3d right = Ry.col(0);
  // Pitch up (positive) rotates forward towards up about the right axis.
  const Eigen::AngleAxisd tilt(pitch * kDeg, right);
  pose.R_head.col(0) = right;
  pose.R_head.col(1) = tilt * Ry.col(1);
  pose.R_head.col(2) = tilt * Ry.col(2);
  pose.face = pose.head_center +
              pose.R_head * Eigen::Vector3d(0, -0.02 * scale, pose.head_radii.z() * 0.97);
  pose.eye = pose.head_center + pose.R_head * Eigen::Vector3d(0, 0.01 * scale, 0.08 * scale);
  pose.aim_eye = EyeOf(torso);
  pose.left = EvaluateArm(script, torso, kLeft, t, body);
  pose.right = EvaluateArm(script, torso, kRight, t, body);
  // Legs: hips, knees and ankles; a pendulum gait while walking.
  const double h = s.height_m;
  const double thigh = 0.245 * h, shank = 0.246 * h;
  pose.left_hip = torso.pelvis + R * Eigen::Vector3d(-0.09 * scale, -0.02, 0);
  pose.right_hip = torso.pelvis + R * Eigen::Vector3d(0.09 * scale, -0.02, 0);
  const double gait = std::min(1.0, body.speed_mps);
  auto leg = [&](const Eigen::Vector3d& hip, double phase, Eigen::Vector3d* knee,
                 Eigen::Vector3d* ankle) {
    const double swing = gait * 0.4 * std::sin(phase);  // rad
    const double bend = gait * 0.5 * std::max(0.0, std::sin(phase + 0.8));
    *knee = hip + R * Eigen::Vector3d(0, -thigh * std::cos(swing), thigh * std::sin(swing));
    *ankle = *knee + R * Eigen::Vector3d(0, -shank * std::cos(swing - bend),
                                         shank * std::sin(swing - bend));
  };
  const double phase = 2 * M_PI * body.distance_m / 1.3;
  leg(pose.left_hip, phase, &pose.left_knee, &pose.left_ankle);
  leg(pose.right_hip, phase + M_PI, &pose.right_knee, &pose.right_ankle);
  return pose;
}

dataset::LabelRow EvaluateLabel(const TakeScript& script, double t) {
  dataset::LabelRow row;
  for (const GestureSpec& g : script.gestures) {
    if (t < g.move_start_s || t >= g.hold_end_s) continue;
    row.phase = t < g.hold_start_s ? dataset::Phase::kMoveTo : dataset::Phase::kPointTo;
    row.task = g.task;
    row.target = g.target_id;
    row.target_point = g.TargetAt(t);
    row.hand = g.hand;
    row.scale = g.scale;
    row.gesture = g.id;
    break;
  }
  return row;
}

}  // namespace pointing::sim
