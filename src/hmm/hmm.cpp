#include "hmm/hmm.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/check.h"

namespace pointing::hmm {
namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

Eigen::MatrixXd SafeLog(const Eigen::MatrixXd& p) {
  Eigen::MatrixXd out(p.rows(), p.cols());
  for (Eigen::Index i = 0; i < p.size(); ++i) out(i) = p(i) > 0 ? std::log(p(i)) : kNegInf;
  return out;
}

// log sum_i exp(a_i + b_i) over two columns.
double LogSumExpPair(const double* a, const double* b, int n) {
  double m = kNegInf;
  for (int i = 0; i < n; ++i) m = std::max(m, a[i] + b[i]);
  if (!std::isfinite(m)) return kNegInf;
  double s = 0.0;
  for (int i = 0; i < n; ++i) {
    const double v = a[i] + b[i];
    if (v > kNegInf) s += std::exp(v - m);
  }
  return m + std::log(s);
}

}  // namespace

Hmm::Hmm(Eigen::VectorXd initial, Eigen::MatrixXd transition,
         std::vector<GaussianMixture> emissions)
    : initial_(std::move(initial)),
      transition_(std::move(transition)),
      emissions_(std::move(emissions)) {
  const int n = static_cast<int>(initial_.size());
  POINTING_CHECK(n >= 1, "an HMM needs at least one state");
  POINTING_CHECK(transition_.rows() == n && transition_.cols() == n,
                 "transition matrix must be states x states");
  POINTING_CHECK(static_cast<int>(emissions_.size()) == n, "one emission mixture per state");
  POINTING_CHECK(initial_.allFinite() && (initial_.array() >= 0).all() &&
                     std::abs(initial_.sum() - 1.0) <= 1e-6,
                 "initial distribution must be >= 0 and sum to 1");
  POINTING_CHECK(transition_.allFinite() && (transition_.array() >= 0).all(),
                 "transition probabilities must be finite and >= 0");
  for (int i = 0; i < n; ++i) {
    POINTING_CHECK(std::abs(transition_.row(i).sum() - 1.0) <= 1e-6,
                   "every transition row must sum to 1");
    transition_.row(i) /= transition_.row(i).sum();
    POINTING_CHECK(emissions_[i].dim() == emissions_[0].dim(),
                   "all emission mixtures must have the same dimension");
  }
  initial_ /= initial_.sum();
  log_initial_ = SafeLog(initial_);
  log_transition_ = SafeLog(transition_);
}

void Hmm::EmissionLogLikelihoodsInto(const Sequence& observations, Eigen::MatrixXd* log_b,
                                     const Workspace* reuse) const {
  POINTING_CHECK(observations.rows() == dim(), "observation dimension must equal the model's");
  POINTING_CHECK(observations.allFinite(), "observations must be finite (skip NaN frames)");
  const int n = states();
  const int t_count = static_cast<int>(observations.cols());
  const Sequence* last = reuse != nullptr ? &reuse->last_observations : nullptr;
  if (last != nullptr && (last->rows() != observations.rows() || reuse->last_log_b.rows() != n ||
                          reuse->last_log_b.cols() != last->cols()))
    last = nullptr;  // another model's shape
  log_b->resize(n, t_count);
  for (int t = 0; t < t_count; ++t) {
    int hit = -1;
    // The slide by one frame first, then the same position (the window did not move).
    for (const int u : {t + 1, t})
      if (last != nullptr && u < last->cols() && last->col(u) == observations.col(t)) {
        hit = u;
        break;
      }
    if (hit >= 0) {
      log_b->col(t) = reuse->last_log_b.col(hit);
    } else {
      for (int j = 0; j < n; ++j)
        (*log_b)(j, t) = emissions_[j].LogDensity(observations.col(t).data());
    }
  }
}

Eigen::MatrixXd Hmm::EmissionLogLikelihoods(const Sequence& observations) const {
  Eigen::MatrixXd log_b;
  EmissionLogLikelihoodsInto(observations, &log_b);
  return log_b;
}

double Hmm::ForwardInto(const Eigen::MatrixXd& log_b, Eigen::MatrixXd* log_alpha_out) const {
  const int n = states();
  const int t_count = static_cast<int>(log_b.cols());
  Eigen::MatrixXd& log_alpha = *log_alpha_out;
  log_alpha.resize(n, t_count);
  if (t_count == 0) return 0.0;
  log_alpha.col(0) = log_initial_ + log_b.col(0);
  // Column j of log A holds log a_ij over i: contiguous in Eigen's column-major storage.
  for (int t = 1; t < t_count; ++t) {
    const double* prev = log_alpha.col(t - 1).data();
    for (int j = 0; j < n; ++j)
      log_alpha(j, t) = LogSumExpPair(prev, log_transition_.col(j).data(), n) + log_b(j, t);
  }
  return LogSumExp(log_alpha.col(t_count - 1));
}

ForwardResult Hmm::ForwardFromEmissions(const Eigen::MatrixXd& log_b) const {
  ForwardResult r;
  r.log_likelihood = ForwardInto(log_b, &r.log_alpha);
  return r;
}

ForwardResult Hmm::Forward(const Sequence& observations) const {
  return ForwardFromEmissions(EmissionLogLikelihoods(observations));
}

Eigen::MatrixXd Hmm::BackwardFromEmissions(const Eigen::MatrixXd& log_b) const {
  const int n = states();
  const int t_count = static_cast<int>(log_b.cols());
  Eigen::MatrixXd log_beta(n, t_count);
  if (t_count == 0) return log_beta;
  log_beta.col(t_count - 1).setZero();
  const Eigen::MatrixXd log_at = log_transition_.transpose();  // column i holds log a_ij over j
  Eigen::VectorXd next(n);
  for (int t = t_count - 2; t >= 0; --t) {
    for (int j = 0; j < n; ++j) next(j) = log_b(j, t + 1) + log_beta(j, t + 1);
    for (int i = 0; i < n; ++i)
      log_beta(i, t) = LogSumExpPair(next.data(), log_at.col(i).data(), n);
  }
  return log_beta;
}

Eigen::MatrixXd Hmm::Backward(const Sequence& observations) const {
  return BackwardFromEmissions(EmissionLogLikelihoods(observations));
}

double Hmm::LogLikelihood(const Sequence& observations) const {
  return Forward(observations).log_likelihood;
}

double Hmm::LogLikelihood(const Sequence& observations, Workspace* workspace) const {
  POINTING_CHECK(workspace != nullptr, "Hmm::LogLikelihood: null workspace");
  Workspace& w = *workspace;
  EmissionLogLikelihoodsInto(observations, &w.log_b, &w);
  w.last_observations = observations;
  w.last_log_b = w.log_b;
  return ForwardInto(w.log_b, &w.log_alpha);
}

ViterbiResult Hmm::Viterbi(const Sequence& observations) const {
  const Eigen::MatrixXd log_b = EmissionLogLikelihoods(observations);
  const int n = states();
  const int t_count = static_cast<int>(log_b.cols());
  ViterbiResult r;
  if (t_count == 0) return r;
  Eigen::MatrixXd delta(n, t_count);
  Eigen::MatrixXi back(n, t_count);
  delta.col(0) = log_initial_ + log_b.col(0);
  back.col(0).setZero();
  for (int t = 1; t < t_count; ++t) {
    for (int j = 0; j < n; ++j) {
      double best = kNegInf;
      int arg = 0;
      for (int i = 0; i < n; ++i) {
        const double v = delta(i, t - 1) + log_transition_(i, j);
        if (v > best) {
          best = v;
          arg = i;
        }
      }
      delta(j, t) = best + log_b(j, t);
      back(j, t) = arg;
    }
  }
  r.path.assign(t_count, 0);
  Eigen::Index last = 0;
  r.log_probability = delta.col(t_count - 1).maxCoeff(&last);
  r.path[t_count - 1] = static_cast<int>(last);
  for (int t = t_count - 1; t > 0; --t) r.path[t - 1] = back(r.path[t], t);
  return r;
}

Eigen::MatrixXd Hmm::Posteriors(const Sequence& observations) const {
  const Eigen::MatrixXd log_b = EmissionLogLikelihoods(observations);
  const ForwardResult f = ForwardFromEmissions(log_b);
  const Eigen::MatrixXd log_beta = BackwardFromEmissions(log_b);
  Eigen::MatrixXd gamma = (f.log_alpha + log_beta).array() - f.log_likelihood;
  gamma = gamma.array().exp();
  for (int t = 0; t < gamma.cols(); ++t) {
    const double s = gamma.col(t).sum();
    if (s > 0) gamma.col(t) /= s;
  }
  return gamma;
}

std::string BaumWelchSummary::BriefReport() const {
  std::ostringstream os;
  os << "Baum-Welch: " << sequences << " sequences, " << frames << " frames, " << iterations
     << " iterations, log-likelihood " << (log_likelihood.empty() ? 0.0 : log_likelihood.front())
     << " -> " << (log_likelihood.empty() ? 0.0 : log_likelihood.back()) << ", "
     << (converged ? "converged" : "not converged") << " (" << message << ")";
  return os.str();
}

namespace {

struct Accumulator {
  Eigen::VectorXd initial;
  Eigen::MatrixXd transition;
  std::vector<MixtureStatistics> mixtures;
  double log_likelihood = 0.0;
};

// E-step over all sequences; returns the total log-likelihood.
void EStep(const Hmm& model, const std::vector<Sequence>& sequences, Accumulator* acc) {
  const int n = model.states();
  acc->initial = Eigen::VectorXd::Zero(n);
  acc->transition = Eigen::MatrixXd::Zero(n, n);
  acc->mixtures.clear();
  for (int j = 0; j < n; ++j)
    acc->mixtures.emplace_back(model.emissions()[j].components(), model.dim());
  acc->log_likelihood = 0.0;
  Eigen::VectorXd comp;
  for (const Sequence& seq : sequences) {
    const int t_count = static_cast<int>(seq.cols());
    if (t_count == 0) continue;
    const Eigen::MatrixXd log_b = model.EmissionLogLikelihoods(seq);
    const ForwardResult f = model.ForwardFromEmissions(log_b);
    const Eigen::MatrixXd log_beta = model.BackwardFromEmissions(log_b);
    const double ll = f.log_likelihood;
    acc->log_likelihood += ll;
    for (int t = 0; t < t_count; ++t) {
      for (int j = 0; j < n; ++j) {
        const double g = std::exp(f.log_alpha(j, t) + log_beta(j, t) - ll);
        if (!(g > 0.0)) continue;
        if (t == 0) acc->initial(j) += g;
        const GaussianMixture& mix = model.emissions()[j];
        const double lp = mix.ComponentLogDensities(seq.col(t).data(), &comp);
        for (int c = 0; c < mix.components(); ++c)
          acc->mixtures[j].Add(c, g * std::exp(comp(c) - lp), seq.col(t).data());
      }
      if (t + 1 < t_count) {
        for (int i = 0; i < n; ++i) {
          if (f.log_alpha(i, t) == kNegInf) continue;
          for (int j = 0; j < n; ++j) {
            const double la = model.log_transition()(i, j);
            if (la == kNegInf) continue;  // zero transitions get no expected count: stay zero
            acc->transition(i, j) +=
                std::exp(f.log_alpha(i, t) + la + log_b(j, t + 1) + log_beta(j, t + 1) - ll);
          }
        }
      }
    }
  }
}

Hmm MStep(const Hmm& model, const Accumulator& acc, const BaumWelchOptions& options) {
  const int n = model.states();
  Eigen::VectorXd initial = model.initial();
  if (options.update_initial && acc.initial.sum() > 0) initial = acc.initial / acc.initial.sum();
  Eigen::MatrixXd transition = model.transition();
  if (options.update_transition) {
    for (int i = 0; i < n; ++i) {
      const double s = acc.transition.row(i).sum();
      if (s > 0) transition.row(i) = acc.transition.row(i) / s;  // unvisited rows keep their values
    }
  }
  std::vector<GaussianMixture> emissions = model.emissions();
  if (options.update_emissions)
    for (int j = 0; j < n; ++j)
      emissions[j] = MaximiseMixture(acc.mixtures[j], emissions[j], options.covariance_floor);
  return Hmm(initial, transition, emissions);
}

}  // namespace

BaumWelchSummary BaumWelch(const std::vector<Sequence>& sequences, const BaumWelchOptions& options,
                           Hmm* model) {
  POINTING_CHECK(model != nullptr && model->states() > 0, "Baum-Welch needs an initial model");
  BaumWelchSummary s;
  for (const Sequence& seq : sequences) {
    POINTING_CHECK(seq.cols() == 0 || seq.rows() == model->dim(),
                   "sequence dimension must equal the model's");
    if (seq.cols() > 0) {
      ++s.sequences;
      s.frames += seq.cols();
    }
  }
  POINTING_CHECK(s.frames > 0, "Baum-Welch needs at least one frame");
  Accumulator acc;
  EStep(*model, sequences, &acc);
  s.log_likelihood.push_back(acc.log_likelihood);
  for (int it = 0; it < options.max_iterations; ++it) {
    Hmm next = MStep(*model, acc, options);
    Accumulator next_acc;
    EStep(next, sequences, &next_acc);
    *model = std::move(next);
    acc = std::move(next_acc);
    s.log_likelihood.push_back(acc.log_likelihood);
    s.iterations = it + 1;
    const double gain = s.log_likelihood.back() - s.log_likelihood[s.log_likelihood.size() - 2];
    if (!std::isfinite(s.log_likelihood.back())) {
      s.message = "log-likelihood is not finite";
      return s;
    }
    if (gain < options.tolerance * static_cast<double>(s.frames)) {
      s.converged = true;
      break;
    }
  }
  s.message =
      s.converged ? "log-likelihood gain per frame below tolerance" : "max_iterations reached";
  return s;
}

namespace {

Eigen::MatrixXd Concatenate(const std::vector<Eigen::VectorXd>& columns, int dim) {
  Eigen::MatrixXd m(dim, static_cast<int>(columns.size()));
  for (size_t i = 0; i < columns.size(); ++i) m.col(static_cast<int>(i)) = columns[i];
  return m;
}

GaussianMixture FitStateMixture(const Eigen::MatrixXd& frames, int components, CovarianceType type,
                                double floor, std::uint64_t seed) {
  KMeansOptions km;
  km.clusters = std::max(1, std::min<int>(components, static_cast<int>(frames.cols())));
  km.seed = seed;
  const KMeansResult clusters = KMeans(frames, km);
  return MixtureFromClusters(frames, clusters.assignment, components, type, floor);
}

}  // namespace

Hmm InitializeLeftRight(const std::vector<Sequence>& sequences,
                        const LeftRightInitOptions& options) {
  const int n = options.states;
  POINTING_CHECK(n >= 1 && options.components >= 1, "states and components must be >= 1");
  POINTING_CHECK(options.self_transition > 0 && options.self_transition < 1,
                 "self_transition must be in (0, 1)");
  int dim = -1;
  std::vector<std::vector<Eigen::VectorXd>> per_state(n);
  for (const Sequence& seq : sequences) {
    const int t_count = static_cast<int>(seq.cols());
    if (t_count == 0) continue;
    if (dim < 0) dim = static_cast<int>(seq.rows());
    POINTING_CHECK(seq.rows() == dim, "all sequences must have the same dimension");
    POINTING_CHECK(seq.allFinite(), "training sequences must be finite");
    for (int t = 0; t < t_count; ++t)
      per_state[std::min(n - 1, t * n / t_count)].push_back(seq.col(t));
  }
  POINTING_CHECK(dim > 0, "left-right initialisation needs at least one frame");
  std::vector<Eigen::VectorXd> all;
  for (const auto& v : per_state) all.insert(all.end(), v.begin(), v.end());
  std::vector<GaussianMixture> emissions;
  for (int j = 0; j < n; ++j) {
    const auto& frames = per_state[j].empty() ? all : per_state[j];
    emissions.push_back(FitStateMixture(Concatenate(frames, dim), options.components,
                                        options.covariance_type, options.covariance_floor,
                                        options.seed + j));
  }
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    if (i + 1 < n) {
      a(i, i) = options.self_transition;
      a(i, i + 1) = 1.0 - options.self_transition;
    } else {
      a(i, i) = 1.0;
    }
  }
  Eigen::VectorXd pi = Eigen::VectorXd::Zero(n);
  pi(0) = 1.0;
  return Hmm(pi, a, emissions);
}

Hmm InitializeErgodic(const std::vector<Sequence>& sequences, const ErgodicInitOptions& options) {
  const int n = options.states;
  POINTING_CHECK(n >= 1 && options.components >= 1, "states and components must be >= 1");
  std::vector<Eigen::VectorXd> all;
  int dim = -1;
  for (const Sequence& seq : sequences) {
    if (seq.cols() == 0) continue;
    if (dim < 0) dim = static_cast<int>(seq.rows());
    POINTING_CHECK(seq.rows() == dim, "all sequences must have the same dimension");
    for (int t = 0; t < seq.cols(); ++t) all.push_back(seq.col(t));
  }
  POINTING_CHECK(dim > 0, "ergodic initialisation needs at least one frame");
  const Eigen::MatrixXd frames = Concatenate(all, dim);
  KMeansOptions km;
  km.clusters = std::min<int>(n, static_cast<int>(frames.cols()));
  km.seed = options.seed;
  const KMeansResult clusters = KMeans(frames, km);
  std::vector<std::vector<Eigen::VectorXd>> per_state(n);
  for (size_t i = 0; i < all.size(); ++i) per_state[clusters.assignment[i]].push_back(all[i]);
  std::vector<GaussianMixture> emissions;
  for (int j = 0; j < n; ++j) {
    const auto& f = per_state[j].empty() ? all : per_state[j];
    emissions.push_back(FitStateMixture(Concatenate(f, dim), options.components,
                                        options.covariance_type, options.covariance_floor,
                                        options.seed + 1 + j));
  }
  return Hmm(Eigen::VectorXd::Constant(n, 1.0 / n), Eigen::MatrixXd::Constant(n, n, 1.0 / n),
             emissions);
}

}  // namespace pointing::hmm
