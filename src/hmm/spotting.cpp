#include "hmm/spotting.h"

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include "common/check.h"

namespace pointing::hmm {

std::string_view PhaseName(Phase phase) {
  switch (phase) {
    case Phase::kNonGesture:
      return "non_gesture";
    case Phase::kMoveTo:
      return "move_to";
    case Phase::kPointTo:
      return "point_to";
  }
  return "non_gesture";
}

int SpottingOptions::window_frames() const {
  return std::max(2, static_cast<int>(std::lround(window_s * model_fps)));
}

void SpottingOptions::Validate() const {
  POINTING_CHECK(model_fps > 0 && std::isfinite(model_fps),
                 "SpottingOptions.model_fps must be > 0");
  POINTING_CHECK(window_s > 0 && std::isfinite(window_s), "SpottingOptions.window_s must be > 0");
  POINTING_CHECK(states >= 1, "SpottingOptions.states must be >= 1");
  POINTING_CHECK(components >= 1, "SpottingOptions.components must be >= 1");
  for (int k : class_components)
    POINTING_CHECK(k >= 0, "SpottingOptions.class_components must be >= 0 (0 = components)");
  POINTING_CHECK(covariance_floor > 0, "SpottingOptions.covariance_floor must be > 0");
  POINTING_CHECK(self_transition > 0 && self_transition < 1,
                 "SpottingOptions.self_transition must be in (0, 1)");
  POINTING_CHECK(max_iterations >= 0, "SpottingOptions.max_iterations must be >= 0");
  POINTING_CHECK(observed_hand || !observed_velocity,
                 "SpottingOptions.observed_velocity needs observed_hand");
  POINTING_CHECK(observed_hand || !observed_extension,
                 "SpottingOptions.observed_extension needs observed_hand");
  POINTING_CHECK(observed_velocity || !observed_speed,
                 "SpottingOptions.observed_speed needs observed_velocity");
  POINTING_CHECK(observed_velocity || !observed_lookahead,
                 "SpottingOptions.observed_lookahead needs observed_velocity");
  POINTING_CHECK(
      lookahead_frames >= 1 && lookahead_frames <= kMaxLookaheadFrames,
      "SpottingOptions.lookahead_frames must be in 1.." + std::to_string(kMaxLookaheadFrames));
  for (double p : log_prior)
    POINTING_CHECK(std::isfinite(p), "SpottingOptions.log_prior must be finite");
  for (int c = 0; c < kPhaseCount; ++c) {
    POINTING_CHECK(network.mean_segment_s[c] > 0 && std::isfinite(network.mean_segment_s[c]),
                   "SpottingOptions.network.mean_segment_s must be > 0");
    double row = 0.0;
    for (int d = 0; d < kPhaseCount; ++d) {
      const double p = network.switch_probability[c][d];
      POINTING_CHECK(p >= 0 && p <= 1,
                     "SpottingOptions.network.switch_probability must be in [0, 1]");
      row += d == c ? 0.0 : p;
    }
    POINTING_CHECK(
        std::abs(row - 1.0) < 1e-6,
        "SpottingOptions.network.switch_probability rows (off the diagonal) must sum to 1");
  }
  POINTING_CHECK(network.emission_weight > 0 && std::isfinite(network.emission_weight),
                 "SpottingOptions.network.emission_weight must be > 0");
  POINTING_CHECK(network.switch_floor >= 0 && network.switch_floor < 1,
                 "SpottingOptions.network.switch_floor must be in [0, 1)");
}

PhaseFilter::PhaseFilter(const SpottingModel* model, int lag_frames)
    : model_(model), lag_frames_(lag_frames) {
  POINTING_CHECK(model_ != nullptr, "PhaseFilter needs a spotting model");
  POINTING_CHECK(lag_frames_ >= 0, "PhaseFilter: the lag must be >= 0 frames");
  const SpottingOptions& o = model_->options();
  o.Validate();
  states_per_class_ = model_->models()[0].states();
  for (const Hmm& m : model_->models())
    POINTING_CHECK(m.states() == states_per_class_, "PhaseFilter: the three HMMs need equal sizes");
  const int s = states_per_class_;
  const int n = kPhaseCount * s;
  transition_ = Eigen::MatrixXd::Zero(n, n);
  for (int c = 0; c < kPhaseCount; ++c) {
    const double end =
        std::min(0.9, 1.0 / std::max(1.0, o.network.mean_segment_s[c] * o.model_fps));
    std::array<double, kPhaseCount> next{};
    double total = 0.0;
    for (int d = 0; d < kPhaseCount; ++d) {
      next[d] = d == c ? 0.0 : o.network.switch_probability[c][d] + o.network.switch_floor;
      total += next[d];
    }
    const Eigen::MatrixXd& a = model_->models()[c].transition();
    for (int i = 0; i < s; ++i) {
      transition_.block(c * s + i, c * s, 1, s) = (1.0 - end) * a.row(i);
      for (int d = 0; d < kPhaseCount; ++d) transition_(c * s + i, d * s) += end * next[d] / total;
    }
  }
  alpha_.resize(n);
  predicted_.resize(n);
  log_b_.resize(n);
  emission_.resize(n);
  ones_ = Eigen::VectorXd::Ones(n);
  alphas_.assign(lag_frames_ + 1, Eigen::VectorXd::Zero(n));
  emissions_.assign(lag_frames_ + 1, Eigen::VectorXd::Zero(n));
  times_.assign(lag_frames_ + 1, 0.0);
  beta_.resize(n);
  scratch_.resize(n);
  gamma_.resize(n);
  Reset();
}

void PhaseFilter::Reset() {
  alpha_.setZero();
  alpha_(0) = 1.0;  // first state of non_gesture
  newest_ = -1;
  count_ = 0;
}

Phase PhaseFilter::Update(const Eigen::Ref<const Eigen::VectorXd>& column,
                          std::array<double, kPhaseCount>* posterior, double time_s) {
  const SpottingOptions& o = model_->options();
  POINTING_CHECK(column.size() == o.feature_dim() && column.allFinite(),
                 "PhaseFilter::Update needs a finite column of feature_dim() rows");
  const int s = states_per_class_;
  for (int c = 0; c < kPhaseCount; ++c)
    for (int i = 0; i < s; ++i)
      log_b_(c * s + i) =
          o.network.emission_weight * model_->models()[c].emissions()[i].LogDensity(column.data());
  return Step(posterior, time_s);
}

Phase PhaseFilter::UpdateFromScored(const std::array<Hmm::Workspace, kPhaseCount>& scored,
                                    std::array<double, kPhaseCount>* posterior, double time_s) {
  const int s = states_per_class_;
  const double weight = model_->options().network.emission_weight;
  for (int c = 0; c < kPhaseCount; ++c) {
    const Eigen::MatrixXd& log_b = scored[c].log_b;
    POINTING_CHECK(log_b.rows() == s && log_b.cols() >= 1,
                   "PhaseFilter::UpdateFromScored needs a window scored by this model");
    for (int i = 0; i < s; ++i) log_b_(c * s + i) = weight * log_b(i, log_b.cols() - 1);
  }
  return Step(posterior, time_s);
}

Phase PhaseFilter::Step(std::array<double, kPhaseCount>* posterior, double time_s) {
  predicted_.noalias() = transition_.transpose() * alpha_;
  const double m = log_b_.maxCoeff();
  emission_ = (log_b_.array() - m).exp();
  double total = 0.0;
  for (Eigen::Index j = 0; j < alpha_.size(); ++j) {
    alpha_(j) = predicted_(j) * emission_(j);
    total += alpha_(j);
  }
  if (!(total > 0) || !std::isfinite(total)) {
    alpha_ = emission_;  // no mass where the frame is possible: restart
    total = alpha_.sum();
  }
  alpha_ /= total;
  return Push(emission_, time_s, posterior);
}

Phase PhaseFilter::Predict(std::array<double, kPhaseCount>* posterior, double time_s) {
  predicted_.noalias() = transition_.transpose() * alpha_;
  alpha_ = predicted_ / predicted_.sum();
  return Push(ones_, time_s, posterior);
}

double PhaseFilter::decided_time_s() const {
  const int slots = lag_frames_ + 1;
  return times_[(newest_ - lag() + slots) % slots];
}

Phase PhaseFilter::Push(const Eigen::VectorXd& scaled_emission, double time_s,
                        std::array<double, kPhaseCount>* posterior) {
  const int slots = lag_frames_ + 1;
  newest_ = (newest_ + 1) % slots;
  alphas_[newest_] = alpha_;
  emissions_[newest_] = scaled_emission;
  times_[newest_] = time_s;
  count_ = std::min(count_ + 1, slots);
  const int back = lag();
  if (back == 0) {
    gamma_ = alpha_;
  } else {
    // beta_k = A (b_(k+1) .* beta_(k+1)), beta_t = 1, normalised at each step (scale-free).
    beta_.setOnes();
    for (int i = 0; i < back; ++i) {
      const int k1 = (newest_ - i + slots) % slots;  // frame k + 1
      scratch_ = emissions_[k1].cwiseProduct(beta_);
      beta_.noalias() = transition_ * scratch_;
      const double norm = beta_.sum();
      if (norm > 0 && std::isfinite(norm)) beta_ /= norm;
    }
    const Eigen::VectorXd& alpha_k = alphas_[(newest_ - back + slots) % slots];
    gamma_ = alpha_k.cwiseProduct(beta_);
    const double total = gamma_.sum();
    if (total > 0 && std::isfinite(total)) {
      gamma_ /= total;
    } else {
      gamma_ = alpha_k;
    }
  }
  const int s = states_per_class_;
  std::array<double, kPhaseCount> p{};
  int best = 0;
  for (int c = 0; c < kPhaseCount; ++c) {
    p[c] = gamma_.segment(c * s, s).sum();
    if (p[c] > p[best]) best = c;
  }
  if (posterior) *posterior = p;
  return static_cast<Phase>(best);
}

std::string SpottingTrainingSummary::BriefReport() const {
  std::ostringstream os;
  for (int c = 0; c < kPhaseCount; ++c) {
    const auto& bw = baum_welch[c];
    os << PhaseName(static_cast<Phase>(c)) << ": " << windows[c] << " windows, " << bw.iterations
       << " iterations, log-likelihood/frame "
       << (bw.frames > 0 && !bw.log_likelihood.empty() ? bw.log_likelihood.back() / bw.frames : 0.0)
       << (bw.converged ? " (converged)" : " (not converged)");
    if (c + 1 < kPhaseCount) os << "; ";
  }
  return os.str();
}

SpottingModel::SpottingModel(const SpottingOptions& options, std::array<Hmm, kPhaseCount> models)
    : options_(options), models_(std::move(models)) {
  options_.Validate();
  for (const Hmm& m : models_)
    POINTING_CHECK(m.dim() == options_.feature_dim(),
                   "spotting HMMs must have feature_dim() (6 to 17) dimensions");
}

SpottingModel SpottingModel::Train(const std::array<std::vector<Sequence>, kPhaseCount>& windows,
                                   const SpottingOptions& options,
                                   SpottingTrainingSummary* summary) {
  options.Validate();
  SpottingTrainingSummary local;
  SpottingTrainingSummary& s = summary ? *summary : local;
  std::array<Hmm, kPhaseCount> models;
  for (int c = 0; c < kPhaseCount; ++c) {
    POINTING_CHECK(!windows[c].empty(), "every spotting class needs at least one training window");
    s.windows[c] = static_cast<int>(windows[c].size());
    LeftRightInitOptions init;
    init.states = options.states;
    init.components = options.components_of(static_cast<Phase>(c));
    init.covariance_type = options.covariance_type;
    init.self_transition = options.self_transition;
    init.covariance_floor = options.covariance_floor;
    init.seed = options.seed + 101 * c;
    models[c] = InitializeLeftRight(windows[c], init);
    BaumWelchOptions bw;
    bw.max_iterations = options.max_iterations;
    bw.tolerance = options.tolerance;
    bw.covariance_floor = options.covariance_floor;
    s.baum_welch[c] = BaumWelch(windows[c], bw, &models[c]);
  }
  return SpottingModel(options, std::move(models));
}

std::array<double, kPhaseCount> SpottingModel::LogLikelihoods(const Sequence& window) const {
  std::array<double, kPhaseCount> out{};
  for (int c = 0; c < kPhaseCount; ++c) out[c] = models_[c].LogLikelihood(window);
  return out;
}

std::array<double, kPhaseCount> SpottingModel::LogLikelihoods(
    const Sequence& window, std::array<Hmm::Workspace, kPhaseCount>* workspaces) const {
  POINTING_CHECK(workspaces != nullptr, "SpottingModel::LogLikelihoods: null workspaces");
  std::array<double, kPhaseCount> out{};
  for (int c = 0; c < kPhaseCount; ++c)
    out[c] = models_[c].LogLikelihood(window, &(*workspaces)[c]);
  return out;
}

Phase SpottingModel::Classify(const std::array<double, kPhaseCount>& log_likelihoods) const {
  int best = 0;
  const auto& prior = options_.log_prior;
  for (int c = 1; c < kPhaseCount; ++c)
    if (log_likelihoods[c] + prior[c] > log_likelihoods[best] + prior[best]) best = c;
  return static_cast<Phase>(best);
}

FeatureWindow::FeatureWindow(double model_fps, int window_frames, int extra_dim,
                             int extra_velocity_dim, bool extra_norm, bool extra_speed,
                             int lookahead_frames)
    : model_fps_(model_fps),
      window_frames_(window_frames),
      extra_dim_(extra_dim),
      extra_velocity_dim_(extra_velocity_dim),
      extra_norm_(extra_norm),
      extra_speed_(extra_speed),
      lookahead_(lookahead_frames) {
  POINTING_CHECK(model_fps > 0 && window_frames >= 1 && extra_dim >= 0 && extra_velocity_dim >= 0 &&
                     extra_velocity_dim <= extra_dim,
                 "FeatureWindow needs fps > 0, frames >= 1 and 0 <= extra_velocity_dim <= "
                 "extra_dim");
  POINTING_CHECK(!extra_norm || extra_dim >= 3, "FeatureWindow: extra_norm needs extra_dim >= 3");
  POINTING_CHECK(!extra_speed || extra_velocity_dim >= 3,
                 "FeatureWindow: extra_speed needs extra_velocity_dim >= 3");
  POINTING_CHECK(lookahead_frames >= 0, "FeatureWindow: lookahead_frames must be >= 0");
}

void FeatureWindow::Reset() { head_ = size_ = 0; }

void FeatureWindow::Push(double time_s, const Eigen::Vector3d& position_arm,
                         const Eigen::Ref<const Eigen::VectorXd>& extra) {
  POINTING_CHECK(extra.size() == extra_dim_, "FeatureWindow::Push: extra has the wrong size");
  if (!std::isfinite(time_s) || !position_arm.allFinite() || !extra.allFinite()) return;
  if (size_ > 0 && time_s <= At(size_ - 1).first) return;
  if (size_ == ring_.size()) {
    std::vector<Sample> grown(std::max<std::size_t>(16, 2 * ring_.size()));
    for (std::size_t i = 0; i < size_; ++i) grown[i] = std::move(At(i));
    ring_.swap(grown);
    head_ = 0;
  }
  Sample& sample = At(size_++);
  sample.first = time_s;
  sample.second.resize(3 + extra_dim_);
  sample.second << position_arm, extra;
  // Keep what the window needs (window_frames + 1 samples back) plus one bracketing sample.
  const double span = (window_frames_ + 1 + lookahead_) / model_fps_;
  while (size_ > 2 && At(1).first <= time_s - span) head_ = (head_ + 1) % ring_.size(), --size_;
}

std::optional<Sequence> FeatureWindow::Window() const {
  Sequence features;
  if (!WindowInto(&features)) return std::nullopt;
  return features;
}

bool FeatureWindow::WindowInto(Sequence* out) const {
  POINTING_CHECK(out != nullptr, "FeatureWindow::WindowInto: null output");
  if (size_ == 0) return false;
  const int n = window_frames_;
  const int ahead = lookahead_;
  const double t_end = At(size_ - 1).first;
  const double dt = 1.0 / model_fps_;
  const double t_start = t_end - (n + ahead) * dt;
  constexpr double kSlack = 1e-6;  // seconds: timestamps written with finite precision
  if (At(0).first > t_start + kSlack) return false;
  Eigen::MatrixXd& p = resampled_;
  p.resize(3 + extra_dim_, n + 1 + ahead);
  size_t k = 0;
  for (int i = 0; i <= n + ahead; ++i) {
    const double t = t_start + i * dt;
    while (k + 1 < size_ && At(k + 1).first < t - kSlack) ++k;
    // A grid time on a sample (to within the slack of the time arithmetic) takes the sample
    // itself, so a sample gives the same column in every window it is in (Hmm::Workspace
    // reuses its emissions).
    if (k + 1 < size_ && std::abs(At(k + 1).first - t) <= kSlack) {
      p.col(i) = At(k + 1).second;
    } else if (k + 1 >= size_ || t <= At(k).first + kSlack) {
      p.col(i) = At(k).second;
    } else {
      const auto& [t0, p0] = At(k);
      const auto& [t1, p1] = At(k + 1);
      const double w = (t - t0) / (t1 - t0);
      p.col(i) = (1.0 - w) * p0 + w * p1;
    }
  }
  Sequence& features = *out;
  const int v = extra_velocity_dim_;
  const int base = 6 + extra_dim_ + v;
  features.resize(base + (extra_norm_ ? 1 : 0) + (extra_speed_ ? 1 : 0) + ahead * v, n);
  for (int i = 0; i < n; ++i) {
    features.block<3, 1>(0, i) = p.block<3, 1>(0, i + 1);
    features.block<3, 1>(3, i) = (p.block<3, 1>(0, i + 1) - p.block<3, 1>(0, i)) * model_fps_;
    if (extra_dim_ > 0) features.col(i).segment(6, extra_dim_) = p.col(i + 1).tail(extra_dim_);
    if (v > 0)
      features.col(i).segment(6 + extra_dim_, v) =
          (p.col(i + 1).segment(3, v) - p.col(i).segment(3, v)) * model_fps_;
    int row = base;
    if (extra_norm_) features(row++, i) = features.col(i).segment<3>(6).norm();
    if (extra_speed_) features(row++, i) = features.col(i).segment<3>(6 + extra_dim_).norm();
    for (int k = 1; k <= ahead; ++k, row += v)
      features.col(i).segment(row, v) =
          (p.col(i + 1 + k).segment(3, v) - p.col(i + k).segment(3, v)) * model_fps_;
  }
  return true;
}

}  // namespace pointing::hmm
