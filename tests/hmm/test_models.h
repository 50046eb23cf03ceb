// Small models and samplers shared by the hmm tests.
#pragma once

#include <Eigen/Core>
#include <random>
#include <vector>

#include "hmm/hmm.h"

namespace pointing::hmm::testing {

/// A random 2D model with `states` states and `components` full-covariance components.
inline Hmm RandomHmm(int states, int components, std::mt19937_64& rng, double spread = 3.0) {
  std::uniform_real_distribution<double> u(0.05, 1.0);
  std::uniform_real_distribution<double> m(-spread, spread);
  Eigen::VectorXd pi(states);
  for (int i = 0; i < states; ++i) pi(i) = u(rng);
  pi /= pi.sum();
  Eigen::MatrixXd a(states, states);
  for (int i = 0; i < states; ++i) {
    for (int j = 0; j < states; ++j) a(i, j) = u(rng);
    a.row(i) /= a.row(i).sum();
  }
  std::vector<GaussianMixture> e;
  for (int j = 0; j < states; ++j) {
    Eigen::VectorXd w(components);
    std::vector<Eigen::VectorXd> mu;
    std::vector<Eigen::MatrixXd> cov;
    for (int c = 0; c < components; ++c) {
      w(c) = u(rng);
      mu.push_back(Eigen::Vector2d(m(rng), m(rng)));
      Eigen::Matrix2d l;
      l << u(rng), 0, m(rng) * 0.1, u(rng);
      cov.push_back(l * l.transpose() + 0.05 * Eigen::Matrix2d::Identity());
    }
    w /= w.sum();
    e.emplace_back(w, mu, cov, CovarianceType::kFull);
  }
  return Hmm(pi, a, e);
}

/// Draws a state path and observations of length `t_count`.
inline Sequence SampleSequence(const Hmm& model, int t_count, std::mt19937_64& rng,
                               std::vector<int>* path = nullptr) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto draw = [&](const Eigen::VectorXd& p) {
    double r = u(rng);
    for (int i = 0; i + 1 < p.size(); ++i) {
      if (r < p(i)) return i;
      r -= p(i);
    }
    return static_cast<int>(p.size()) - 1;
  };
  Sequence o(model.dim(), t_count);
  int q = draw(model.initial());
  for (int t = 0; t < t_count; ++t) {
    if (t > 0) q = draw(model.transition().row(q).transpose());
    if (path) path->push_back(q);
    o.col(t) = model.emissions()[q].Sample(rng);
  }
  return o;
}

}  // namespace pointing::hmm::testing
