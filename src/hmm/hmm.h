// A continuous-density hidden Markov model with Gaussian-mixture emissions (Rabiner 1989), and
// Baum-Welch training over many sequences.
//
// Invariant (checked by the constructor, kept by every public call): the initial distribution and
// every transition row are >= 0 and sum to 1 (+-1e-6); every state has an emission mixture of the
// same dimension. All inference runs in log space, so 10,000-frame sequences do not underflow.
// A zero transition or initial probability stays exactly zero through training.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "hmm/gaussian_mixture.h"

namespace pointing::hmm {

/// One observation sequence: dim x T, one column per frame.
using Sequence = Eigen::MatrixXd;

struct ForwardResult {
  Eigen::MatrixXd log_alpha;  ///< states x T: log P(o_1..o_t, q_t = i)
  double log_likelihood = 0;  ///< log P(O | model) (eq. 8 in log space)
};

struct ViterbiResult {
  std::vector<int> path;       ///< most probable state sequence
  double log_probability = 0;  ///< log P(O, path | model) <= log P(O | model)
};

class Hmm {
 public:
  Hmm() = default;
  /// @throws std::invalid_argument if shapes disagree, a probability is negative or not finite,
  /// or the initial distribution or a transition row does not sum to 1 (+-1e-6).
  Hmm(Eigen::VectorXd initial, Eigen::MatrixXd transition, std::vector<GaussianMixture> emissions);

  int states() const { return static_cast<int>(initial_.size()); }
  int dim() const { return emissions_.empty() ? 0 : emissions_[0].dim(); }
  const Eigen::VectorXd& initial() const { return initial_; }
  const Eigen::MatrixXd& transition() const { return transition_; }  ///< a_ij = row i, column j
  const std::vector<GaussianMixture>& emissions() const { return emissions_; }
  const Eigen::VectorXd& log_initial() const { return log_initial_; }
  const Eigen::MatrixXd& log_transition() const { return log_transition_; }

  /// log b_j(o_t), states x T. @throws std::invalid_argument on a dimension mismatch or NaN.
  Eigen::MatrixXd EmissionLogLikelihoods(const Sequence& observations) const;

  ForwardResult Forward(const Sequence& observations) const;
  ForwardResult ForwardFromEmissions(const Eigen::MatrixXd& log_b) const;
  /// log beta_t(i) = log P(o_t+1..o_T | q_t = i), states x T.
  Eigen::MatrixXd Backward(const Sequence& observations) const;
  Eigen::MatrixXd BackwardFromEmissions(const Eigen::MatrixXd& log_b) const;
  double LogLikelihood(const Sequence& observations) const;
  /// Buffers of LogLikelihood(observations, workspace): sized on the first call of a shape and
  /// reused, so an online caller scoring same-sized windows allocates nothing per call.
  struct Workspace {
    Eigen::MatrixXd log_b, log_alpha;
    /// The last call's observations and emissions: a column seen in the previous call (a window
    /// that slid on by one frame repeats all but one) takes its emissions from there instead of
    /// evaluating every mixture again. Exact: only bit-identical columns are reused.
    Sequence last_observations;
    Eigen::MatrixXd last_log_b;
  };
  /// The same as LogLikelihood(observations), computed in `workspace` (bit-identical results).
  double LogLikelihood(const Sequence& observations, Workspace* workspace) const;
  ViterbiResult Viterbi(const Sequence& observations) const;
  /// gamma_t(i) = P(q_t = i | O), states x T; columns sum to 1.
  Eigen::MatrixXd Posteriors(const Sequence& observations) const;

 private:
  // The two halves of LogLikelihood into caller-owned buffers (resized only on a new shape).
  // With `reuse`, columns bit-identical to one of its last_observations take its last_log_b.
  void EmissionLogLikelihoodsInto(const Sequence& observations, Eigen::MatrixXd* log_b,
                                  const Workspace* reuse = nullptr) const;
  double ForwardInto(const Eigen::MatrixXd& log_b, Eigen::MatrixXd* log_alpha) const;
  Eigen::VectorXd initial_;
  Eigen::MatrixXd transition_;
  std::vector<GaussianMixture> emissions_;
  Eigen::VectorXd log_initial_;
  Eigen::MatrixXd log_transition_;
};

struct BaumWelchOptions {
  int max_iterations = 100;
  /// Stop when the log-likelihood gain per frame falls below this (nats/frame).
  double tolerance = 1e-6;
  /// Smallest covariance eigenvalue (squared feature units); keeps degenerate data PD.
  double covariance_floor = 1e-6;
  bool update_initial = true;
  bool update_transition = true;
  bool update_emissions = true;
};

struct BaumWelchSummary {
  int iterations = 0;                  ///< updates applied
  std::vector<double> log_likelihood;  ///< total over sequences: before training, after each update
  bool converged = false;
  std::string message;
  int sequences = 0;
  std::int64_t frames = 0;
  std::string BriefReport() const;
};

/// Baum-Welch (EM) over many sequences, updating `model` in place. The log-likelihood never
/// decreases (up to rounding). Sequences of length 0 are ignored.
/// @throws std::invalid_argument if no sequence has frames or a dimension disagrees.
BaumWelchSummary BaumWelch(const std::vector<Sequence>& sequences, const BaumWelchOptions& options,
                           Hmm* model);

struct LeftRightInitOptions {
  int states = 3;
  int components = 2;
  CovarianceType covariance_type = CovarianceType::kFull;
  double self_transition = 0.5;  ///< a_ii of the initial model; a_i,i+1 = 1 - a_ii
  double covariance_floor = 1e-6;
  std::uint64_t seed = 1;
};
/// A left-right model (a_ij = 0 for j < i and j > i + 1, initial on state 0) whose emissions come
/// from k-means on the frames of each sequence cut uniformly into `states` parts.
Hmm InitializeLeftRight(const std::vector<Sequence>& sequences,
                        const LeftRightInitOptions& options);

struct ErgodicInitOptions {
  int states = 2;
  int components = 1;
  CovarianceType covariance_type = CovarianceType::kFull;
  double covariance_floor = 1e-6;
  std::uint64_t seed = 1;
};
/// A fully connected model (uniform initial and transitions) whose states are k-means clusters of
/// all frames, each with a `components`-mixture fitted by k-means inside the cluster.
Hmm InitializeErgodic(const std::vector<Sequence>& sequences, const ErgodicInitOptions& options);

}  // namespace pointing::hmm
