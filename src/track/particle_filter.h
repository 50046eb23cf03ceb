// A 3D particle filter for one body part (paper section 3.2): state X = [x, y, z] in the left
// camera frame, metres; motion is a drift plus Gaussian diffusion with one common sigma for the
// three axes (the paper found the stereo resolution about equal along x, y and z).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace pointing::track {

struct ParticleFilterOptions {
  /// Particles per part. The paper gives no number; 150 keeps three filters under a millisecond.
  int num_particles = 150;
  /// Common diffusion sigma of x, y and z per frame at 30 frames/s, metres (the paper's sigma; a
  /// hand moves up to ~1.5 m/s in Move_To, i.e. 5 cm per frame at 30 frames/s). BodyTracker
  /// scales it with the time between frames.
  double diffusion_sigma_m = 0.03;
  /// Drift: this share of the estimate's last frame-to-frame displacement is added to every
  /// particle before diffusion (0 = pure random walk).
  double velocity_gain = 0.5;
  /// Share of the particles that move by the whole last displacement (constant velocity) instead
  /// of velocity_gain of it: the mixture keeps both a hand that goes on moving (Move_To at 10
  /// frames/s: up to 25 cm per frame) and one that stops (Point_To). 0 = all drift by
  /// velocity_gain.
  double constant_velocity_share = 0.5;
  /// Seed of the filter's own generator.
  std::uint64_t seed = 1;

  bool IsValid(std::string* why = nullptr) const;
};

struct ParticleFilterSummary {
  double max_likelihood = 0.0;
  double mean_likelihood = 0.0;
  double effective_sample_size = 0.0;  ///< 1 / sum(w^2) of the normalised weights
  int removed = 0;                     ///< particles removed by repulsion this frame
  bool removal_refused = false;        ///< removal would have left no particle: not applied
};

/// Invariant: particles().size() == weights().size() == num_particles; after Weigh the weights
/// are non-negative.
class ParticleFilter3D {
 public:
  /// @throws std::invalid_argument if the options are invalid.
  explicit ParticleFilter3D(const ParticleFilterOptions& options = {});

  /// Particles drawn around `p_camera` with sigma spread_m in x and y and z_spread_m in z, moving
  /// at `velocity` (metres per frame) from the next Predict on.
  void Initialize(const Eigen::Vector3d& p_camera, double spread_m, double z_spread_m,
                  const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero());
  bool initialized() const { return initialized_; }

  /// Drift and diffusion of every particle; the diffusion sigma is multiplied by sigma_scale
  /// (frames further apart in time than the nominal rate diffuse more).
  void Predict(double sigma_scale = 1.0);
  /// Weights every particle with likelihood(p_camera) >= 0.
  template <typename Likelihood>
  void Weigh(Likelihood&& likelihood) {
    double sum = 0.0, max = 0.0;
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      const double w = likelihood(particles_[i]);
      weights_[i] = w;
      sum += w;
      max = std::max(max, w);
    }
    summary_ = {};
    summary_.max_likelihood = max;
    summary_.mean_likelihood = particles_.empty() ? 0.0 : sum / particles_.size();
  }
  /// Repulsion: removes (zero weight) the particles for which `inside(p)` holds, unless that
  /// would remove every particle with weight. Returns the number removed.
  template <typename Predicate>
  int Remove(Predicate&& inside) {
    int removable = 0;
    double kept_weight = 0.0;
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      if (inside(particles_[i])) {
        ++removable;
      } else {
        kept_weight += weights_[i];
      }
    }
    if (removable == 0) return 0;
    if (kept_weight <= 0.0) {
      summary_.removal_refused = true;
      return 0;
    }
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      if (inside(particles_[i])) weights_[i] = 0.0;
    }
    summary_.removed += removable;
    return removable;
  }
  /// Weighted mean of the particles (the unweighted mean when all weights are zero).
  Eigen::Vector3d Estimate();
  /// Systematic resampling; remembers `estimate` for the next drift.
  void Resample(const Eigen::Vector3d& estimate);
  /// Where the part is expected this frame before measurement: the last estimate plus the
  /// particles' mean drift.
  Eigen::Vector3d Predicted() const {
    const double gain = options_.constant_velocity_share +
                        (1.0 - options_.constant_velocity_share) * options_.velocity_gain;
    return last_estimate_ + gain * velocity_;
  }
  /// The last frame-to-frame displacement of the estimate, metres per frame.
  const Eigen::Vector3d& velocity() const { return velocity_; }

  const std::vector<Eigen::Vector3d>& particles() const { return particles_; }
  const std::vector<double>& weights() const { return weights_; }
  const ParticleFilterSummary& summary() const { return summary_; }
  const ParticleFilterOptions& options() const { return options_; }

 private:
  ParticleFilterOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::vector<Eigen::Vector3d> particles_, scratch_;
  std::vector<double> weights_;
  Eigen::Vector3d last_estimate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  bool initialized_ = false;
  bool has_velocity_ = false;
  ParticleFilterSummary summary_;
};

}  // namespace pointing::track
