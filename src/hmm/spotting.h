// Stage 2 of the cascade (paper section 5.2): three left-right HMMs (Non_Gesture, Move_To,
// Point_To), 3 states x 2 Gaussians each, scored on a fixed-length window of stage-1 features.
//
// Features (one column per window frame), in the arm frame of hemisphere.h (body-centred and
// mirrored for a left hand): the stage-1 mapped hand relative to the pointing shoulder p_t
// (metres, eq. 4) and its velocity v_t = (p_t - p_(t-1)) * model_fps (m/s, eq. 5 divided by the
// frame period): 6D, the paper's features. With SpottingOptions::observed_hand the observed
// (tracked) hand relative to the shoulder, metres, follows as 3 more rows (9D): the mapped hand
// lies on the hemisphere and so cannot tell a hand held at the chest or the head from a pointing
// one. With SpottingOptions::observed_velocity the observed hand's velocity (m/s) follows as 3
// more rows (12D): the mapped hand moves in whole grid steps and lags the start of a movement
// (a move_to onset, the return after a point_to). The window is defined in seconds and resampled
// onto the model's own rate, so a model trained at 10 frames/s scores 30 or 50 frames/s input on
// the same time grid.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "hmm/hmm.h"

namespace pointing::hmm {

enum class Phase { kNonGesture = 0, kMoveTo = 1, kPointTo = 2 };
inline constexpr int kPhaseCount = 3;
/// non_gesture, move_to, point_to (the names of labels.csv).
std::string_view PhaseName(Phase phase);

/// Which stage-1 output feeds stage 2.
enum class SpottingInput {
  kStateMean = 0,  ///< mu(q_t) of eq. 3 (the paper)
  kPosterior = 1,  ///< the forward-filtered, interpolated direction (`hmm_posterior`)
};

/// How the phase of a frame is decided from the three HMMs.
enum class SpottingDecision {
  /// Eq. 6: argmax over the classes of the window log-likelihood (the paper).
  kWindow = 0,
  /// The three HMMs joined into one network (class switches only between a class's states and
  /// the first state of another, with the switch and dwell statistics of the training labels),
  /// forward-filtered one model frame at a time; phase = the class holding most of the filtered
  /// probability. No window lag, and the label grammar (move_to, then point_to) is used.
  kNetwork = 1,
};

/// The class-switch statistics of the network decision, from the training labels.
struct PhaseNetworkOptions {
  /// Mean length of a labelled segment per class (index = Phase), seconds; > 0.
  std::array<double, 3> mean_segment_s{2.0, 0.5, 1.0};
  /// P(next class | the current segment ends), row = current class; diagonal 0, rows sum to 1.
  std::array<std::array<double, 3>, 3> switch_probability{
      {{0.0, 1.0, 0.0}, {0.1, 0.0, 0.9}, {1.0, 0.0, 0.0}}};
  /// Per-frame emission log-densities are multiplied by this before filtering (a temperature:
  /// < 1 makes the filter trust the switch statistics more than single frames).
  double emission_weight = 0.5;
  /// Floor added to every class switch (and renormalised), so an unseen switch is not impossible.
  double switch_floor = 1e-3;
};

struct SpottingOptions {
  /// Stage-1 output the features are made from (a property of the trained model). The paper
  /// feeds mu(q_t) (kStateMean); the posterior direction moves smoothly instead of in grid steps:
  /// leave-one-subject-out PRR 84.05 -> 84.88 %, Move_To recall 63.1 -> 67.5 % (docs/results.md).
  SpottingInput input = SpottingInput::kPosterior;
  double model_fps = 10.0;  ///< rate the window is resampled to, frames/s (paper: ~10)
  double window_s = 0.5;    ///< window length, seconds (paper: 5 frames at 10 frames/s)
  int states = 3;           ///< per HMM (paper: 3, left-right)
  int components = 2;       ///< Gaussians per state (paper: 2)
  /// Gaussians per state of each class's HMM (index = Phase); 0 = `components` (the paper: 2 for
  /// every class). Non_gesture gathers rest and several idle actions (scratching the head,
  /// waving, a hand on the chest, clasped hands), a multi-modal class. The three HMMs keep
  /// `states` states. 8, 4, 2, chosen on an inner leave-one-subject-out split of s01-s06 (seventh
  /// session), gives leave-one-subject-out PRR 85.29 -> 86.61 %, Move_To recall 69.0 -> 69.7 %
  /// (docs/results.md); since the cascade reuses the emissions of the columns a sliding window
  /// repeats, its per-tick decision takes 4-8 us (<= 10 us). {0, 0, 0}: the paper's 2 everywhere.
  std::array<int, kPhaseCount> class_components{8, 4, 2};
  CovarianceType covariance_type = CovarianceType::kFull;
  /// Covariance floor, m^2 for positions and (m/s)^2 for velocities (1e-4 = 1 cm, 1 cm/s).
  double covariance_floor = 1e-4;
  double self_transition = 0.5;  ///< a_ii of the initial left-right model before Baum-Welch
  int max_iterations = 20;       ///< Baum-Welch (20: LOSO within its time budget)
  double tolerance = 1e-5;       ///< Baum-Welch gain per frame, nats
  std::uint64_t seed = 1;        ///< k-means initialisation
  /// Per-class log prior added to the window log-likelihoods before the argmax (index = Phase).
  /// Zero = the paper's maximum-likelihood decision (eq. 6); training can set the log of each
  /// class's share of labelled frames (a maximum a-posteriori decision).
  std::array<double, 3> log_prior{0.0, 0.0, 0.0};
  /// Append the observed hand (3 rows) to the paper's 6 features; see the file comment.
  bool observed_hand = true;
  /// Append the observed hand's velocity (3 rows, m/s) after it; needs observed_hand.
  /// Leave-one-subject-out on the seed-1 corpus: PRR 0.755 -> 0.807 (docs/results.md).
  bool observed_velocity = true;
  /// Append the observed hand's distance from the shoulder |hand - shoulder| (1 row, metres):
  /// a stretched arm against a hand held at the body. Needs observed_hand. Off: leave-one-subject-
  /// out PRR 84.88 -> 84.73 % with it (docs/results.md).
  bool observed_extension = false;
  /// Append the observed hand's speed |v| (1 row, m/s, the norm of the observed velocity rows):
  /// a Gaussian on the velocity cannot say "fast in any direction". Needs observed_velocity.
  /// Leave-one-subject-out alone: PRR 84.88 -> 85.29 %, Move_To recall 67.5 -> 69.0 %.
  bool observed_speed = true;
  /// Look one model frame ahead: the window ends one model frame before the newest sample, and
  /// each column gets the observed hand's velocity over the next model frame (3 rows, m/s), so
  /// the first frame of a movement (whose backward velocity is still ~0) shows it. The decision
  /// is about a frame one model frame older (CascadeOptions::decision_lag_s counts on top).
  /// Needs observed_velocity.
  bool observed_lookahead = true;
  /// Model frames observed_lookahead looks ahead, 1..kMaxLookaheadFrames: the window ends this
  /// many model frames before the newest sample and each column gets the velocities over each of
  /// the next this many frames (3 rows per frame, nearest first). Each frame is part of
  /// CascadeOptions::decision_lag_s. 1: the ninth session's shipped models.
  int lookahead_frames = 1;
  static constexpr int kMaxLookaheadFrames = 3;
  /// kNetwork by default: PRR 0.747 -> 0.773 on the seed-1 corpus (docs/results.md).
  SpottingDecision decision = SpottingDecision::kNetwork;
  PhaseNetworkOptions network;  ///< used when decision == kNetwork

  /// Rows of a feature column: 6, 9 with observed_hand, 12 with observed_velocity too, plus one
  /// row each for observed_extension and observed_speed.
  int feature_dim() const {
    return 6 + (observed_hand ? 3 : 0) + (observed_velocity ? 3 : 0) +
           (observed_extension ? 1 : 0) + (observed_speed ? 1 : 0) + 3 * ahead_frames();
  }
  /// Model frames the window looks ahead: lookahead_frames with observed_lookahead, else 0.
  int ahead_frames() const { return observed_lookahead ? lookahead_frames : 0; }
  /// Gaussians per state of class `c`'s HMM: class_components[c], or `components` when 0.
  int components_of(Phase c) const {
    const int k = class_components[static_cast<int>(c)];
    return k > 0 ? k : components;
  }
  /// Window length in model frames: round(window_s * model_fps), at least 2.
  int window_frames() const;
  /// @throws std::invalid_argument naming the first bad field.
  void Validate() const;
};

struct SpottingTrainingSummary {
  std::array<int, kPhaseCount> windows{};  ///< training windows per class
  std::array<BaumWelchSummary, kPhaseCount> baum_welch;
  std::string BriefReport() const;
};

class SpottingModel {
 public:
  SpottingModel() = default;
  /// @throws std::invalid_argument unless each HMM has options.feature_dim() dimensions.
  SpottingModel(const SpottingOptions& options, std::array<Hmm, kPhaseCount> models);
  /// Baum-Welch on isolated windows per class (index = Phase), each feature_dim x window_frames.
  /// @throws std::invalid_argument if a class has no window.
  static SpottingModel Train(const std::array<std::vector<Sequence>, kPhaseCount>& windows,
                             const SpottingOptions& options,
                             SpottingTrainingSummary* summary = nullptr);

  const SpottingOptions& options() const { return options_; }
  const std::array<Hmm, kPhaseCount>& models() const { return models_; }
  /// log p(O | lambda_C) for each class (eq. 7-8).
  std::array<double, kPhaseCount> LogLikelihoods(const Sequence& window) const;
  /// The same in the caller's buffers (one per class; allocation-free once sized).
  std::array<double, kPhaseCount> LogLikelihoods(
      const Sequence& window, std::array<Hmm::Workspace, kPhaseCount>* workspaces) const;
  /// C_max = argmax_C p(O | lambda_C) + log_prior_C (eq. 6 when the prior is zero).
  Phase Classify(const std::array<double, kPhaseCount>& log_likelihoods) const;

 private:
  SpottingOptions options_;
  std::array<Hmm, kPhaseCount> models_;
};

/// The network decision (SpottingDecision::kNetwork): the three left-right HMMs' states joined
/// into one HMM of 3 x states states and forward-filtered on the newest feature column of each
/// model frame. Within a class the trained transitions hold; from every state of class c the
/// segment ends with probability 1 / (mean_segment_s[c] * model_fps) (at most 0.9) and moves to
/// the first state of class c' with switch_probability[c][c'].
///
/// With `lag_frames` L > 0 the decision is fixed-lag smoothed: after model frame t it is about
/// frame t - L, P(q_(t-L) | o_1..o_t) (the forward variables of t - L times the backward
/// variables over the L newer frames), so a phase change is seen with the frames that follow it,
/// at the price of L model frames of latency. Right after Reset the decision is about the oldest
/// frame since (lag() ticks back, fewer than L).
class PhaseFilter {
 public:
  /// `model` must outlive the filter. @throws std::invalid_argument on bad network options or a
  /// negative lag.
  explicit PhaseFilter(const SpottingModel* model, int lag_frames = 0);
  /// Back to the first state of non_gesture.
  void Reset();
  /// One model frame at `time_s`: `column` is the newest feature column (feature_dim rows,
  /// finite). Returns the class of largest (smoothed) probability of the frame lag() frames back;
  /// `posterior` gets the three class probabilities when non-null.
  Phase Update(const Eigen::Ref<const Eigen::VectorXd>& column,
               std::array<double, kPhaseCount>* posterior = nullptr, double time_s = 0.0);
  /// The same as Update(newest column of the window), bit-identical, for a window the model has
  /// just scored into `scored` (SpottingModel::LogLikelihoods with workspaces): the newest
  /// column's per-state log densities are taken from there instead of evaluating the mixtures
  /// again. @throws std::invalid_argument if a workspace does not hold a scored window.
  Phase UpdateFromScored(const std::array<Hmm::Workspace, kPhaseCount>& scored,
                         std::array<double, kPhaseCount>* posterior = nullptr, double time_s = 0.0);
  /// One model frame without an observation (the hand unseen): the transitions alone move the
  /// filtered probability (a missing observation's likelihood is 1). Returns as Update.
  Phase Predict(std::array<double, kPhaseCount>* posterior = nullptr, double time_s = 0.0);
  /// Model frames between the newest one and the one the last decision is about (0..L).
  int lag() const { return std::max(0, std::min(count_ - 1, lag_frames_)); }
  /// The time_s given with the frame the last decision is about.
  double decided_time_s() const;
  /// The joined transition matrix (rows sum to 1), for tests.
  const Eigen::MatrixXd& transition() const { return transition_; }

 private:
  // The forward step on log_b_ (filled by the caller), then Push.
  Phase Step(std::array<double, kPhaseCount>* posterior, double time_s);
  // Stores the newest filtered vector alpha_, its scaled emissions and its time, then decides.
  Phase Push(const Eigen::VectorXd& scaled_emission, double time_s,
             std::array<double, kPhaseCount>* posterior);

  const SpottingModel* model_;
  int lag_frames_ = 0;
  int states_per_class_ = 0;
  Eigen::MatrixXd transition_;
  Eigen::VectorXd alpha_;
  Eigen::VectorXd predicted_;
  Eigen::VectorXd log_b_;
  Eigen::VectorXd emission_;  // exp(weighted log b - max) of the newest frame
  Eigen::VectorXd ones_;
  // The last lag_frames + 1 frames' filtered vectors, scaled emissions and times (a ring from
  // newest_).
  std::vector<Eigen::VectorXd> alphas_;
  std::vector<Eigen::VectorXd> emissions_;
  std::vector<double> times_;
  int newest_ = -1;
  int count_ = 0;  // frames since Reset, capped at lag_frames + 1
  Eigen::VectorXd beta_, scratch_, gamma_;
};

/// Online resampler of the stage-1 hand onto the model's time grid. The window ends at the
/// latest pushed time; samples at t_end - k / model_fps are interpolated linearly in time.
class FeatureWindow {
 public:
  /// `extra_dim` interpolated rows follow the 6 position/velocity rows, then the velocities
  /// (per second) of the first `extra_velocity_dim` of them; with `extra_norm` the norm of the
  /// first 3 extra rows (needs extra_dim >= 3), with `extra_speed` the norm of the first 3 extra
  /// velocity rows (needs extra_velocity_dim >= 3), one row each.
  FeatureWindow(double model_fps, int window_frames, int extra_dim = 0, int extra_velocity_dim = 0,
                bool extra_norm = false, bool extra_speed = false, int lookahead_frames = 0);
  /// With `lookahead_frames` k > 0 the window ends k model frames before the newest sample and
  /// the forward velocities of the first extra_velocity_dim extra rows over each of the next k
  /// frames follow as the last rows (nearest frame first).
  int lookahead_frames() const { return lookahead_; }
  void Reset();
  /// Appends one stage-1 position (arm frame, metres) and the extra rows. Times must increase; a
  /// time that does not (a repeated frame) and non-finite values are ignored.
  void Push(double time_s, const Eigen::Vector3d& position_arm,
            const Eigen::Ref<const Eigen::VectorXd>& extra = Eigen::VectorXd());
  /// (6 + extra_dim + extra_velocity_dim + extra_norm + extra_speed) x window_frames features, or
  /// nullopt while the history is too short.
  std::optional<Sequence> Window() const;
  /// The same into `features` (resized only when its shape differs: allocation-free online);
  /// false, `features` untouched, while the history is too short.
  bool WindowInto(Sequence* features) const;
  double model_fps() const { return model_fps_; }
  int window_frames() const { return window_frames_; }

 private:
  using Sample = std::pair<double, Eigen::VectorXd>;  // time, then [position (3), extra]
  // The history's i-th oldest sample.
  Sample& At(std::size_t i) { return ring_[(head_ + i) % ring_.size()]; }
  const Sample& At(std::size_t i) const { return ring_[(head_ + i) % ring_.size()]; }

  double model_fps_;
  int window_frames_;
  int extra_dim_;
  int extra_velocity_dim_;
  bool extra_norm_;
  bool extra_speed_;
  int lookahead_;  // model frames
  // The history, a ring of size_ samples from head_: grows to its steady size once, then Push
  // allocates nothing.
  std::vector<Sample> ring_;
  mutable Eigen::MatrixXd resampled_;  // WindowInto's scratch: positions at the window's times
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace pointing::hmm
