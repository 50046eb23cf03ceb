#include "track/particle_filter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pointing::track {
namespace {

TEST(ParticleFilter3D, SameSeedSameParticles) {
  ParticleFilterOptions options;
  options.seed = 42;
  ParticleFilter3D a(options), b(options);
  a.Initialize({0, 0, 2}, 0.02, 0.05);
  b.Initialize({0, 0, 2}, 0.02, 0.05);
  for (int i = 0; i < 5; ++i) {
    for (auto* f : {&a, &b}) {
      f->Predict();
      f->Weigh([](const Eigen::Vector3d& p) { return std::exp(-p.squaredNorm()); });
      f->Resample(f->Estimate());
    }
  }
  ASSERT_EQ(a.particles().size(), b.particles().size());
  for (std::size_t i = 0; i < a.particles().size(); ++i)
    EXPECT_EQ(a.particles()[i], b.particles()[i]);
}

TEST(ParticleFilter3D, ConvergesToTheLikelihoodPeak) {
  const Eigen::Vector3d target(0.1, -0.2, 2.5);
  ParticleFilter3D filter;
  filter.Initialize(target + Eigen::Vector3d(0.08, 0.0, -0.06), 0.02, 0.02);
  Eigen::Vector3d estimate;
  for (int i = 0; i < 20; ++i) {
    filter.Predict();
    filter.Weigh([&](const Eigen::Vector3d& p) {
      return std::exp(-(p - target).squaredNorm() / (2 * 0.03 * 0.03));
    });
    estimate = filter.Estimate();
    filter.Resample(estimate);
  }
  EXPECT_LT((estimate - target).norm(), 0.015);
}

TEST(ParticleFilter3D, EstimateIsTheWeightedMean) {
  ParticleFilter3D filter;
  filter.Initialize({0, 0, 2}, 0.05, 0.05);
  filter.Weigh([](const Eigen::Vector3d& p) { return p.x() > 0 ? 1.0 + p.y() : 0.0; });
  // Brute force over the particles.
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double w = 0.0;
  for (const auto& p : filter.particles()) {
    const double wi = p.x() > 0 ? 1.0 + p.y() : 0.0;
    sum += wi * p;
    w += wi;
  }
  EXPECT_LT((filter.Estimate() - sum / w).norm(), 1e-12);
  EXPECT_GT(filter.Estimate().x(), 0.0);
}

TEST(ParticleFilter3D, RemovalZeroesWeightsButNeverAll) {
  ParticleFilter3D filter;
  filter.Initialize({0, 0, 2}, 0.05, 0.05);
  filter.Weigh([](const Eigen::Vector3d&) { return 1.0; });
  const int removed = filter.Remove([](const Eigen::Vector3d& p) { return p.x() < 0; });
  EXPECT_GT(removed, 0);
  int zero = 0;
  for (std::size_t i = 0; i < filter.particles().size(); ++i) {
    if (filter.particles()[i].x() < 0) {
      EXPECT_EQ(filter.weights()[i], 0.0);
      ++zero;
    }
  }
  EXPECT_EQ(zero, removed);
  EXPECT_GT(filter.Estimate().x(), 0.0);
  // Removing the rest too would leave nothing: refused.
  EXPECT_EQ(filter.Remove([](const Eigen::Vector3d&) { return true; }), 0);
  EXPECT_TRUE(filter.summary().removal_refused);
}

TEST(ParticleFilter3D, ResampleKeepsOnlyWeightedParticles) {
  ParticleFilterOptions options;
  options.diffusion_sigma_m = 0.0;
  ParticleFilter3D filter(options);
  filter.Initialize({0, 0, 2}, 0.05, 0.05);
  const Eigen::Vector3d chosen = filter.particles()[17];
  filter.Weigh([&](const Eigen::Vector3d& p) { return p == chosen ? 1.0 : 0.0; });
  filter.Resample(filter.Estimate());
  for (const auto& p : filter.particles()) EXPECT_EQ(p, chosen);
}

TEST(ParticleFilter3D, DriftFollowsConstantVelocity) {
  ParticleFilterOptions options;
  options.velocity_gain = 1.0;
  options.diffusion_sigma_m = 0.0;
  ParticleFilter3D filter(options);
  filter.Initialize({0, 0, 2}, 0.0, 0.0);
  filter.Resample({0.05, 0, 2});  // moved 5 cm in x
  EXPECT_LT((filter.Predicted() - Eigen::Vector3d(0.10, 0, 2)).norm(), 1e-12);
}

TEST(ParticleFilter3D, ConstantVelocityShareMovesThatShareByTheWholeVelocity) {
  ParticleFilterOptions options;
  options.diffusion_sigma_m = 0.0;
  options.velocity_gain = 0.0;
  options.constant_velocity_share = 0.5;
  ParticleFilter3D filter(options);
  filter.Initialize({0, 0, 2}, 0.0, 0.0);
  filter.Resample({0.1, 0, 2});  // moved 10 cm in x
  filter.Predict();
  int moving = 0, stopped = 0;
  for (const auto& p : filter.particles()) {
    moving += (p - Eigen::Vector3d(0.1, 0, 2)).norm() < 1e-12;
    stopped += (p - Eigen::Vector3d(0, 0, 2)).norm() < 1e-12;
  }
  EXPECT_EQ(moving, options.num_particles / 2);
  EXPECT_EQ(stopped, options.num_particles - options.num_particles / 2);
  // Predicted: the last estimate plus the mean drift (half the velocity).
  EXPECT_LT((filter.Predicted() - Eigen::Vector3d(0.15, 0, 2)).norm(), 1e-12);
}

TEST(ParticleFilterOptions, InvalidOptionsThrow) {
  ParticleFilterOptions options;
  options.num_particles = 1;
  EXPECT_THROW(ParticleFilter3D{options}, std::invalid_argument);
  options = {};
  options.velocity_gain = 2.0;
  EXPECT_THROW(ParticleFilter3D{options}, std::invalid_argument);
  options = {};
  options.constant_velocity_share = -0.1;
  EXPECT_THROW(ParticleFilter3D{options}, std::invalid_argument);
}

}  // namespace
}  // namespace pointing::track
