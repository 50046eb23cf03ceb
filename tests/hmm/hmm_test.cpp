#include "hmm/hmm.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <random>

#include "test_models.h"

namespace pointing::hmm {
namespace {

using testing::RandomHmm;
using testing::SampleSequence;

// Brute force: sum over all N^T state paths of pi b a b ... (eq. 7), and the best path.
struct Enumeration {
  double log_likelihood;
  double best_log_path;
  Eigen::MatrixXd marginals;  // states x T
};
Enumeration Enumerate(const Hmm& m, const Sequence& o) {
  const int n = m.states(), t_count = static_cast<int>(o.cols());
  std::vector<int> q(t_count, 0);
  double total = 0.0, best = -INFINITY;
  Eigen::MatrixXd marg = Eigen::MatrixXd::Zero(n, t_count);
  while (true) {
    double lp = std::log(m.initial()(q[0])) + m.emissions()[q[0]].LogDensity(o.col(0));
    for (int t = 1; t < t_count; ++t)
      lp += std::log(m.transition()(q[t - 1], q[t])) + m.emissions()[q[t]].LogDensity(o.col(t));
    total += std::exp(lp);
    best = std::max(best, lp);
    for (int t = 0; t < t_count; ++t) marg(q[t], t) += std::exp(lp);
    int k = 0;
    while (k < t_count && ++q[k] == n) q[k++] = 0;
    if (k == t_count) break;
  }
  return {std::log(total), best, marg / total};
}

TEST(Hmm, ForwardEqualsBruteForceEnumeration) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const Hmm m = RandomHmm(2 + trial % 2, 1 + trial % 2, rng);
    const Sequence o = SampleSequence(m, 4 + trial % 3, rng);
    const Enumeration e = Enumerate(m, o);
    EXPECT_NEAR(m.LogLikelihood(o), e.log_likelihood, 1e-9 * std::abs(e.log_likelihood) + 1e-10);
    // Backward gives the same likelihood: sum_i pi_i b_i(o_1) beta_1(i).
    const Eigen::MatrixXd lb = m.Backward(o);
    Eigen::VectorXd first = m.log_initial() + m.EmissionLogLikelihoods(o).col(0) + lb.col(0);
    EXPECT_NEAR(LogSumExp(first), e.log_likelihood, 1e-9 * std::abs(e.log_likelihood) + 1e-10);
    EXPECT_LT((m.Posteriors(o) - e.marginals).cwiseAbs().maxCoeff(), 1e-9);
  }
}

// The workspace's emission cache is exact: windows that slide, stay, jump or change one column
// score bit-identically to a fresh computation.
TEST(Hmm, WorkspaceLikelihoodIsExactOnSlidingWindows) {
  std::mt19937_64 rng(11);
  const Hmm m = RandomHmm(3, 2, rng);
  const Sequence stream = SampleSequence(m, 60, rng);
  Hmm::Workspace w;
  int checked = 0;
  for (int start = 0; start + 5 <= stream.cols(); ++start) {
    Sequence window = stream.middleCols(start, 5);
    if (start % 7 == 3) window(1, 2) += 0.25;  // one column never seen before
    if (start % 11 == 5) window = stream.middleCols((start * 13) % 50, 5);  // a jump
    for (int repeat = 0; repeat < 1 + start % 2; ++repeat) {  // sometimes the same window twice
      EXPECT_EQ(m.LogLikelihood(window, &w), m.LogLikelihood(window)) << "start " << start;
      ++checked;
    }
  }
  EXPECT_GT(checked, 60);
  // Another model's workspace shape (other states) is not reused.
  const Hmm other = RandomHmm(2, 1, rng);
  const Sequence o = SampleSequence(other, 5, rng);
  EXPECT_EQ(other.LogLikelihood(o, &w), other.LogLikelihood(o));
}

TEST(Hmm, ViterbiIsTheBestPathAndNeverExceedsTheLikelihood) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Hmm m = RandomHmm(3, 2, rng);
    const Sequence o = SampleSequence(m, 5, rng);
    const Enumeration e = Enumerate(m, o);
    const ViterbiResult v = m.Viterbi(o);
    EXPECT_LE(v.log_probability, m.LogLikelihood(o) + 1e-12);
    EXPECT_NEAR(v.log_probability, e.best_log_path, 1e-9 * std::abs(e.best_log_path));
    ASSERT_EQ(v.path.size(), 5u);
  }
}

// Rabiner's scaled forward recursion in linear space, written independently here.
double ScaledForward(const Hmm& m, const Sequence& o) {
  const Eigen::MatrixXd lb = m.EmissionLogLikelihoods(o);
  Eigen::VectorXd alpha;
  double log_l = 0.0;
  for (int t = 0; t < o.cols(); ++t) {
    const double shift = lb.col(t).maxCoeff();
    const Eigen::VectorXd b = (lb.col(t).array() - shift).exp();
    alpha = (t == 0 ? m.initial() : Eigen::VectorXd(m.transition().transpose() * alpha))
                .cwiseProduct(b);
    const double c = alpha.sum();
    alpha /= c;
    log_l += std::log(c) + shift;
  }
  return log_l;
}

TEST(Hmm, TenThousandFramesStayExactWithoutUnderflow) {
  std::mt19937_64 rng(3);
  const Hmm m = RandomHmm(3, 2, rng);
  const Sequence o = SampleSequence(m, 10000, rng);
  const ForwardResult f = m.Forward(o);
  ASSERT_TRUE(std::isfinite(f.log_likelihood));
  EXPECT_LT(f.log_likelihood, -1000.0);  // far below what a double holds without logs
  EXPECT_NEAR(f.log_likelihood, ScaledForward(m, o), 1e-8 * std::abs(f.log_likelihood));
  const Eigen::MatrixXd g = m.Posteriors(o);
  ASSERT_TRUE(g.allFinite());
  EXPECT_LT((g.colwise().sum().array() - 1.0).abs().maxCoeff(), 1e-9);
  EXPECT_LE(m.Viterbi(o).log_probability, f.log_likelihood);
}

TEST(BaumWelch, LogLikelihoodNeverDecreases) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const Hmm truth = RandomHmm(3, 2, rng);
    std::vector<Sequence> data;
    for (int s = 0; s < 20; ++s) data.push_back(SampleSequence(truth, 30, rng));
    ErgodicInitOptions init;
    init.states = 3;
    init.components = 2;
    init.seed = 100 + trial;
    Hmm model = InitializeErgodic(data, init);
    BaumWelchOptions opt;
    opt.max_iterations = 40;
    opt.tolerance = 0.0;
    const BaumWelchSummary s = BaumWelch(data, opt, &model);
    ASSERT_GE(s.log_likelihood.size(), 2u);
    for (size_t i = 1; i < s.log_likelihood.size(); ++i)
      EXPECT_GE(s.log_likelihood[i], s.log_likelihood[i - 1] - 1e-9 * std::abs(s.log_likelihood[i]))
          << "trial " << trial << " iteration " << i;
    EXPECT_EQ(s.iterations + 1, static_cast<int>(s.log_likelihood.size()));
  }
}

TEST(BaumWelch, LeftRightZerosSurviveTraining) {
  std::mt19937_64 rng(9);
  std::vector<Sequence> data;
  std::normal_distribution<double> n(0.0, 0.3);
  for (int s = 0; s < 30; ++s) {
    Sequence o(2, 12);
    for (int t = 0; t < 12; ++t) {
      o(0, t) = t / 4 + n(rng);
      o(1, t) = -(t / 4) + n(rng);
    }
    data.push_back(o);
  }
  LeftRightInitOptions init;
  Hmm model = InitializeLeftRight(data, init);
  const BaumWelchSummary s = BaumWelch(data, BaumWelchOptions{}, &model);
  EXPECT_GT(s.iterations, 0);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (j < i || j > i + 1) {
        EXPECT_EQ(model.transition()(i, j), 0.0) << i << "," << j;
      }
  EXPECT_EQ(model.initial()(1), 0.0);
  EXPECT_EQ(model.initial()(2), 0.0);
  EXPECT_GT(model.transition()(0, 1), 0.0);
  EXPECT_GT(model.transition()(1, 2), 0.0);
}

TEST(BaumWelch, RecoversTheParametersOfASampledModel) {
  // Well-separated 2-state model; 200 sequences of 50 frames. Tolerances: transitions +-0.03,
  // means +-0.05, variances +-10 %, i.e. several standard errors of 10,000 frames.
  Eigen::Matrix2d a;
  a << 0.9, 0.1, 0.2, 0.8;
  std::vector<GaussianMixture> e = {GaussianMixture::Isotropic(Eigen::Vector2d(0, 0), 0.25),
                                    GaussianMixture::Isotropic(Eigen::Vector2d(3, 2), 0.49)};
  const Hmm truth(Eigen::Vector2d(0.5, 0.5), a, e);
  std::mt19937_64 rng(21);
  std::vector<Sequence> data;
  for (int s = 0; s < 200; ++s) data.push_back(SampleSequence(truth, 50, rng));
  ErgodicInitOptions init;
  init.states = 2;
  Hmm model = InitializeErgodic(data, init);
  const BaumWelchSummary s = BaumWelch(data, BaumWelchOptions{}, &model);
  EXPECT_TRUE(s.converged) << s.BriefReport();
  const int first = model.emissions()[0].means()[0].norm() < 1.5 ? 0 : 1;  // match states
  const int second = 1 - first;
  EXPECT_NEAR(model.transition()(first, first), 0.9, 0.03);
  EXPECT_NEAR(model.transition()(second, second), 0.8, 0.03);
  EXPECT_LT((model.emissions()[first].means()[0] - Eigen::Vector2d(0, 0)).norm(), 0.05);
  EXPECT_LT((model.emissions()[second].means()[0] - Eigen::Vector2d(3, 2)).norm(), 0.05);
  EXPECT_NEAR(model.emissions()[first].covariances()[0](0, 0), 0.25, 0.025);
  EXPECT_NEAR(model.emissions()[second].covariances()[0](1, 1), 0.49, 0.049);
}

TEST(Hmm, FarObservationsGiveFiniteResults) {
  std::mt19937_64 rng(1);
  const Hmm m = RandomHmm(3, 2, rng);
  Sequence o(2, 4);
  o << 1e6, -1e8, 0.0, 1e12, 1e6, 5.0, -1e9, 0.0;
  EXPECT_TRUE(std::isfinite(m.LogLikelihood(o)));
  EXPECT_TRUE(m.Posteriors(o).allFinite());
  EXPECT_TRUE(std::isfinite(m.Viterbi(o).log_probability));
  Sequence bad = o;
  bad(0, 1) = std::nan("");
  EXPECT_THROW(m.LogLikelihood(bad), std::invalid_argument);
}

TEST(BaumWelch, DegenerateDataStaysFiniteAndPositiveDefinite) {
  // Every frame identical: the covariance floor must keep every covariance PD.
  std::vector<Sequence> data(5, Sequence::Constant(2, 10, 1.5));
  LeftRightInitOptions init;
  init.covariance_floor = 1e-4;
  Hmm model = InitializeLeftRight(data, init);
  BaumWelchOptions opt;
  opt.covariance_floor = 1e-4;
  const BaumWelchSummary s = BaumWelch(data, opt, &model);
  for (double ll : s.log_likelihood) EXPECT_TRUE(std::isfinite(ll));
  for (const auto& g : model.emissions())
    for (const auto& c : g.covariances())
      EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c).eigenvalues().minCoeff(),
                1e-4 * (1 - 1e-9));
}

TEST(Hmm, RejectsRowsThatDoNotSumToOne) {
  const std::vector<GaussianMixture> e(2, GaussianMixture::Isotropic(Eigen::Vector2d::Zero(), 1.0));
  Eigen::Matrix2d a;
  a << 0.5, 0.4, 0.5, 0.5;
  EXPECT_THROW(Hmm(Eigen::Vector2d(0.5, 0.5), a, e), std::invalid_argument);
  a(0, 1) = 0.5;
  EXPECT_THROW(Hmm(Eigen::Vector2d(0.7, 0.5), a, e), std::invalid_argument);
  EXPECT_NO_THROW(Hmm(Eigen::Vector2d(0.5, 0.5), a, e));
}

}  // namespace
}  // namespace pointing::hmm
