#include "hmm/hemisphere.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

namespace pointing::hmm {
namespace {

TEST(HemisphereGrid, HasThePapersHundredAndOneStatesOnTheFrontHemisphere) {
  const HemisphereGrid g;
  ASSERT_EQ(g.size(), 101);
  std::set<std::pair<double, double>> seen;
  for (const auto& s : g.states()) {
    EXPECT_NEAR(s.direction_arm.norm(), 1.0, 1e-12);
    EXPECT_GE(s.direction_arm.z(), -1e-12);  // in front of the body
    seen.insert({s.azimuth_deg, s.elevation_deg});
  }
  EXPECT_EQ(seen.size(), 101u);
  // No two states coincide (the poles were merged, nothing else).
  for (int i = 0; i < g.size(); ++i)
    for (int j = i + 1; j < g.size(); ++j) EXPECT_GT(g.AngleDeg(i, j), 1.0) << i << " " << j;
  EXPECT_NEAR(g.state(g.lowermost()).direction_arm.y(), -1.0, 1e-12);
  // Mapped onto a shoulder-centred sphere of radius L, every state is at distance L.
  const Eigen::Vector3d shoulder(0.2, -0.1, 3.0);
  const double arm = 0.65;
  for (const auto& s : g.states())
    EXPECT_NEAR((shoulder + arm * s.direction_arm - shoulder).norm(), arm, 1e-12);
}

TEST(HemisphereGrid, NearestFindsEachStateFromAPerturbedDirection) {
  const HemisphereGrid g;
  for (int j = 0; j < g.size(); ++j) {
    const Eigen::Vector3d d = g.state(j).direction_arm + Eigen::Vector3d(0.01, -0.01, 0.01);
    EXPECT_EQ(g.Nearest(d), j);
  }
}

TEST(HemisphereModel, TransitionsAreAGaussianOverNeighboursOnly) {
  HemisphereOptions o;
  o.jump_probability = 0.0;  // the paper's model
  const HemisphereModel m = HemisphereModel::Prior(o);
  const Eigen::MatrixXd& a = m.hmm().transition();
  for (int i = 0; i < a.rows(); ++i) {
    EXPECT_NEAR(a.row(i).sum(), 1.0, 1e-12);
    for (int j = 0; j < a.cols(); ++j) {
      const double angle = m.grid().AngleDeg(i, j);
      if (angle > o.transition_cutoff_deg + 1e-6) {
        EXPECT_EQ(a(i, j), 0.0);
      } else {
        EXPECT_GT(a(i, j), 0.0);
        // a_ij / a_ii = exp(-angle^2 / (2 sigma^2)).
        EXPECT_NEAR(a(i, j) / a(i, i), std::exp(-0.5 * angle * angle / 400.0), 1e-12);
      }
    }
  }
  EXPECT_EQ(m.hmm().initial()(m.grid().lowermost()), 1.0);
  // With a jump probability p every far entry is p / N and rows still sum to 1.
  o.jump_probability = 1e-2;
  const Eigen::MatrixXd aj = HemisphereModel::Transitions(m.grid(), o);
  for (int i = 0; i < aj.rows(); ++i) {
    EXPECT_NEAR(aj.row(i).sum(), 1.0, 1e-12);
    for (int j = 0; j < aj.cols(); ++j)
      if (a(i, j) == 0.0) {
        EXPECT_DOUBLE_EQ(aj(i, j), 1e-2 / 101);
      }
  }
}

TEST(HemisphereOptions, IsValidNamesTheFirstBadField) {
  EXPECT_TRUE(HemisphereOptions{}.IsValid());
  const auto why = [](auto edit) {
    HemisphereOptions o;
    edit(o);
    std::string message;
    EXPECT_FALSE(o.IsValid(&message));
    return message;
  };
  EXPECT_EQ(why([](HemisphereOptions& o) { o.jump_probability = 1.0; }),
            "jump_probability must be in [0, 1)");
  EXPECT_EQ(why([](HemisphereOptions& o) { o.jump_probability = -0.1; }),
            "jump_probability must be in [0, 1)");
  EXPECT_EQ(why([](HemisphereOptions& o) { o.transition_sigma_deg = 0; }),
            "transition_sigma_deg must be > 0");
  EXPECT_EQ(why([](HemisphereOptions& o) { o.components = 0; }), "components must be >= 1");
  EXPECT_EQ(why([](HemisphereOptions& o) { o.prior_sigma = std::nan(""); }),
            "prior_sigma must be > 0");
  EXPECT_EQ(why([](HemisphereOptions& o) { o.direction_radius = 0.4; }),
            "direction_radius must be in [0.5, 100] arm lengths");
  HemisphereOptions o;
  o.covariance_floor = 0;
  std::string field;
  EXPECT_FALSE(o.IsValid(nullptr, &field));
  EXPECT_EQ(field, "covariance_floor");
  // The model refuses what IsValid refuses.
  HemisphereOptions bad;
  bad.covariance_floor = 0;
  EXPECT_THROW(HemisphereModel::Prior(bad), std::invalid_argument);
}

TEST(HemisphereFilter, FollowsAHandThatRisesFromRestToAState) {
  // Training samples: large gestures on the sphere and small ones at 0.55 of it, with noise.
  const HemisphereGrid grid;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 0.04);
  std::vector<HemisphereSample> samples;
  for (int j = 0; j < grid.size(); ++j)
    for (int k = 0; k < 30; ++k) {
      const bool small = k % 2 == 1;
      const Eigen::Vector3d d = grid.state(j).direction_arm * (small ? 0.55 : 0.97);
      samples.push_back({d + Eigen::Vector3d(n(rng), n(rng), n(rng)), j, small});
    }
  HemisphereTrainingSummary s;
  const HemisphereModel m = HemisphereModel::Train(samples, HemisphereOptions{}, &s);
  EXPECT_EQ(s.trained_states, 101);
  HemisphereFilter f(&m);
  // A small gesture towards (azimuth 60, elevation 100): the hand rises over 8 frames and holds.
  int target = -1;
  for (int j = 0; j < grid.size(); ++j)
    if (grid.state(j).azimuth_deg == 60 && grid.state(j).elevation_deg == 100) target = j;
  ASSERT_GE(target, 0);
  const Eigen::Vector3d down = grid.state(grid.lowermost()).direction_arm;
  const Eigen::Vector3d goal = grid.state(target).direction_arm;
  HemisphereFilter::Step step;
  for (int t = 0; t <= 8; ++t) {
    const double w = t / 8.0;
    const Eigen::Vector3d dir = ((1 - w) * down + w * goal).normalized();
    step = f.Update(dir * 0.55);
  }
  for (int t = 0; t < 10; ++t)
    step = f.Update(goal * 0.55 + Eigen::Vector3d(n(rng), n(rng), n(rng)) * 0.5);
  EXPECT_EQ(step.state, target);
  EXPECT_LT(std::acos(std::clamp(step.posterior_direction_arm.dot(goal), -1.0, 1.0)) * 180 /
                std::numbers::pi,
            10.0);
  // A wildly far observation keeps everything finite.
  step = f.Update(Eigen::Vector3d(1e9, -1e9, 1e9));
  EXPECT_TRUE(step.posterior_direction_arm.allFinite());
  EXPECT_GE(step.state, 0);
  EXPECT_THROW(f.Update(Eigen::Vector3d(NAN, 0, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace pointing::hmm
