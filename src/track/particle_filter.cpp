#include "track/particle_filter.h"

#include <cmath>
#include <sstream>

#include "common/check.h"

namespace pointing::track {

bool ParticleFilterOptions::IsValid(std::string* why) const {
  std::string reason;
  if (num_particles < 2)
    reason = "num_particles must be >= 2";
  else if (!(diffusion_sigma_m >= 0.0))
    reason = "diffusion_sigma_m must be >= 0";
  else if (!(velocity_gain >= 0.0 && velocity_gain <= 1.0))
    reason = "velocity_gain must be in [0, 1]";
  else if (!(constant_velocity_share >= 0.0 && constant_velocity_share <= 1.0))
    reason = "constant_velocity_share must be in [0, 1]";
  if (why) *why = reason;
  return reason.empty();
}

ParticleFilter3D::ParticleFilter3D(const ParticleFilterOptions& options)
    : options_(options), rng_(options.seed) {
  std::string why;
  POINTING_CHECK(options.IsValid(&why), "ParticleFilterOptions: " + why);
  particles_.assign(options.num_particles, Eigen::Vector3d::Zero());
  scratch_ = particles_;
  weights_.assign(options.num_particles, 1.0 / options.num_particles);
}

void ParticleFilter3D::Initialize(const Eigen::Vector3d& p_camera, double spread_m,
                                  double z_spread_m, const Eigen::Vector3d& velocity) {
  for (auto& p : particles_) {
    p = p_camera + Eigen::Vector3d(spread_m * normal_(rng_), spread_m * normal_(rng_),
                                   z_spread_m * normal_(rng_));
  }
  std::fill(weights_.begin(), weights_.end(), 1.0 / particles_.size());
  last_estimate_ = p_camera;
  velocity_ = velocity;
  has_velocity_ = !velocity.isZero();
  initialized_ = true;
}

void ParticleFilter3D::Predict(double sigma_scale) {
  const Eigen::Vector3d damped = options_.velocity_gain * velocity_;
  const double s = options_.diffusion_sigma_m * sigma_scale;
  const double share = options_.constant_velocity_share;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    // Every 1/share-th particle keeps the whole velocity, spread evenly over the index so that
    // both motion models sample every region of the resampled cloud.
    const bool constant_velocity =
        std::floor((i + 1) * share) > std::floor(static_cast<double>(i) * share);
    particles_[i] += (constant_velocity ? velocity_ : damped) +
                     Eigen::Vector3d(s * normal_(rng_), s * normal_(rng_), s * normal_(rng_));
  }
}

Eigen::Vector3d ParticleFilter3D::Estimate() {
  double sum = 0.0, sum2 = 0.0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    mean += weights_[i] * particles_[i];
    sum += weights_[i];
  }
  if (sum <= 0.0) {
    mean.setZero();
    for (const auto& p : particles_) mean += p;
    summary_.effective_sample_size = 0.0;
    return mean / static_cast<double>(particles_.size());
  }
  for (double w : weights_) sum2 += (w / sum) * (w / sum);
  summary_.effective_sample_size = 1.0 / sum2;
  return mean / sum;
}

void ParticleFilter3D::Resample(const Eigen::Vector3d& estimate) {
  const std::size_t n = particles_.size();
  double sum = 0.0;
  for (double w : weights_) sum += w;
  if (sum > 0.0) {
    // Systematic resampling: one uniform offset, n evenly spaced pointers.
    const double step = sum / n;
    double u = std::uniform_real_distribution<double>(0.0, step)(rng_);
    double cumulative = weights_[0];
    std::size_t j = 0;
    for (std::size_t i = 0; i < n; ++i) {
      while (u > cumulative && j + 1 < n) cumulative += weights_[++j];
      scratch_[i] = particles_[j];
      u += step;
    }
    particles_.swap(scratch_);
  }
  std::fill(weights_.begin(), weights_.end(), 1.0 / n);
  velocity_ = estimate - last_estimate_;
  last_estimate_ = estimate;
  has_velocity_ = true;
}

}  // namespace pointing::track
