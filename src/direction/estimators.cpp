#include "direction/estimators.h"

#include <array>
#include <cmath>
#include <string>

#include "common/check.h"

namespace pointing::direction {

using dataset::Hand;

bool EstimatorOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(arm_length_m > 0.0 && std::isfinite(arm_length_m))) return fail("arm_length_m must be > 0");
  if (!shoulder_offset_m.allFinite()) return fail("shoulder_offset_m must be finite");
  if (!(min_ray_length_m >= 0.0)) return fail("min_ray_length_m must be >= 0");
  if (!(small_max_upper_arm_deg >= 0.0 && small_max_upper_arm_deg <= 180.0))
    return fail("small_max_upper_arm_deg must be in [0, 180]");
  if (!(small_min_bend_deg >= 0.0 && small_min_bend_deg <= 180.0))
    return fail("small_min_bend_deg must be in [0, 180]");
  if (!(small_min_forearm_elevation_deg >= -90.0 && small_min_forearm_elevation_deg <= 90.0))
    return fail("small_min_forearm_elevation_deg must be in [-90, 90]");
  return true;
}

std::optional<Eigen::Vector3d> ShoulderOf(const BodyParts& parts, Hand side,
                                          const EstimatorOptions& options) {
  if (side == Hand::kNone) return std::nullopt;
  if (const auto& s = parts.Shoulder(side)) return *s;
  if (!options.estimate_shoulder || !parts.head) return std::nullopt;
  // Facing the camera, the person's right side is at camera -x.
  const double lateral =
      side == Hand::kRight ? -options.shoulder_offset_m.x() : options.shoulder_offset_m.x();
  return *parts.head +
         Eigen::Vector3d(lateral, options.shoulder_offset_m.y(), options.shoulder_offset_m.z());
}

Hand ChoosePointingHand(const BodyParts& parts, const EstimatorOptions& options) {
  double best = -1.0;
  Hand chosen = Hand::kNone;
  for (Hand side : {Hand::kRight, Hand::kLeft}) {
    const auto& hand = parts.Hand(side);
    if (!hand) continue;
    std::optional<Eigen::Vector3d> base = ShoulderOf(parts, side, options);
    if (!base && parts.head) base = *parts.head;
    const double extension = base ? (*hand - *base).norm() : 0.0;
    if (extension > best) {
      best = extension;
      chosen = side;
    }
  }
  return chosen;
}

std::optional<Eigen::Vector3d> ProjectOntoHemisphere(const Eigen::Vector3d& shoulder,
                                                     const Eigen::Vector3d& hand, double radius_m) {
  const Eigen::Vector3d d = hand - shoulder;
  const double n = d.norm();
  if (!(n > 1e-9)) return std::nullopt;
  return shoulder + radius_m * d / n;  // eq. 1 meets the sphere at distance radius_m
}

namespace {

Hand SideOf(const DirectionInput& input, const EstimatorOptions& options) {
  return input.pointing_hand != Hand::kNone ? input.pointing_hand
                                            : ChoosePointingHand(input.parts, options);
}

class Base : public DirectionEstimator {
 public:
  Base(std::string_view name, const EstimatorOptions& options) : name_(name), options_(options) {}
  std::string_view name() const override { return name_; }

 protected:
  std::optional<Ray> Line(const std::optional<Eigen::Vector3d>& from,
                          const std::optional<Eigen::Vector3d>& through) const {
    if (!from || !through) return std::nullopt;
    return Ray::Through(*from, *through, options_.min_ray_length_m);
  }
  static const std::optional<Eigen::Vector3d>& BodyHead(const DirectionInput& in) {
    return in.body_head ? in.body_head : in.parts.head;
  }
  // Paper 4.1: the head through the hand moved onto the arm's sphere around the shoulder (eq. 2).
  std::optional<Ray> ProjectionLine(const DirectionInput& in) const {
    const Hand side = SideOf(in, options_);
    const auto shoulder = ShoulderOf(in.parts, side, options_);
    const auto& hand = in.parts.Hand(side);
    if (!shoulder || !hand) return std::nullopt;
    const double radius = in.arm_length_m.value_or(options_.arm_length_m);
    return Line(BodyHead(in), ProjectOntoHemisphere(*shoulder, *hand, radius));
  }
  std::string_view name_;
  EstimatorOptions options_;
};

class HeadHand final : public Base {
 public:
  using Base::Base;
  std::optional<Ray> Estimate(const DirectionInput& in) const override {
    return Line(in.parts.head, in.parts.Hand(SideOf(in, options_)));
  }
};

class ShoulderHand final : public Base {
 public:
  using Base::Base;
  std::optional<Ray> Estimate(const DirectionInput& in) const override {
    const Hand side = SideOf(in, options_);
    return Line(ShoulderOf(in.parts, side, options_), in.parts.Hand(side));
  }
};

class ElbowHand final : public Base {
 public:
  using Base::Base;
  std::optional<Ray> Estimate(const DirectionInput& in) const override {
    const Hand side = SideOf(in, options_);
    return Line(in.parts.Elbow(side), in.parts.Hand(side));
  }
};

class Projection final : public Base {
 public:
  using Base::Base;
  std::optional<Ray> Estimate(const DirectionInput& in) const override {
    return ProjectionLine(in);
  }
};

// elbow_hand for an arm in a small gesture's posture, projection otherwise (EstimatorOptions).
// The forearm is kept off the floor: from elbow height a forearm aimed down meets it at a
// grazing angle that magnifies the elbow's error (docs/direction.md).
class ForearmProjection final : public Base {
 public:
  using Base::Base;
  std::optional<Ray> Estimate(const DirectionInput& in) const override {
    if (auto forearm = SmallGestureForearm(in)) return forearm;
    return ProjectionLine(in);
  }

 private:
  std::optional<Ray> SmallGestureForearm(const DirectionInput& in) const {
    const Hand side = SideOf(in, options_);
    const auto shoulder = ShoulderOf(in.parts, side, options_);
    const auto& elbow = in.parts.Elbow(side);
    const auto& hand = in.parts.Hand(side);
    if (!shoulder || !elbow || !hand) return std::nullopt;
    const Eigen::Vector3d down = in.down_camera.value_or(Eigen::Vector3d::UnitY()).normalized();
    const Eigen::Vector3d upper = *elbow - *shoulder, forearm = *hand - *elbow;
    if (!(upper.norm() > 1e-9 && forearm.norm() > 1e-9)) return std::nullopt;
    const bool small = AngleDeg(upper, down) <= options_.small_max_upper_arm_deg &&
                       AngleDeg(upper, forearm) > options_.small_min_bend_deg &&
                       AngleDeg(forearm, down) - 90.0 >= options_.small_min_forearm_elevation_deg;
    return small ? Line(elbow, hand) : std::nullopt;
  }
};

class Hmm final : public Base {
 public:
  Hmm(std::string_view name, const EstimatorOptions& options, bool posterior)
      : Base(name, options), posterior_(posterior) {}
  std::optional<Ray> Estimate(const DirectionInput& in) const override {
    return Line(BodyHead(in), posterior_ ? in.mapped_hand_posterior : in.mapped_hand);
  }

 private:
  bool posterior_;
};

constexpr std::array<std::string_view, 7> kNames = {
    "head_hand", "shoulder_hand", "elbow_hand",        "projection",
    "hmm",       "hmm_posterior", "forearm_projection"};

}  // namespace

std::span<const std::string_view> EstimatorNames() { return kNames; }

std::unique_ptr<DirectionEstimator> MakeEstimator(std::string_view name,
                                                  const EstimatorOptions& options) {
  std::string why;
  POINTING_CHECK(options.IsValid(&why), "EstimatorOptions: " + why);
  if (name == kNames[0]) return std::make_unique<HeadHand>(kNames[0], options);
  if (name == kNames[1]) return std::make_unique<ShoulderHand>(kNames[1], options);
  if (name == kNames[2]) return std::make_unique<ElbowHand>(kNames[2], options);
  if (name == kNames[3]) return std::make_unique<Projection>(kNames[3], options);
  if (name == kNames[4]) return std::make_unique<Hmm>(kNames[4], options, false);
  if (name == kNames[5]) return std::make_unique<Hmm>(kNames[5], options, true);
  if (name == kNames[6]) return std::make_unique<ForearmProjection>(kNames[6], options);
  std::string known;
  for (auto n : kNames) known += (known.empty() ? "" : ", ") + std::string(n);
  throw std::invalid_argument("unknown direction estimator '" + std::string(name) +
                              "' (known: " + known + ")");
}

}  // namespace pointing::direction
