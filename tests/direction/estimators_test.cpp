#include "direction/estimators.h"

#include <gtest/gtest.h>

#include <random>
#include <string>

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
  ASSERT_EQ(EstimatorNames().size(), 6u);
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
