#include "direction/estimators.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>
#include <utility>

namespace pointing::direction {
namespace {

using dataset::Hand;

DirectionInput RandomInput(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  DirectionInput in;
  const Eigen::Vector3d head(u(rng), -0.4 + u(rng) * 0.2, 2.5 + u(rng));
  in.parts.head = head;
  in.parts.right_shoulder = head + Eigen::Vector3d(-0.17, 0.22, 0.08);
  in.parts.left_shoulder = head + Eigen::Vector3d(0.17, 0.22, 0.08);
  in.parts.right_elbow = *in.parts.right_shoulder + Eigen::Vector3d(u(rng), 0.25, u(rng));
  in.parts.right_hand = *in.parts.right_elbow + Eigen::Vector3d(u(rng), u(rng), -0.3);
  in.parts.left_hand = *in.parts.left_shoulder + Eigen::Vector3d(0.05, 0.5, 0.0);
  in.mapped_hand = *in.parts.right_shoulder + Eigen::Vector3d(u(rng), u(rng), -0.6);
  in.mapped_hand_posterior = *in.mapped_hand + Eigen::Vector3d(0.01, 0.02, 0.0);
  in.pointing_hand = Hand::kRight;
  return in;
}

TEST(MakeEstimator, EveryNameIsKnownAndNamed) {
  ASSERT_EQ(EstimatorNames().size(), 7u);
  for (std::string_view name : EstimatorNames()) {
    auto e = MakeEstimator(name);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->name(), name);
  }
}

TEST(MakeEstimator, UnknownNameListsKnownOnes) {
  try {
    MakeEstimator("finger");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("finger"), std::string::npos);
    EXPECT_NE(what.find("hmm_posterior"), std::string::npos);
  }
}

TEST(MakeEstimator, InvalidOptionsThrow) {
  EstimatorOptions o;
  o.arm_length_m = -1;
  EXPECT_THROW(MakeEstimator("projection", o), std::invalid_argument);
}

TEST(DirectionEstimator, EveryEstimatorReturnsUnitDirection) {
  std::mt19937 rng(11);
  for (std::string_view name : EstimatorNames()) {
    const auto e = MakeEstimator(name);
    for (int trial = 0; trial < 300; ++trial) {
      const auto ray = e->Estimate(RandomInput(rng));
      ASSERT_TRUE(ray) << name;
      EXPECT_NEAR(ray->direction.norm(), 1.0, 1e-12) << name;
      EXPECT_GT(ray->reach_m, 0.0);
    }
  }
}

TEST(DirectionEstimator, LinesRunThroughTheirParts) {
  std::mt19937 rng(5);
  const DirectionInput in = RandomInput(rng);
  auto through = [](const Ray& r, const Eigen::Vector3d& p) {
    return (r.At(r.reach_m) - p).norm();
  };
  const auto hh = MakeEstimator("head_hand")->Estimate(in);
  EXPECT_LT((hh->origin - *in.parts.head).norm(), 1e-12);
  EXPECT_LT(through(*hh, *in.parts.right_hand), 1e-12);
  const auto sh = MakeEstimator("shoulder_hand")->Estimate(in);
  EXPECT_LT((sh->origin - *in.parts.right_shoulder).norm(), 1e-12);
  EXPECT_LT(through(*sh, *in.parts.right_hand), 1e-12);
  const auto eh = MakeEstimator("elbow_hand")->Estimate(in);
  EXPECT_LT((eh->origin - *in.parts.right_elbow).norm(), 1e-12);
  EXPECT_LT(through(*eh, *in.parts.right_hand), 1e-12);
  const auto hmm = MakeEstimator("hmm")->Estimate(in);
  EXPECT_LT(through(*hmm, *in.mapped_hand), 1e-12);
  const auto post = MakeEstimator("hmm_posterior")->Estimate(in);
  EXPECT_LT(through(*post, *in.mapped_hand_posterior), 1e-12);
}

// The stage-1 estimators start where their shoulders and mapped hands were placed from (the body
// estimate's filtered head); the baselines keep the tracked head.
TEST(DirectionEstimator, BodyHeadIsTheOriginOfTheStageOneEstimatorsOnly) {
  std::mt19937 rng(7);
  DirectionInput in = RandomInput(rng);
  in.body_head = *in.parts.head + Eigen::Vector3d(0.01, -0.02, 0.12);
  for (const char* name : {"projection", "hmm", "hmm_posterior"}) {
    const auto ray = MakeEstimator(name)->Estimate(in);
    ASSERT_TRUE(ray) << name;
    EXPECT_LT((ray->origin - *in.body_head).norm(), 1e-12) << name;
  }
  for (const char* name : {"head_hand", "shoulder_hand", "elbow_hand"}) {
    const auto ray = MakeEstimator(name)->Estimate(in);
    ASSERT_TRUE(ray) << name;
    EXPECT_GT((ray->origin - *in.body_head).norm(), 0.1) << name;
  }
  in.parts.head.reset();  // the filtered head alone is enough for the stage-1 estimators
  EXPECT_TRUE(MakeEstimator("hmm")->Estimate(in));
  EXPECT_FALSE(MakeEstimator("head_hand")->Estimate(in));
}

TEST(DirectionEstimator, MissingPartsGiveNullopt) {
  std::mt19937 rng(2);
  DirectionInput in = RandomInput(rng);
  in.parts.right_elbow.reset();
  in.mapped_hand.reset();
  in.mapped_hand_posterior.reset();
  EXPECT_FALSE(MakeEstimator("elbow_hand")->Estimate(in));
  EXPECT_FALSE(MakeEstimator("hmm")->Estimate(in));
  EXPECT_FALSE(MakeEstimator("hmm_posterior")->Estimate(in));
  in.parts.head.reset();
  EXPECT_FALSE(MakeEstimator("head_hand")->Estimate(in));
  EXPECT_FALSE(MakeEstimator("projection")->Estimate(in));
  EXPECT_TRUE(MakeEstimator("shoulder_hand")->Estimate(in));  // observed shoulder, no head needed
  DirectionInput none;
  for (std::string_view name : EstimatorNames()) EXPECT_FALSE(MakeEstimator(name)->Estimate(none));
}

TEST(DirectionEstimator, ShoulderEstimationCanBeSwitchedOff) {
  std::mt19937 rng(4);
  DirectionInput in = RandomInput(rng);
  in.parts.right_shoulder.reset();
  EXPECT_TRUE(MakeEstimator("shoulder_hand")->Estimate(in));
  EstimatorOptions o;
  o.estimate_shoulder = false;
  EXPECT_FALSE(MakeEstimator("shoulder_hand", o)->Estimate(in));
  EXPECT_FALSE(MakeEstimator("projection", o)->Estimate(in));
}

// A right arm of a person facing a level camera (x right, y down, z away): the upper arm
// `upper_deg` from hanging towards the camera, the forearm `forearm_deg` above the horizontal.
DirectionInput ArmInput(double upper_deg, double forearm_deg) {
  const double kDeg = M_PI / 180.0;
  const Eigen::Vector3d down(0, 1, 0), towards_camera(0, 0, -1);
  DirectionInput in;
  in.parts.head = Eigen::Vector3d(0.0, -0.3, 2.5);
  in.parts.right_shoulder = *in.parts.head + Eigen::Vector3d(-0.17, 0.2, 0.08);
  in.parts.right_elbow =
      *in.parts.right_shoulder +
      0.3 * (std::cos(upper_deg * kDeg) * down + std::sin(upper_deg * kDeg) * towards_camera);
  in.parts.right_hand =
      *in.parts.right_elbow +
      0.28 * (std::cos(forearm_deg * kDeg) * towards_camera - std::sin(forearm_deg * kDeg) * down);
  in.pointing_hand = Hand::kRight;
  return in;
}

bool SameRay(const std::optional<Ray>& a, const std::optional<Ray>& b) {
  return a && b && (a->origin - b->origin).norm() < 1e-12 &&
         (a->direction - b->direction).norm() < 1e-12;
}

TEST(ForearmProjection, TakesTheForearmOfABentLowArmAimedAboveTheHorizontal) {
  // Upper arm 40 deg from hanging, forearm 10 deg up: bent by 60 deg (sin(40 - 10) = cos 60).
  const DirectionInput in = ArmInput(40, 10);
  const auto ray = MakeEstimator("forearm_projection")->Estimate(in);
  EXPECT_TRUE(SameRay(ray, MakeEstimator("elbow_hand")->Estimate(in)));
  EXPECT_LT((ray->origin - *in.parts.right_elbow).norm(), 1e-12);
}

TEST(ForearmProjection, OtherArmsGetTheProjection) {
  const auto fp = MakeEstimator("forearm_projection");
  const auto projection = MakeEstimator("projection");
  // Straight (bend 0), the upper arm raised 80 deg (bend 40), the forearm 20 deg below the
  // horizontal (bend 30): none is a small gesture's forearm.
  for (const auto& [upper, forearm] : {std::pair{40.0, -50.0}, {80.0, 40.0}, {40.0, -20.0}}) {
    const DirectionInput in = ArmInput(upper, forearm);
    EXPECT_TRUE(SameRay(fp->Estimate(in), projection->Estimate(in))) << upper << " " << forearm;
    EXPECT_FALSE(SameRay(fp->Estimate(in), MakeEstimator("elbow_hand")->Estimate(in)));
  }
  DirectionInput no_elbow = ArmInput(40, 10);
  no_elbow.parts.right_elbow.reset();
  EXPECT_TRUE(SameRay(fp->Estimate(no_elbow), projection->Estimate(no_elbow)));
  // The thresholds are options: a forearm down to 30 deg below the horizontal, an upper arm up
  // to 85 deg.
  EstimatorOptions o;
  o.small_min_forearm_elevation_deg = -30;
  o.small_max_upper_arm_deg = 85;
  for (const auto& [upper, forearm] : {std::pair{80.0, 40.0}, {40.0, -20.0}}) {
    const DirectionInput in = ArmInput(upper, forearm);
    EXPECT_TRUE(SameRay(MakeEstimator("forearm_projection", o)->Estimate(in),
                        MakeEstimator("elbow_hand")->Estimate(in)));
  }
  o = {};
  o.small_min_bend_deg = 70;  // the 60 deg bend of the small gesture no longer counts
  const DirectionInput small = ArmInput(40, 10);
  EXPECT_TRUE(SameRay(MakeEstimator("forearm_projection", o)->Estimate(small),
                      projection->Estimate(small)));
}

// The horizontal is the scene's: a camera pitched down by 30 deg sees the forearm 10 deg above
// the horizontal 20 deg below its own x-z plane.
TEST(ForearmProjection, TheHorizontalComesFromTheGivenGravity) {
  const Eigen::Matrix3d R_camera_level =
      Eigen::AngleAxisd(30.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).toRotationMatrix();
  DirectionInput in = ArmInput(40, 10);
  for (auto* part :
       {&in.parts.head, &in.parts.right_shoulder, &in.parts.right_elbow, &in.parts.right_hand})
    **part = R_camera_level * **part;
  ASSERT_GT((*in.parts.right_hand - *in.parts.right_elbow).y(), 0.0);  // "down" in the image
  const auto fp = MakeEstimator("forearm_projection");
  EXPECT_TRUE(SameRay(fp->Estimate(in), MakeEstimator("projection")->Estimate(in)));
  in.down_camera = R_camera_level * Eigen::Vector3d::UnitY();
  EXPECT_TRUE(SameRay(fp->Estimate(in), MakeEstimator("elbow_hand")->Estimate(in)));
}

TEST(ForearmProjection, InvalidThresholdsThrow) {
  for (auto set : {+[](EstimatorOptions& o) { o.small_max_upper_arm_deg = -1; },
                   +[](EstimatorOptions& o) { o.small_min_bend_deg = 200; },
                   +[](EstimatorOptions& o) { o.small_min_forearm_elevation_deg = 95; }}) {
    EstimatorOptions o;
    set(o);
    EXPECT_THROW(MakeEstimator("forearm_projection", o), std::invalid_argument);
  }
}

TEST(ShoulderOf, EstimatedRightShoulderIsAtCameraMinusX) {
  BodyParts parts;
  parts.head = Eigen::Vector3d(0.5, -0.3, 2.0);
  const auto right = ShoulderOf(parts, Hand::kRight);
  const auto left = ShoulderOf(parts, Hand::kLeft);
  ASSERT_TRUE(right && left);
  EXPECT_LT(right->x(), parts.head->x());
  EXPECT_GT(left->x(), parts.head->x());
  EXPECT_GT(right->y(), parts.head->y());  // below the face (y down)
  EXPECT_FALSE(ShoulderOf(parts, Hand::kNone));
}

// Eq. 1: the projected hand is on the shoulder->hand line at arm length from the shoulder.
TEST(ProjectOntoHemisphere, PointIsOnSphereAndLine) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Vector3d s(u(rng), u(rng), 2 + u(rng)),
        h = s + Eigen::Vector3d(u(rng), u(rng), u(rng));
    const auto p = ProjectOntoHemisphere(s, h, 0.62);
    if ((h - s).norm() < 1e-6) continue;
    ASSERT_TRUE(p);
    EXPECT_NEAR((*p - s).norm(), 0.62, 1e-12);
    EXPECT_LT((*p - s).normalized().cross((h - s).normalized()).norm(), 1e-9);
    EXPECT_GT((*p - s).dot(h - s), 0.0);
  }
  EXPECT_FALSE(ProjectOntoHemisphere(Eigen::Vector3d::Ones(), Eigen::Vector3d::Ones(), 0.6));
}

TEST(Projection, ExtendedArmEqualsHeadHand) {
  std::mt19937 rng(13);
  DirectionInput in = RandomInput(rng);
  const Eigen::Vector3d s = *in.parts.right_shoulder;
  in.parts.right_hand = s + 0.62 * Eigen::Vector3d(-0.3, 0.1, -1).normalized();
  const auto proj = MakeEstimator("projection")->Estimate(in);
  const auto hh = MakeEstimator("head_hand")->Estimate(in);
  EXPECT_LT((proj->direction - hh->direction).norm(), 1e-9);
  // A bent arm (hand halfway) is pushed out to the sphere: a different ray than head_hand.
  in.parts.right_hand = s + 0.3 * Eigen::Vector3d(-0.3, 0.1, -1).normalized();
  in.arm_length_m = 0.62;
  const auto proj2 = MakeEstimator("projection")->Estimate(in);
  EXPECT_LT((proj2->direction - proj->direction).norm(), 1e-9);
  EXPECT_GT((MakeEstimator("head_hand")->Estimate(in)->direction - proj2->direction).norm(), 1e-3);
}

TEST(ChoosePointingHand, MostExtendedHandWins) {
  BodyParts parts;
  parts.head = Eigen::Vector3d(0, -0.4, 2.5);
  EXPECT_EQ(ChoosePointingHand(parts), Hand::kNone);
  parts.left_hand = Eigen::Vector3d(0.2, 0.2, 2.55);    // hanging
  parts.right_hand = Eigen::Vector3d(-0.5, -0.2, 2.0);  // raised and forward
  EXPECT_EQ(ChoosePointingHand(parts), Hand::kRight);
  parts.left_hand = Eigen::Vector3d(0.8, -0.3, 2.2);
  EXPECT_EQ(ChoosePointingHand(parts), Hand::kLeft);
  parts.right_hand.reset();
  parts.left_hand = Eigen::Vector3d(0.2, 0.2, 2.55);
  EXPECT_EQ(ChoosePointingHand(parts), Hand::kLeft);
}

}  // namespace
}  // namespace pointing::direction
