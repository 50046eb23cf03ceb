#include "hmm/gaussian_mixture.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "common/check.h"

namespace pointing::hmm {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

Eigen::MatrixXd FloorCovariance(const Eigen::MatrixXd& covariance, CovarianceType type,
                                double floor) {
  const int d = static_cast<int>(covariance.rows());
  if (type == CovarianceType::kDiagonal) {
    Eigen::MatrixXd out = Eigen::MatrixXd::Zero(d, d);
    for (int i = 0; i < d; ++i) {
      const double v = covariance(i, i);
      out(i, i) = std::isfinite(v) ? std::max(v, floor) : floor;
    }
    return out;
  }
  Eigen::MatrixXd sym = 0.5 * (covariance + covariance.transpose());
  if (!sym.allFinite()) return Eigen::MatrixXd::Identity(d, d) * floor;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(sym);
  Eigen::VectorXd values = eig.eigenvalues().cwiseMax(floor);
  Eigen::MatrixXd out = eig.eigenvectors() * values.asDiagonal() * eig.eigenvectors().transpose();
  return 0.5 * (out + out.transpose());
}

}  // namespace

double LogSumExp(const Eigen::Ref<const Eigen::VectorXd>& v) {
  if (v.size() == 0) return kNegInf;
  const double m = v.maxCoeff();
  if (!std::isfinite(m)) return m;  // all -inf (or +inf)
  return m + std::log((v.array() - m).exp().sum());
}

GaussianMixture::GaussianMixture(Eigen::VectorXd weights, std::vector<Eigen::VectorXd> means,
                                 std::vector<Eigen::MatrixXd> covariances, CovarianceType type)
    : type_(type),
      weights_(std::move(weights)),
      means_(std::move(means)),
      covariances_(std::move(covariances)) {
  const int k = static_cast<int>(weights_.size());
  POINTING_CHECK(k >= 1, "a mixture needs at least one component");
  POINTING_CHECK(static_cast<int>(means_.size()) == k && static_cast<int>(covariances_.size()) == k,
                 "weights, means and covariances must have one entry per component");
  dim_ = static_cast<int>(means_[0].size());
  POINTING_CHECK(dim_ >= 1 && dim_ <= kMaxDim, "feature dimension must be in 1..kMaxDim");
  POINTING_CHECK(weights_.allFinite() && (weights_.array() >= 0).all(),
                 "mixture weights must be finite and >= 0");
  POINTING_CHECK(std::abs(weights_.sum() - 1.0) <= 1e-6, "mixture weights must sum to 1");
  weights_ /= weights_.sum();
  precision_factor_.resize(k);
  covariance_factor_.resize(k);
  log_norm_.resize(k);
  for (int c = 0; c < k; ++c) {
    POINTING_CHECK(means_[c].size() == dim_ && means_[c].allFinite(),
                   "every mean must be finite with the mixture's dimension");
    const Eigen::MatrixXd& s = covariances_[c];
    POINTING_CHECK(s.rows() == dim_ && s.cols() == dim_ && s.allFinite(),
                   "every covariance must be a finite dim x dim matrix");
    POINTING_CHECK(
        (s - s.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + s.cwiseAbs().maxCoeff()),
        "covariance must be symmetric");
    if (type_ == CovarianceType::kDiagonal) {
      Eigen::MatrixXd off = s;
      off.diagonal().setZero();
      POINTING_CHECK(off.cwiseAbs().maxCoeff() == 0.0,
                     "a diagonal covariance must have zero off-diagonal entries");
    }
    Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (s + s.transpose()));
    POINTING_CHECK(
        llt.info() == Eigen::Success && llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 0,
        "covariance must be positive definite");
    const Eigen::MatrixXd l = llt.matrixL();
    covariance_factor_[c] = l;
    // Sigma^-1 = L^-T L^-1, so U = L^-1 (lower) gives |U (x - mu)|^2; store it as is.
    precision_factor_[c] =
        l.triangularView<Eigen::Lower>().solve(Eigen::MatrixXd::Identity(dim_, dim_));
    const double log_det = 2.0 * l.diagonal().array().log().sum();
    log_norm_(c) = (weights_(c) > 0 ? std::log(weights_(c)) : kNegInf) -
                   0.5 * (dim_ * std::log(2.0 * std::numbers::pi) + log_det);
  }
}

GaussianMixture GaussianMixture::Isotropic(const Eigen::VectorXd& mean, double variance,
                                           CovarianceType type) {
  const int d = static_cast<int>(mean.size());
  return GaussianMixture(Eigen::VectorXd::Ones(1), {mean},
                         {Eigen::MatrixXd::Identity(d, d) * variance}, type);
}

double GaussianMixture::ComponentLog(int k, const double* x) const {
  if (!std::isfinite(log_norm_(k))) return kNegInf;
  double diff[kMaxDim];
  const double* mu = means_[k].data();
  for (int i = 0; i < dim_; ++i) diff[i] = x[i] - mu[i];
  // U is lower triangular: (U diff)_r = sum_{c <= r} U(r, c) diff_c.
  const Eigen::MatrixXd& u = precision_factor_[k];
  double m = 0.0;
  for (int r = 0; r < dim_; ++r) {
    double s = 0.0;
    for (int c = 0; c <= r; ++c) s += u(r, c) * diff[c];
    m += s * s;
  }
  const double value = log_norm_(k) - 0.5 * m;
  return std::isnan(value) ? kMinLogDensity : std::max(value, kMinLogDensity);
}

double GaussianMixture::LogDensity(const double* x) const {
  const int k = components();
  if (k == 1) return std::max(ComponentLog(0, x), kMinLogDensity);
  double logs[16];
  double best = kNegInf;
  Eigen::VectorXd heap;
  double* values = logs;
  if (k > 16) {
    heap.resize(k);
    values = heap.data();
  }
  for (int c = 0; c < k; ++c) {
    values[c] = ComponentLog(c, x);
    best = std::max(best, values[c]);
  }
  if (!std::isfinite(best)) return kMinLogDensity;
  double sum = 0.0;
  for (int c = 0; c < k; ++c) sum += std::exp(values[c] - best);
  return std::max(best + std::log(sum), kMinLogDensity);
}

double GaussianMixture::ComponentLogDensities(const double* x,
                                              Eigen::VectorXd* component_log) const {
  const int k = components();
  component_log->resize(k);
  for (int c = 0; c < k; ++c) (*component_log)(c) = ComponentLog(c, x);
  return std::max(LogSumExp(*component_log), kMinLogDensity);
}

MixtureStatistics::MixtureStatistics(int components, int dim)
    : count(Eigen::VectorXd::Zero(components)),
      sum(components, Eigen::VectorXd::Zero(dim)),
      sum_outer(components, Eigen::MatrixXd::Zero(dim, dim)) {}

void MixtureStatistics::Add(int component, double weight, const double* x) {
  if (!(weight > 0.0)) return;
  const int d = static_cast<int>(sum[component].size());
  Eigen::Map<const Eigen::VectorXd> v(x, d);
  count(component) += weight;
  sum[component] += weight * v;
  sum_outer[component].selfadjointView<Eigen::Lower>().rankUpdate(v, weight);
}

void MixtureStatistics::Merge(const MixtureStatistics& other) {
  count += other.count;
  for (size_t c = 0; c < sum.size(); ++c) {
    sum[c] += other.sum[c];
    sum_outer[c] += other.sum_outer[c];
  }
}

GaussianMixture MaximiseMixture(const MixtureStatistics& stats, const GaussianMixture& previous,
                                double covariance_floor) {
  const int k = previous.components();
  const int d = previous.dim();
  const double total = stats.count.sum();
  Eigen::VectorXd weights = previous.weights();
  std::vector<Eigen::VectorXd> means = previous.means();
  std::vector<Eigen::MatrixXd> covs = previous.covariances();
  if (total > 0.0) {
    weights = stats.count / total;
    for (int c = 0; c < k; ++c) {
      const double n = stats.count(c);
      if (n <= 1e-12 * total || n <= 1e-300) continue;  // keep the old shape of an empty component
      const Eigen::VectorXd mean = stats.sum[c] / n;
      Eigen::MatrixXd outer = stats.sum_outer[c].selfadjointView<Eigen::Lower>();
      Eigen::MatrixXd cov = outer / n - mean * mean.transpose();
      means[c] = mean;
      covs[c] = FloorCovariance(cov, previous.covariance_type(), covariance_floor);
    }
  } else {
    for (int c = 0; c < k; ++c)
      covs[c] = FloorCovariance(covs[c], previous.covariance_type(), covariance_floor);
  }
  (void)d;
  return GaussianMixture(weights, means, covs, previous.covariance_type());
}

KMeansResult KMeans(const Eigen::MatrixXd& samples, const KMeansOptions& options) {
  const int n = static_cast<int>(samples.cols());
  const int d = static_cast<int>(samples.rows());
  POINTING_CHECK(n >= 1, "k-means needs at least one sample");
  POINTING_CHECK(options.clusters >= 1, "k-means needs at least one cluster");
  POINTING_CHECK(samples.allFinite(), "k-means samples must be finite");
  const int k = options.clusters;
  std::mt19937_64 rng(options.seed);
  KMeansResult result;
  result.centers.resize(d, k);
  // k-means++ seeding (Arthur and Vassilvitskii 2007).
  std::uniform_int_distribution<int> pick(0, n - 1);
  result.centers.col(0) = samples.col(pick(rng));
  Eigen::VectorXd best_d2 = (samples.colwise() - result.centers.col(0)).colwise().squaredNorm();
  for (int c = 1; c < k; ++c) {
    const double total = best_d2.sum();
    int chosen = pick(rng);
    if (total > 0.0) {
      std::uniform_real_distribution<double> u(0.0, total);
      double r = u(rng);
      for (chosen = 0; chosen + 1 < n; ++chosen) {
        r -= best_d2(chosen);
        if (r <= 0.0) break;
      }
    }
    result.centers.col(c) = samples.col(chosen);
    best_d2 = best_d2.cwiseMin(
        (samples.colwise() - result.centers.col(c)).colwise().squaredNorm().transpose());
  }
  result.assignment.assign(n, 0);
  for (int it = 0; it < options.max_iterations; ++it) {
    result.iterations = it + 1;
    bool changed = false;
    result.inertia = 0.0;
    for (int i = 0; i < n; ++i) {
      int best = 0;
      double best_value = std::numeric_limits<double>::infinity();
      for (int c = 0; c < k; ++c) {
        const double v = (samples.col(i) - result.centers.col(c)).squaredNorm();
        if (v < best_value) {
          best_value = v;
          best = c;
        }
      }
      changed |= (best != result.assignment[i]) || it == 0;
      result.assignment[i] = best;
      result.inertia += best_value;
    }
    if (!changed) break;
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(d, k);
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(k);
    for (int i = 0; i < n; ++i) {
      sums.col(result.assignment[i]) += samples.col(i);
      counts(result.assignment[i]) += 1.0;
    }
    for (int c = 0; c < k; ++c)
      if (counts(c) > 0) result.centers.col(c) = sums.col(c) / counts(c);
  }
  return result;
}

GaussianMixture MixtureFromClusters(const Eigen::MatrixXd& samples,
                                    const std::vector<int>& assignment, int clusters,
                                    CovarianceType type, double covariance_floor) {
  const int n = static_cast<int>(samples.cols());
  const int d = static_cast<int>(samples.rows());
  POINTING_CHECK(n >= 1 && static_cast<int>(assignment.size()) == n,
                 "one cluster index per sample is needed");
  MixtureStatistics stats(clusters, d);
  MixtureStatistics pooled(1, d);
  for (int i = 0; i < n; ++i) {
    stats.Add(assignment[i], 1.0, samples.col(i).data());
    pooled.Add(0, 1.0, samples.col(i).data());
  }
  const Eigen::VectorXd pooled_mean = pooled.sum[0] / n;
  Eigen::MatrixXd pooled_outer = pooled.sum_outer[0].selfadjointView<Eigen::Lower>();
  const Eigen::MatrixXd pooled_cov = FloorCovariance(
      pooled_outer / n - pooled_mean * pooled_mean.transpose(), type, covariance_floor);
  std::vector<Eigen::VectorXd> means(clusters, pooled_mean);
  std::vector<Eigen::MatrixXd> covs(clusters, pooled_cov);
  Eigen::VectorXd weights(clusters);
  for (int c = 0; c < clusters; ++c) {
    const double m = stats.count(c);
    weights(c) = std::max(m, 1e-3);  // an empty cluster keeps a little weight so EM can use it
    if (m >= 1.0) {
      means[c] = stats.sum[c] / m;
      Eigen::MatrixXd outer = stats.sum_outer[c].selfadjointView<Eigen::Lower>();
      covs[c] = m >= 2.0 ? FloorCovariance(outer / m - means[c] * means[c].transpose(), type,
                                           covariance_floor)
                         : pooled_cov;
    }
  }
  weights /= weights.sum();
  return GaussianMixture(weights, means, covs, type);
}

GaussianMixture FitGaussianMixture(const Eigen::MatrixXd& samples, const GmmFitOptions& options,
                                   GmmFitSummary* summary, const GaussianMixture* initial) {
  const int n = static_cast<int>(samples.cols());
  POINTING_CHECK(n >= 1, "a mixture fit needs at least one sample");
  POINTING_CHECK(samples.allFinite(), "mixture fit samples must be finite");
  GaussianMixture model;
  if (initial != nullptr) {
    POINTING_CHECK(initial->dim() == samples.rows(), "initial mixture dimension mismatch");
    model = *initial;
  } else {
    KMeansOptions km;
    km.clusters = std::min(options.components, n);
    km.seed = options.seed;
    const KMeansResult clusters = KMeans(samples, km);
    model = MixtureFromClusters(samples, clusters.assignment, options.components,
                                options.covariance_type, options.covariance_floor);
  }
  GmmFitSummary local;
  GmmFitSummary& s = summary ? *summary : local;
  s = GmmFitSummary{};
  Eigen::VectorXd comp;
  auto e_step = [&](MixtureStatistics* stats) {
    double ll = 0.0;
    for (int i = 0; i < n; ++i) {
      const double lp = model.ComponentLogDensities(samples.col(i).data(), &comp);
      ll += lp;
      if (stats)
        for (int c = 0; c < model.components(); ++c)
          stats->Add(c, std::exp(comp(c) - lp), samples.col(i).data());
    }
    return ll;
  };
  MixtureStatistics stats(model.components(), model.dim());
  s.log_likelihood.push_back(e_step(&stats));
  for (int it = 0; it < options.max_iterations; ++it) {
    model = MaximiseMixture(stats, model, options.covariance_floor);
    stats = MixtureStatistics(model.components(), model.dim());
    s.log_likelihood.push_back(e_step(&stats));
    s.iterations = it + 1;
    const double gain = s.log_likelihood.back() - s.log_likelihood[s.log_likelihood.size() - 2];
    if (gain < options.tolerance * n) {
      s.converged = true;
      break;
    }
  }
  s.message = s.converged ? "converged: log-likelihood gain below tolerance"
                          : "stopped: max_iterations reached";
  return model;
}

}  // namespace pointing::hmm
