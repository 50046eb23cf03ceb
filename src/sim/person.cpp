#include "sim/person.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "common/check.h"
#include "sim/random.h"

namespace pointing::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Skin tones (linear RGB) from light to dark, roughly Fitzpatrick I-VI as photographed.
const std::array<Eigen::Vector3d, 6> kSkinTones = {
    Eigen::Vector3d(0.93, 0.76, 0.67), Eigen::Vector3d(0.87, 0.67, 0.55),
    Eigen::Vector3d(0.80, 0.58, 0.45), Eigen::Vector3d(0.68, 0.47, 0.34),
    Eigen::Vector3d(0.52, 0.35, 0.25), Eigen::Vector3d(0.36, 0.24, 0.17)};
const std::array<Eigen::Vector3d, 10> kClothes = {
    Eigen::Vector3d(0.15, 0.25, 0.55), Eigen::Vector3d(0.55, 0.12, 0.12),
    Eigen::Vector3d(0.12, 0.40, 0.20), Eigen::Vector3d(0.20, 0.20, 0.22),
    Eigen::Vector3d(0.75, 0.72, 0.65), Eigen::Vector3d(0.45, 0.30, 0.55),
    Eigen::Vector3d(0.10, 0.45, 0.50), Eigen::Vector3d(0.60, 0.50, 0.15),
    Eigen::Vector3d(0.35, 0.35, 0.40), Eigen::Vector3d(0.05, 0.08, 0.20)};

Eigen::Vector3d Jitter(const Eigen::Vector3d& c, double sd, Rng& rng) {
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) out[i] = std::clamp(c[i] + rng.Normal(0, sd), 0.02, 0.98);
  return out;
}

}  // namespace

std::vector<Subject> MakeSubjects(int count, std::uint64_t seed, const SubjectOptions& options) {
  POINTING_CHECK(count >= 1, "at least one subject is needed");
  // Heights are stratified over [min, max] so that any 12 subjects span the range.
  std::vector<int> order(count);
  std::iota(order.begin(), order.end(), 0);
  Rng order_rng(DeriveSeed(seed, {0x48454947ULL /*"HEIG"*/, static_cast<std::uint64_t>(count)}));
  std::shuffle(order.begin(), order.end(), order_rng.engine());
  std::vector<Subject> subjects;
  subjects.reserve(count);
  for (int i = 0; i < count; ++i) {
    Rng rng(DeriveSeed(seed, {0x5355424aULL /*"SUBJ"*/, static_cast<std::uint64_t>(i)}));
    Subject s;
    s.index = i;
    s.seed = DeriveSeed(seed, {0x50455253ULL /*PERS*/, static_cast<std::uint64_t>(i)});
    char id[16];
    std::snprintf(id, sizeof(id), "s%02d", i + 1);
    s.id = id;
    const double stratum = count == 1 ? 0.5 : (order[i] + rng.Uniform(0.0, 1.0)) / count;
    s.height_m = options.min_height_m + (options.max_height_m - options.min_height_m) * stratum;
    const double h = s.height_m;
    auto segment = [&](double ratio) {
      return ratio * h * std::clamp(1.0 + rng.Normal(0, options.segment_spread), 0.9, 1.1);
    };
    s.upper_arm_m = segment(0.186);
    s.forearm_m = segment(0.146);
    s.hand_m = segment(0.108);
    s.shoulder_width_m = segment(0.215);  // joint centres, ~0.8 of biacromial breadth 0.259 H
    s.handedness =
        (i % options.left_handed_every == 2) ? dataset::Hand::kLeft : dataset::Hand::kRight;
    s.skin_rgb = Jitter(kSkinTones[rng.Int(0, static_cast<int>(kSkinTones.size()) - 1)], 0.02, rng);
    const double hair = rng.Uniform(0.03, 0.35);
    s.hair_rgb = Eigen::Vector3d(hair, 0.8 * hair, 0.6 * hair);
    s.shirt_rgb = Jitter(kClothes[rng.Int(0, static_cast<int>(kClothes.size()) - 1)], 0.04, rng);
    s.trousers_rgb = Jitter(kClothes[rng.Int(0, static_cast<int>(kClothes.size()) - 1)], 0.04, rng);
    s.aim_bias_h_deg = rng.Normal(0, options.aim_bias_sd_deg);
    s.aim_bias_v_deg = rng.Normal(0, options.aim_bias_sd_deg);
    s.forearm_bias_h_deg = rng.Normal(0, options.forearm_bias_sd_deg);
    s.forearm_bias_v_deg = rng.Normal(0, options.forearm_bias_sd_deg);
    s.small_elevation_deg =
        rng.Uniform(options.min_small_elevation_deg, options.max_small_elevation_deg);
    s.palm_offset_m = rng.Uniform(options.min_palm_offset_m, options.max_palm_offset_m);
    s.tremor_amplitude_m = rng.Uniform(0.0004, 0.0012);
    s.tremor_hz = rng.Uniform(8.0, 12.0);
    s.home_xz = Eigen::Vector2d(rng.Uniform(-0.6, 0.6), rng.Uniform(2.5, 3.5));
    s.home_yaw_deg = rng.Uniform(-10.0, 10.0);
    subjects.push_back(s);
  }
  return subjects;
}

Eigen::Matrix3d BodyRotation(double yaw_deg) {
  const double c = std::cos(yaw_deg * kDeg), s = std::sin(yaw_deg * kDeg);
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(-c, 0, -s);  // right
  R.col(1) = Eigen::Vector3d(0, -1, 0);   // up (camera y points down)
  R.col(2) = Eigen::Vector3d(s, 0, -c);   // forward (yaw 0: towards the camera)
  return R;
}

Torso MakeTorso(const Subject& s, const Eigen::Vector3d& root, const Eigen::Matrix3d& R) {
  const double h = s.height_m;
  auto at = [&](double right, double up, double forward) {
    return Eigen::Vector3d(root + R * Eigen::Vector3d(right, up, forward));
  };
  Torso t;
  t.root = root;
  t.R_body = R;
  t.pelvis = at(0, 0.53 * h, 0);
  t.chest = at(0, 0.72 * h, 0);
  t.neck = at(0, 0.855 * h, -0.01);
  t.head_center = at(0, 0.935 * h, 0.0);
  t.left_shoulder = at(-0.5 * s.shoulder_width_m, s.shoulder_height_m(), 0);
  t.right_shoulder = at(0.5 * s.shoulder_width_m, s.shoulder_height_m(), 0);
  return t;
}

ArmPose SolveArm(const Subject& s, const Eigen::Vector3d& shoulder, const ArmTarget& target,
                 bool /*left*/) {
  const double a = s.upper_arm_m, b = s.forearm_m;
  Eigen::Vector3d to_wrist = target.wrist - shoulder;
  double d = to_wrist.norm();
  Eigen::Vector3d n = d > 1e-9 ? Eigen::Vector3d(to_wrist / d) : Eigen::Vector3d(target.hand_dir);
  d = std::clamp(d, std::abs(a - b) + 1e-3, a + b - 1e-4);
  const double x = (a * a - b * b + d * d) / (2 * d);
  const double r = std::sqrt(std::max(0.0, a * a - x * x));
  Eigen::Vector3d perp = target.pole - target.pole.dot(n) * n;
  if (perp.norm() < 1e-6) perp = n.unitOrthogonal();
  perp.normalize();
  ArmPose arm;
  arm.shoulder = shoulder;
  arm.wrist = shoulder + d * n;
  arm.elbow = shoulder + x * n + r * perp;
  const Eigen::Vector3d dir = target.hand_dir.normalized();
  arm.fingertip = arm.wrist + s.hand_m * dir;
  // The centroid of a pointing hand lies behind and below the index finger (the fist).
  Eigen::Vector3d palm = target.pole - target.pole.dot(dir) * dir;
  if (palm.norm() < 1e-6) palm = dir.unitOrthogonal();
  arm.hand = arm.wrist + 0.35 * s.hand_m * dir + s.palm_offset_m * palm.normalized();
  return arm;
}

}  // namespace pointing::sim
