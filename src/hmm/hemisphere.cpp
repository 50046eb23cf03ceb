#include "hmm/hemisphere.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "common/check.h"

namespace pointing::hmm {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

Eigen::Vector3d Direction(double azimuth_deg, double elevation_deg) {
  const double a = azimuth_deg * kDegToRad;
  const double e = elevation_deg * kDegToRad;
  return Eigen::Vector3d(std::sin(e) * std::cos(a), -std::cos(e), std::sin(e) * std::sin(a));
}

double AngleBetweenDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) / kDegToRad;
}

GaussianMixture PriorMixture(const Eigen::Vector3d& direction, const HemisphereOptions& options) {
  const double v = options.prior_sigma * options.prior_sigma;
  const Eigen::Matrix3d cov = Eigen::Matrix3d::Identity() * v;
  if (options.components <= 1)
    return GaussianMixture(Eigen::VectorXd::Ones(1), {direction}, {cov}, CovarianceType::kFull);
  std::vector<Eigen::VectorXd> means;
  std::vector<Eigen::MatrixXd> covs;
  for (int c = 0; c < options.components; ++c) {
    // Component 0 = large gesture (on the sphere), the others = small (closer to the shoulder).
    const double r = c == 0 ? 1.0 : options.small_gesture_radius;
    means.push_back(direction * r);
    covs.push_back(cov);
  }
  return GaussianMixture(Eigen::VectorXd::Constant(options.components, 1.0 / options.components),
                         means, covs, CovarianceType::kFull);
}

}  // namespace

const std::vector<double>& HemisphereGrid::GridAnglesDeg() {
  static const std::vector<double> angles = {0, 20, 40, 60, 80, 90, 100, 120, 140, 160, 180};
  return angles;
}

HemisphereGrid::HemisphereGrid() {
  const auto& angles = GridAnglesDeg();
  // Bottom pole first (the initial state), then elevation rings bottom to top, then the top pole.
  states_.push_back({90.0, 0.0, Direction(90.0, 0.0)});
  lowermost_ = 0;
  for (size_t ie = 1; ie + 1 < angles.size(); ++ie)
    for (double a : angles) states_.push_back({a, angles[ie], Direction(a, angles[ie])});
  states_.push_back({90.0, 180.0, Direction(90.0, 180.0)});
}

int HemisphereGrid::Nearest(const Eigen::Vector3d& direction_arm) const {
  int best = 0;
  double best_dot = -std::numeric_limits<double>::infinity();
  const Eigen::Vector3d d = direction_arm.normalized();
  for (int j = 0; j < size(); ++j) {
    const double v = states_[j].direction_arm.dot(d);
    if (v > best_dot) {
      best_dot = v;
      best = j;
    }
  }
  return best;
}

double HemisphereGrid::AngleDeg(int i, int j) const {
  return AngleBetweenDeg(states_[i].direction_arm, states_[j].direction_arm);
}

namespace {

// The neighbour Gaussian g_ij (rows sum to 1), zero beyond the cutoff.
Eigen::MatrixXd NeighbourGaussian(const HemisphereGrid& grid, const HemisphereOptions& options) {
  const int n = grid.size();
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(n, n);
  const double s2 = options.transition_sigma_deg * options.transition_sigma_deg;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double angle = grid.AngleDeg(i, j);
      if (angle <= options.transition_cutoff_deg + 1e-9)
        g(i, j) = std::exp(-0.5 * angle * angle / s2);
    }
    g.row(i) /= g.row(i).sum();
  }
  return g;
}

}  // namespace

bool HemisphereOptions::IsValid(std::string* why, std::string* field) const {
  auto fail = [&](const char* name, const char* rule) {
    if (why) *why = std::string(name) + " must be " + rule;
    if (field) *field = name;
    return false;
  };
  if (!(transition_sigma_deg > 0)) return fail("transition_sigma_deg", "> 0");
  if (!(transition_cutoff_deg >= 0)) return fail("transition_cutoff_deg", ">= 0");
  if (!(jump_probability >= 0 && jump_probability < 1))
    return fail("jump_probability", "in [0, 1)");
  if (components < 1) return fail("components", ">= 1");
  if (!(covariance_floor > 0)) return fail("covariance_floor", "> 0");
  if (min_samples_per_state < 0) return fail("min_samples_per_state", ">= 0");
  if (!(prior_sigma > 0)) return fail("prior_sigma", "> 0");
  if (!(small_gesture_radius > 0)) return fail("small_gesture_radius", "> 0");
  if (em_max_iterations < 0) return fail("em_max_iterations", ">= 0");
  if (!(em_tolerance >= 0)) return fail("em_tolerance", ">= 0");
  if (!(direction_radius >= 0.5 && direction_radius <= 100))
    return fail("direction_radius", "in [0.5, 100] arm lengths");
  return true;
}

Eigen::MatrixXd HemisphereModel::Transitions(const HemisphereGrid& grid,
                                             const HemisphereOptions& options) {
  std::string why;
  POINTING_CHECK(options.IsValid(&why), "HemisphereOptions: " + why);
  const double p = options.jump_probability;
  return ((1.0 - p) * NeighbourGaussian(grid, options)).array() + p / grid.size();
}

HemisphereModel::HemisphereModel(const HemisphereOptions& options,
                                 std::vector<GaussianMixture> emissions)
    : options_(options) {
  POINTING_CHECK(static_cast<int>(emissions.size()) == grid_.size(),
                 "a hemisphere model needs one emission mixture per grid state (101)");
  for (const auto& e : emissions) POINTING_CHECK(e.dim() == 3, "hemisphere emissions are 3D");
  Eigen::VectorXd pi = Eigen::VectorXd::Zero(grid_.size());
  pi(grid_.lowermost()) = 1.0;  // paper: zero except for the lowermost state
  hmm_ = Hmm(pi, Transitions(grid_, options_), std::move(emissions));
  const Eigen::MatrixXd g = NeighbourGaussian(grid_, options_);
  successors_.resize(grid_.size());
  neighbour_weights_.resize(grid_.size());
  for (int i = 0; i < grid_.size(); ++i)
    for (int j = 0; j < grid_.size(); ++j)
      if (g(i, j) > 0) {
        successors_[i].push_back(j);
        neighbour_weights_[i].push_back(g(i, j));
      }
}

HemisphereModel HemisphereModel::Prior(const HemisphereOptions& options) {
  HemisphereGrid grid;
  std::vector<GaussianMixture> emissions;
  for (const auto& s : grid.states()) emissions.push_back(PriorMixture(s.direction_arm, options));
  return HemisphereModel(options, std::move(emissions));
}

HemisphereModel HemisphereModel::Train(const std::vector<HemisphereSample>& samples,
                                       const HemisphereOptions& options,
                                       HemisphereTrainingSummary* summary) {
  HemisphereGrid grid;
  const int n = grid.size();
  std::vector<std::vector<const HemisphereSample*>> per_state(n);
  for (const auto& s : samples) {
    POINTING_CHECK(s.state >= 0 && s.state < n, "sample state out of range 0..100");
    POINTING_CHECK(s.observation_arm.allFinite(), "hemisphere samples must be finite");
    per_state[s.state].push_back(&s);
  }
  HemisphereTrainingSummary local;
  HemisphereTrainingSummary& sum = summary ? *summary : local;
  sum = HemisphereTrainingSummary{};
  sum.samples = static_cast<int>(samples.size());
  std::vector<GaussianMixture> emissions;
  for (int j = 0; j < n; ++j) {
    const GaussianMixture prior = PriorMixture(grid.state(j).direction_arm, options);
    const auto& mine = per_state[j];
    if (static_cast<int>(mine.size()) < std::max(1, options.min_samples_per_state)) {
      emissions.push_back(prior);
      ++sum.prior_states;
      continue;
    }
    Eigen::MatrixXd x(3, static_cast<int>(mine.size()));
    std::vector<int> assignment(mine.size());
    for (size_t i = 0; i < mine.size(); ++i) {
      x.col(static_cast<int>(i)) = mine[i]->observation_arm;
      assignment[i] = (options.components > 1 && mine[i]->small) ? 1 : 0;
    }
    // Initialise component 0 from large gestures and component 1 from small ones (paper: the two
    // components model the two scales); EM then refines both.
    const GaussianMixture init = MixtureFromClusters(
        x, assignment, options.components, CovarianceType::kFull, options.covariance_floor);
    GmmFitOptions fit;
    fit.components = options.components;
    fit.covariance_type = CovarianceType::kFull;
    fit.max_iterations = options.em_max_iterations;
    fit.tolerance = options.em_tolerance;
    fit.covariance_floor = options.covariance_floor;
    GmmFitSummary fs;
    emissions.push_back(FitGaussianMixture(x, fit, &fs, &init));
    sum.total_iterations += fs.iterations;
    sum.log_likelihood += fs.log_likelihood.back();
    ++sum.trained_states;
  }
  sum.message = std::to_string(sum.trained_states) + " states trained, " +
                std::to_string(sum.prior_states) + " at their prior";
  return HemisphereModel(options, std::move(emissions));
}

HemisphereFilter::HemisphereFilter(const HemisphereModel* model) : model_(model) {
  POINTING_CHECK(model_ != nullptr && model_->grid().size() == model_->hmm().states(),
                 "HemisphereFilter needs a model");
  Reset();
}

void HemisphereFilter::Reset() {
  started_ = false;
  state_ = model_->grid().lowermost();
  filtered_ = model_->hmm().initial();
  const int n = model_->hmm().states();
  log_b_.resize(n);
  predicted_.resize(n);
}

HemisphereFilter::Step HemisphereFilter::Update(const Eigen::Vector3d& observation_arm) {
  POINTING_CHECK(observation_arm.allFinite(), "hemisphere observation must be finite");
  const Hmm& hmm = model_->hmm();
  const int n = hmm.states();
  for (int j = 0; j < n; ++j) log_b_(j) = hmm.emissions()[j].LogDensity(observation_arm.data());

  // Eq. 3: q_t = argmax_j a_ij b_j(o_t) given q_(t-1) = i; at t = 1, argmax_j pi_j b_j(o_1).
  if (!started_) {
    int best = model_->grid().lowermost();
    double best_v = -std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j) {
      const double v = hmm.log_initial()(j) + log_b_(j);
      if (v > best_v) {
        best_v = v;
        best = j;
      }
    }
    state_ = best;
  } else {
    int best = state_;
    double best_v = -std::numeric_limits<double>::infinity();
    for (int j : model_->successors()[state_]) {
      const double v = hmm.log_transition()(state_, j) + log_b_(j);
      if (v > best_v) {
        best_v = v;
        best = j;
      }
    }
    // Outside the neighbourhood a_ij = p / N for every j, so the best jump is argmax_j b_j.
    const double p = model_->options().jump_probability;
    if (p > 0) {
      Eigen::Index far = 0;
      const double v = std::log(p / n) + log_b_.maxCoeff(&far);
      if (v > best_v) best = static_cast<int>(far);
    }
    state_ = best;
  }

  // Forward filtering: P(q_t | o_1..t) ~ b_j(o_t) sum_i P(q_(t-1) = i | ...) a_ij.
  if (!started_) {
    predicted_ = hmm.initial();
  } else {
    // predicted_j = sum_i f_i a_ij = (1 - p) sum_i f_i g_ij + p / N (the f_i sum to 1).
    const double jump = model_->options().jump_probability;
    predicted_.setConstant(jump / n);
    for (int i = 0; i < n; ++i) {
      const double f = filtered_(i) * (1.0 - jump);
      if (f <= 0) continue;
      const auto& succ = model_->successors()[i];
      const auto& w = model_->neighbour_weights()[i];
      for (size_t k = 0; k < succ.size(); ++k) predicted_(succ[k]) += f * w[k];
    }
  }
  double max_log_b = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < n; ++j)
    if (predicted_(j) > 0) max_log_b = std::max(max_log_b, log_b_(j));
  double total = 0.0;
  for (int j = 0; j < n; ++j) {
    filtered_(j) = predicted_(j) > 0 ? predicted_(j) * std::exp(log_b_(j) - max_log_b) : 0.0;
    total += filtered_(j);
  }
  if (!(total > 0) || !std::isfinite(total)) {
    // The prediction gave no mass where the observation is possible (rounding): restart the
    // filter from the observation alone rather than carrying NaN.
    const double m = log_b_.maxCoeff();
    filtered_ = (log_b_.array() - m).exp();
    total = filtered_.sum();
  }
  filtered_ /= total;
  started_ = true;

  Step step;
  step.state = state_;
  step.direction_arm = model_->grid().state(state_).direction_arm;
  Eigen::Index map_state = 0;
  step.posterior_max = filtered_.maxCoeff(&map_state);
  // Interpolate over the MAP state and its neighbours only, so a bimodal posterior does not
  // average two far-apart directions.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int j : model_->successors()[static_cast<int>(map_state)])
    mean += filtered_(j) * model_->grid().state(j).direction_arm;
  step.posterior_direction_arm =
      mean.norm() > 1e-12 ? Eigen::Vector3d(mean.normalized())
                          : model_->grid().state(static_cast<int>(map_state)).direction_arm;
  return step;
}

}  // namespace pointing::hmm
