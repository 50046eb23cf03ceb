// Gaussian-mixture densities, their EM fit and k-means (the emission model of every HMM here).
//
// Invariant of GaussianMixture (checked by the constructor, kept by every public call): weights
// are >= 0 and sum to 1, every covariance is symmetric positive definite (diagonal when the type
// is kDiagonal), all sizes agree.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace pointing::hmm {

enum class CovarianceType { kFull = 0, kDiagonal = 1 };

/// Largest feature dimension (the cascade uses 3 and 6); keeps the density loop allocation-free.
inline constexpr int kMaxDim = 24;

/// Log densities below this are clamped, so far-away observations stay finite (a Mahalanobis
/// distance of 2e100 is already "impossible" for every purpose here).
inline constexpr double kMinLogDensity = -1e100;

class GaussianMixture {
 public:
  GaussianMixture() = default;
  /// @throws std::invalid_argument if sizes disagree, dim > kMaxDim, a weight is negative, the
  /// weights do not sum to 1 (+-1e-6), a covariance is not symmetric positive definite, or a
  /// kDiagonal covariance has non-zero off-diagonal entries.
  GaussianMixture(Eigen::VectorXd weights, std::vector<Eigen::VectorXd> means,
                  std::vector<Eigen::MatrixXd> covariances, CovarianceType type);

  /// One isotropic Gaussian (convenience for priors and tests).
  static GaussianMixture Isotropic(const Eigen::VectorXd& mean, double variance,
                                   CovarianceType type = CovarianceType::kFull);

  int dim() const { return dim_; }
  int components() const { return static_cast<int>(means_.size()); }
  CovarianceType covariance_type() const { return type_; }
  const Eigen::VectorXd& weights() const { return weights_; }
  const std::vector<Eigen::VectorXd>& means() const { return means_; }
  const std::vector<Eigen::MatrixXd>& covariances() const { return covariances_; }

  /// log p(x), clamped below at kMinLogDensity. x must have dim() rows.
  double LogDensity(const double* x) const;
  double LogDensity(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    return LogDensity(x.data());
  }
  /// log(w_k N_k(x)) for each component into `component_log` (resized), returns log p(x).
  double ComponentLogDensities(const double* x, Eigen::VectorXd* component_log) const;

  /// Draws one sample with the given standard-normal and uniform sources.
  template <class Rng>
  Eigen::VectorXd Sample(Rng& rng) const;

 private:
  double ComponentLog(int k, const double* x) const;

  int dim_ = 0;
  CovarianceType type_ = CovarianceType::kFull;
  Eigen::VectorXd weights_;
  std::vector<Eigen::VectorXd> means_;
  std::vector<Eigen::MatrixXd> covariances_;
  // Cached per component: U with U^T U = Sigma^-1 (upper triangular), log(w) - 0.5 log|2 pi Sigma|.
  std::vector<Eigen::MatrixXd> precision_factor_;
  std::vector<Eigen::MatrixXd> covariance_factor_;  // L with L L^T = Sigma (for sampling)
  Eigen::VectorXd log_norm_;
};

/// Sufficient statistics of weighted samples per mixture component (the M-step of EM and of
/// Baum-Welch share them).
struct MixtureStatistics {
  explicit MixtureStatistics(int components = 0, int dim = 0);
  void Add(int component, double weight, const double* x);
  void Merge(const MixtureStatistics& other);
  Eigen::VectorXd count;                   ///< sum of weights per component
  std::vector<Eigen::VectorXd> sum;        ///< sum of w x
  std::vector<Eigen::MatrixXd> sum_outer;  ///< sum of w x x^T
};

/// The maximiser of the expected log-likelihood given `stats`, subject to every covariance
/// eigenvalue >= covariance_floor (eigenvalue clipping is that constrained maximiser, so EM stays
/// monotone). Components with (almost) no weight keep their previous mean and covariance.
GaussianMixture MaximiseMixture(const MixtureStatistics& stats, const GaussianMixture& previous,
                                double covariance_floor);

struct KMeansOptions {
  int clusters = 2;
  int max_iterations = 100;
  std::uint64_t seed = 1;  ///< k-means++ seeding
};
struct KMeansResult {
  Eigen::MatrixXd centers;      ///< dim x clusters
  std::vector<int> assignment;  ///< per sample
  int iterations = 0;
  double inertia = 0.0;  ///< sum of squared distances to the assigned centre
};
/// Lloyd's k-means with k-means++ seeding on the columns of `samples` (dim x n).
/// @throws std::invalid_argument if there are no samples or clusters < 1.
KMeansResult KMeans(const Eigen::MatrixXd& samples, const KMeansOptions& options);

struct GmmFitOptions {
  int components = 2;
  CovarianceType covariance_type = CovarianceType::kFull;
  int max_iterations = 200;
  double tolerance = 1e-8;  ///< stop when the mean log-likelihood gain per sample is below (nats)
  double covariance_floor = 1e-6;  ///< smallest covariance eigenvalue, squared feature units
  std::uint64_t seed = 1;          ///< k-means++ initialisation
};
struct GmmFitSummary {
  int iterations = 0;
  std::vector<double> log_likelihood;  ///< total, before the first update and after each one
  bool converged = false;
  std::string message;
};
/// EM for a Gaussian mixture on the columns of `samples` (dim x n), initialised from k-means or,
/// when given, from `initial`. Fewer distinct samples than components is fine (floor keeps PD).
GaussianMixture FitGaussianMixture(const Eigen::MatrixXd& samples, const GmmFitOptions& options,
                                   GmmFitSummary* summary = nullptr,
                                   const GaussianMixture* initial = nullptr);

/// Mixture from hard clusters: weight = share of samples, mean and covariance per cluster
/// (floored); empty clusters get the pooled mean and covariance.
GaussianMixture MixtureFromClusters(const Eigen::MatrixXd& samples,
                                    const std::vector<int>& assignment, int clusters,
                                    CovarianceType type, double covariance_floor);

/// log(sum(exp(v))) without overflow; -inf for an empty or all -inf input.
double LogSumExp(const Eigen::Ref<const Eigen::VectorXd>& v);

template <class Rng>
Eigen::VectorXd GaussianMixture::Sample(Rng& rng) const {
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  double u = uniform(rng);
  int k = 0;
  for (; k + 1 < components(); ++k) {
    if (u < weights_(k)) break;
    u -= weights_(k);
  }
  Eigen::VectorXd z(dim_);
  for (int i = 0; i < dim_; ++i) z(i) = normal(rng);
  return means_[k] + covariance_factor_[k] * z;
}

}  // namespace pointing::hmm
