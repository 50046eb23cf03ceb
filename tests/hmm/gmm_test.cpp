#include "hmm/gaussian_mixture.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <numbers>
#include <random>

namespace pointing::hmm {
namespace {

TEST(GaussianMixture, OneComponentMatchesTheClosedForm) {
  Eigen::Matrix2d cov;
  cov << 2.0, 0.6, 0.6, 1.0;
  const GaussianMixture g(Eigen::VectorXd::Ones(1), {Eigen::Vector2d(1, -1)}, {cov},
                          CovarianceType::kFull);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 2.0);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector2d x(n(rng), n(rng));
    const Eigen::Vector2d d = x - Eigen::Vector2d(1, -1);
    const double expected = -0.5 * d.dot(cov.inverse() * d) - std::log(2 * std::numbers::pi) -
                            0.5 * std::log(cov.determinant());
    EXPECT_NEAR(g.LogDensity(x), expected, 1e-12);
  }
}

TEST(GaussianMixture, RejectsNonPositiveDefiniteCovariance) {
  Eigen::Matrix2d cov;
  cov << 1.0, 2.0, 2.0, 1.0;  // eigenvalues 3 and -1
  EXPECT_THROW(GaussianMixture(Eigen::VectorXd::Ones(1), {Eigen::Vector2d::Zero()}, {cov},
                               CovarianceType::kFull),
               std::invalid_argument);
  EXPECT_THROW(
      GaussianMixture(Eigen::Vector2d(0.5, 0.6), {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()},
                      {Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Identity()},
                      CovarianceType::kFull),
      std::invalid_argument);
}

TEST(GaussianMixture, FarPointsStayFinite) {
  const GaussianMixture g = GaussianMixture::Isotropic(Eigen::Vector3d::Zero(), 1e-6);
  EXPECT_TRUE(std::isfinite(g.LogDensity(Eigen::Vector3d(1e150, -1e150, 1e150))));
  EXPECT_GE(g.LogDensity(Eigen::Vector3d(1e150, 0, 0)), kMinLogDensity);
}

TEST(KMeans, SeparatesWellSeparatedClusters) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n(0.0, 0.1);
  Eigen::MatrixXd x(2, 300);
  for (int i = 0; i < 300; ++i) x.col(i) = Eigen::Vector2d(5.0 * (i % 3) + n(rng), n(rng));
  KMeansOptions o;
  o.clusters = 3;
  const KMeansResult r = KMeans(x, o);
  for (int i = 3; i < 300; ++i) EXPECT_EQ(r.assignment[i], r.assignment[i % 3]);
  EXPECT_LT(r.inertia, 300 * 2 * 0.1 * 0.1 * 1.5);
}

TEST(FitGaussianMixture, EmNeverDecreasesAndSurvivesDuplicates) {
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::MatrixXd x(3, 200);
  for (int i = 0; i < 200; ++i) x.col(i) = Eigen::Vector3d(n(rng) + (i % 2) * 3, n(rng), n(rng));
  GmmFitOptions o;
  o.components = 3;
  o.tolerance = 0;
  o.max_iterations = 60;
  GmmFitSummary s;
  FitGaussianMixture(x, o, &s);
  for (size_t i = 1; i < s.log_likelihood.size(); ++i)
    EXPECT_GE(s.log_likelihood[i], s.log_likelihood[i - 1] - 1e-9 * std::abs(s.log_likelihood[i]));
  // Two distinct points, three components: the floor keeps the fit finite and PD.
  Eigen::MatrixXd dup(3, 10);
  for (int i = 0; i < 10; ++i) dup.col(i) = Eigen::Vector3d(i % 2, 0, 0);
  o.covariance_floor = 1e-4;
  const GaussianMixture g = FitGaussianMixture(dup, o, &s);
  EXPECT_TRUE(std::isfinite(s.log_likelihood.back()));
  for (const auto& c : g.covariances())
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c).eigenvalues().minCoeff(),
              1e-4 * (1 - 1e-9));
}

}  // namespace
}  // namespace pointing::hmm
