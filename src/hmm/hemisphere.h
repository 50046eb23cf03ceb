// Stage 1 of the cascade (paper section 4.2): a 101-state HMM whose states are points on a
// hemisphere centred on the pointing shoulder, radius = arm length.
//
// Frames. The model works in the canonical arm frame "arm": x = outward side of the pointing arm
// (the body's right for a right hand; mirrored for a left hand, so one model serves both), y = up,
// z = body forward. Observations are o = (hand - shoulder) / arm_length in that frame
// (dimensionless). A state's direction d_j is a unit vector in that frame; its 3D position on the
// hemisphere is mu_j = shoulder + arm_length * R * d_j.
//
// Grid. Azimuth a (0 deg = outward side, 90 = forward, 180 = across the body) and elevation e
// (0 = straight down, 90 = level, 180 = straight up) each take the paper's values 0, 20, 40, 60,
// 80, 90, 100, 120, 140, 160, 180 deg: an 11 x 11 grid whose two poles (e = 0 and e = 180) each
// merge into one state, 11 * 9 + 2 = 101 states. d(a, e) = (sin e cos a, -cos e, sin e sin a).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "hmm/gaussian_mixture.h"
#include "hmm/hmm.h"

namespace pointing::hmm {

struct HemisphereState {
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;
  Eigen::Vector3d direction_arm = Eigen::Vector3d::Zero();  ///< unit vector, arm frame
};

class HemisphereGrid {
 public:
  /// The paper's grid: 101 states, grid angles every 20 deg plus the 90 deg lines.
  HemisphereGrid();
  static const std::vector<double>& GridAnglesDeg();

  int size() const { return static_cast<int>(states_.size()); }
  const HemisphereState& state(int j) const { return states_[j]; }
  const std::vector<HemisphereState>& states() const { return states_; }
  /// The e = 0 pole: the hand hanging down (the paper's initial state).
  int lowermost() const { return lowermost_; }
  /// The state whose direction makes the smallest angle with `direction_arm` (any length > 0).
  int Nearest(const Eigen::Vector3d& direction_arm) const;
  /// Angle between two states' directions, degrees.
  double AngleDeg(int i, int j) const;

 private:
  std::vector<HemisphereState> states_;
  int lowermost_ = 0;
};

struct HemisphereOptions {
  /// Transition a_ij ~ exp(-angle_ij^2 / (2 sigma^2)): the paper's discrete 2D Gaussian with
  /// sigma = 1 grid step (20 deg).
  double transition_sigma_deg = 20.0;
  /// a_ij = 0 beyond this angle (the paper keeps only neighbour transitions). 45 deg keeps the
  /// 8 grid neighbours (diagonals are at most 28 deg) and the 10 deg states around 90 deg.
  double transition_cutoff_deg = 45.0;
  /// Probability of a jump to any state (spread evenly over all 101): a_ij = (1 - p) g_ij + p / N
  /// with g the neighbour Gaussian above. The paper's model has p = 0; a small p lets eq. 3
  /// leave a local optimum of the emissions and re-acquire the hand after a tracking jump.
  double jump_probability = 1e-2;
  /// GMM components per state (paper: 2, for large and small gestures).
  int components = 2;
  /// Covariance floor of the per-state GMMs, (arm lengths)^2; 1e-3 = 3 cm on a 1 m arm.
  double covariance_floor = 1e-3;
  /// States with fewer labelled samples keep the prior mixture below.
  int min_samples_per_state = 12;
  /// Prior mixture of an untrained state: a large-gesture component at d_j and a small-gesture
  /// component at small_gesture_radius * d_j, each isotropic with this standard deviation
  /// (arm lengths).
  double prior_sigma = 0.2;
  double small_gesture_radius = 0.55;
  /// EM of each state's mixture.
  int em_max_iterations = 100;
  double em_tolerance = 1e-6;
  /// Radius of the sphere that places the states for pointing, arm lengths (paper: the
  /// hemisphere itself, 1). A training sample's state is the one nearest to where the
  /// head-target line leaves this sphere around the shoulder, and eq. 3's mapped hand, the
  /// point the `hmm` ray runs through from the head, is mu_j = shoulder + direction_radius *
  /// arm_length * d_j (also the posterior hand's radius). The observations stay (hand -
  /// shoulder) / arm_length. Seen from the head, which sits ~0.3 m from the shoulder, one grid
  /// step at one arm length spans up to ~1.7x its angle; a larger sphere shrinks that parallax.
  double direction_radius = 1.0;

  /// false with a message naming the first bad field (e.g. "jump_probability must be in [0, 1)")
  /// and, in `field`, that field's name.
  bool IsValid(std::string* why = nullptr, std::string* field = nullptr) const;
};

/// One labelled training sample: an observation in the arm frame and the state of its direction.
struct HemisphereSample {
  Eigen::Vector3d observation_arm;  ///< (hand - shoulder) / arm_length, arm frame
  int state = 0;                    ///< nearest state to the true pointing direction
  bool small = false;               ///< small gesture (initialises the second component)
};

struct HemisphereTrainingSummary {
  int samples = 0;
  int trained_states = 0;       ///< states with >= min_samples_per_state samples
  int prior_states = 0;         ///< states left at their prior mixture
  int total_iterations = 0;     ///< EM iterations over all states
  double log_likelihood = 0.0;  ///< of all samples under their state's mixture, nats
  std::string message;
};

/// The stage-1 model: the grid, the HMM lambda = (A, B, pi) and the options that built A.
class HemisphereModel {
 public:
  HemisphereModel() = default;
  /// @throws std::invalid_argument unless `emissions` has one 3D mixture per grid state.
  HemisphereModel(const HemisphereOptions& options, std::vector<GaussianMixture> emissions);
  /// An untrained model: every state has its prior mixture.
  static HemisphereModel Prior(const HemisphereOptions& options = {});
  /// Fits each state's mixture to its samples (states without enough keep the prior).
  static HemisphereModel Train(const std::vector<HemisphereSample>& samples,
                               const HemisphereOptions& options,
                               HemisphereTrainingSummary* summary = nullptr);
  /// Transitions of the paper's model for the given options (rows sum to 1).
  static Eigen::MatrixXd Transitions(const HemisphereGrid& grid, const HemisphereOptions& options);

  const HemisphereGrid& grid() const { return grid_; }
  const Hmm& hmm() const { return hmm_; }
  const HemisphereOptions& options() const { return options_; }
  /// Neighbours of each state within the cutoff (where the Gaussian part of A is non-zero).
  const std::vector<std::vector<int>>& successors() const { return successors_; }
  /// The Gaussian part g_ij of A on those neighbours (each row sums to 1).
  const std::vector<std::vector<double>>& neighbour_weights() const { return neighbour_weights_; }
  /// Whether the training rows' shoulder columns placed the shoulders (hemisphere.yml
  /// `shoulder_columns`; pointing-train sets it when a training row had one). false: the body
  /// estimate placed every training shoulder from the head (body.h), and the cascade ignores its
  /// input's shoulders too, so that the models see the body frame they were trained in.
  bool shoulder_columns() const { return shoulder_columns_; }
  void set_shoulder_columns(bool shoulder_columns) { shoulder_columns_ = shoulder_columns; }

 private:
  HemisphereGrid grid_;
  HemisphereOptions options_;
  bool shoulder_columns_ = false;
  Hmm hmm_;
  std::vector<std::vector<int>> successors_;
  std::vector<std::vector<double>> neighbour_weights_;
};

/// The online filter over a HemisphereModel (one per tracked person).
class HemisphereFilter {
 public:
  struct Step {
    int state = 0;                            ///< q_t of eq. 3
    Eigen::Vector3d direction_arm;            ///< d(q_t), unit, arm frame (the `hmm` estimator)
    Eigen::Vector3d posterior_direction_arm;  ///< posterior-weighted direction (`hmm_posterior`)
    double posterior_max = 0.0;               ///< largest filtered state probability
  };
  explicit HemisphereFilter(const HemisphereModel* model);
  /// Back to the initial distribution (the lowermost state).
  void Reset();
  /// One frame: eq. 3 from the previous state, and one forward-filtering step. The observation
  /// must be finite (the caller skips frames without a hand).
  Step Update(const Eigen::Vector3d& observation_arm);
  bool started() const { return started_; }

 private:
  const HemisphereModel* model_;
  bool started_ = false;
  int state_ = 0;
  Eigen::VectorXd filtered_;  // P(q_t | o_1..o_t)
  Eigen::VectorXd log_b_;
  Eigen::VectorXd predicted_;
};

}  // namespace pointing::hmm
