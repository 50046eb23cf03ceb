// Known answers from independent implementations: scikit-learn 1.2.1 (GaussianMixture) and
// SciPy 1.10.1 (multivariate_normal with the HMM matrix-product formula), Debian bookworm. The
// numbers come from tests/hmm/reference/make_reference.py, output in reference.txt beside it.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "hmm/gaussian_mixture.h"
#include "hmm/hmm.h"

namespace pointing::hmm {
namespace {

TEST(Reference, MixtureDensityMatchesScikitLearn) {
  Eigen::Matrix3d c0, c1;
  c0 << 0.5, 0.1, 0.0, 0.1, 0.3, 0.05, 0.0, 0.05, 0.2;
  c1 << 0.2, -0.05, 0.02, -0.05, 0.4, 0.0, 0.02, 0.0, 0.6;
  const GaussianMixture g(Eigen::Vector2d(0.3, 0.7),
                          {Eigen::Vector3d(0.1, -0.2, 0.5), Eigen::Vector3d(1.0, 0.4, -0.3)},
                          {c0, c1}, CovarianceType::kFull);
  // sklearn GaussianMixture.score_samples (reference.txt, section 1).
  EXPECT_NEAR(g.LogDensity(Eigen::Vector3d(0.0, 0.0, 0.0)), -2.8481080381044248, 1e-12);
  EXPECT_NEAR(g.LogDensity(Eigen::Vector3d(1.0, 0.5, -0.2)), -1.568602730700154, 1e-12);
  EXPECT_NEAR(g.LogDensity(Eigen::Vector3d(3.0, -2.0, 4.0)), -30.460988559549925, 1e-11);
  EXPECT_NEAR(g.LogDensity(Eigen::Vector3d(0.5, 0.1, 0.1)), -2.0515748581605493, 1e-12);
}

TEST(Reference, EmFitMatchesScikitLearn) {
  std::ifstream in(std::string(POINTING_SOURCE_DIR) + "/tests/hmm/reference/gmm_data.csv");
  ASSERT_TRUE(in.good());
  std::vector<Eigen::Vector2d> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    char comma;
    Eigen::Vector2d v;
    ss >> v(0) >> comma >> v(1);
    rows.push_back(v);
  }
  ASSERT_EQ(rows.size(), 250u);
  Eigen::MatrixXd x(2, 250);
  for (int i = 0; i < 250; ++i) x.col(i) = rows[i];
  const GaussianMixture init(
      Eigen::Vector2d(0.5, 0.5), {Eigen::Vector2d(-0.5, 0.5), Eigen::Vector2d(2.0, 0.0)},
      {Eigen::Matrix2d::Identity(), Eigen::Matrix2d::Identity()}, CovarianceType::kFull);
  GmmFitOptions o;
  o.components = 2;
  o.max_iterations = 1000;
  o.tolerance = 1e-15;
  o.covariance_floor = 1e-12;
  GmmFitSummary s;
  const GaussianMixture g = FitGaussianMixture(x, o, &s, &init);
  // sklearn GaussianMixture.fit (reference.txt, section 2); both converge to the same optimum.
  constexpr double kTol = 1e-6;
  EXPECT_NEAR(g.weights()(0), 0.63993210319392968, kTol);
  EXPECT_NEAR(g.means()[0](0), 0.14428924013722233, kTol);
  EXPECT_NEAR(g.means()[0](1), 0.11398669465519036, kTol);
  EXPECT_NEAR(g.covariances()[0](0, 0), 1.2216211754941082, kTol);
  EXPECT_NEAR(g.covariances()[0](0, 1), 0.41986368415899861, kTol);
  EXPECT_NEAR(g.covariances()[0](1, 1), 0.55845290878730425, kTol);
  EXPECT_NEAR(g.means()[1](0), 3.0287216567243682, kTol);
  EXPECT_NEAR(g.means()[1](1), 0.90690199737624522, kTol);
  EXPECT_NEAR(g.covariances()[1](0, 0), 0.28354493059295233, kTol);
  EXPECT_NEAR(g.covariances()[1](0, 1), -0.088670781342791299, kTol);
  EXPECT_NEAR(g.covariances()[1](1, 1), 0.90073046733804285, kTol);
  EXPECT_NEAR(s.log_likelihood.back() / 250.0, -2.9267855487547809, 1e-9);
}

TEST(Reference, HmmLikelihoodMatchesScipyMatrixProduct) {
  Eigen::Matrix3d a;
  a << 0.7, 0.2, 0.1, 0.1, 0.8, 0.1, 0.25, 0.25, 0.5;
  Eigen::Matrix2d c0, c1, c2;
  c0 << 1.0, 0.2, 0.2, 0.5;
  c1 << 0.3, 0.0, 0.0, 0.3;
  c2 << 0.8, -0.3, -0.3, 0.6;
  const Hmm m(Eigen::Vector3d(0.6, 0.3, 0.1), a,
              {GaussianMixture(Eigen::VectorXd::Ones(1), {Eigen::Vector2d(0, 0)}, {c0},
                               CovarianceType::kFull),
               GaussianMixture(Eigen::VectorXd::Ones(1), {Eigen::Vector2d(2, 1)}, {c1},
                               CovarianceType::kFull),
               GaussianMixture(Eigen::VectorXd::Ones(1), {Eigen::Vector2d(-1, 3)}, {c2},
                               CovarianceType::kFull)});
  Sequence o(2, 20);
  for (int t = 0; t < 20; ++t)
    o.col(t) = Eigen::Vector2d(0.1 * t - 0.5, std::sin(0.7 * t) * 1.5 + 0.8);
  // reference.txt, section 3.
  EXPECT_NEAR(m.LogLikelihood(o), -61.313718937513819, 1e-10);
}

}  // namespace
}  // namespace pointing::hmm
