#include "hmm/spotting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pointing::hmm {
namespace {

Eigen::Vector3d Path(double t) { return Eigen::Vector3d(0.3 * t, std::sin(2.0 * t), 0.1 * t * t); }

TEST(FeatureWindow, SameWindowAtTenThirtyAndFiftyFramesPerSecond) {
  // A smooth trajectory sampled at 10, 30 and 50 frames/s: the windows ending at the same time
  // agree to the linear-interpolation error (small for this curve), and velocities are in m/s.
  const SpottingOptions o;
  std::vector<Sequence> at_end;
  for (double fps : {10.0, 30.0, 50.0}) {
    FeatureWindow w(o.model_fps, o.window_frames());
    std::optional<Sequence> last;
    const int frames = static_cast<int>(std::lround(2.0 * fps));
    for (int i = 0; i <= frames; ++i) {
      w.Push(i / fps, Path(i / fps));
      if (i < frames) continue;
      last = w.Window();
    }
    ASSERT_TRUE(last.has_value());
    at_end.push_back(*last);
  }
  ASSERT_EQ(at_end[0].cols(), 5);
  EXPECT_LT((at_end[0] - at_end[1]).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((at_end[0] - at_end[2]).cwiseAbs().maxCoeff(), 1e-9);
  // Finite difference at 10 frames/s of x = 0.3 t is 0.3 m/s.
  EXPECT_NEAR(at_end[1](3, 4), 0.3, 1e-9);
  EXPECT_TRUE(at_end[0].block(0, 4, 3, 1).isApprox(Path(2.0), 1e-12));
}

// The extra rows' velocities are the same finite difference at the model rate as the stage-1
// position's, whatever the camera rate: a second path pushed as the extra rows gives, in rows
// 9-11, the velocity the 6-row window computes for it in rows 3-5.
TEST(FeatureWindow, ExtraVelocityRowsAreTheFiniteDifferenceOfTheExtraRows) {
  const auto other = [](double t) { return Eigen::Vector3d(std::cos(t), 0.5 * t, -0.2 * t * t); };
  for (double fps : {10.0, 30.0}) {
    FeatureWindow with_extra(10.0, 5, 3, 3);
    FeatureWindow alone(10.0, 5);
    const int frames = static_cast<int>(std::lround(2.0 * fps));
    for (int i = 0; i <= frames; ++i) {
      const double t = i / fps;
      with_extra.Push(t, Path(t), other(t));
      alone.Push(t, other(t));
    }
    const auto w = with_extra.Window();
    const auto a = alone.Window();
    ASSERT_TRUE(w && a);
    ASSERT_EQ(w->rows(), 12);
    EXPECT_LT((w->middleRows(6, 3) - a->topRows(3)).cwiseAbs().maxCoeff(), 1e-12) << fps;
    EXPECT_LT((w->bottomRows(3) - a->middleRows(3, 3)).cwiseAbs().maxCoeff(), 1e-12) << fps;
    // y = 0.5 t moves at 0.5 m/s.
    EXPECT_NEAR((*w)(10, 4), 0.5, 1e-9) << fps;
  }
  EXPECT_THROW(FeatureWindow(10.0, 5, 2, 3), std::invalid_argument);
}

// A lookahead window is the plain window of one model frame earlier, plus the observed hand's
// velocity over the next model frame: column i's forward rows are column i + 1's backward rows,
// and the newest column's reach past the window into the newest sample.
TEST(FeatureWindow, LookaheadRowsAreTheNextFramesVelocity) {
  const auto other = [](double t) { return Eigen::Vector3d(std::cos(t), 0.5 * t, -0.2 * t * t); };
  FeatureWindow ahead(10.0, 5, 3, 3, false, false, true);
  FeatureWindow plain(10.0, 5, 3, 3);
  std::optional<Sequence> previous_plain;
  for (int i = 0; i <= 20; ++i) {
    const double t = i / 10.0;
    ahead.Push(t, Path(t), other(t));
    const auto a = ahead.Window();
    if (a) {
      ASSERT_TRUE(previous_plain.has_value()) << "a lookahead window needs one frame more";
      ASSERT_EQ(a->rows(), 15);
      EXPECT_EQ(a->topRows(12), *previous_plain) << "t " << t;
      for (int c = 0; c + 1 < 5; ++c)
        EXPECT_EQ(a->col(c).tail(3), a->col(c + 1).segment(9, 3)) << "t " << t << " col " << c;
      const Eigen::Vector3d next = (other(t) - other(t - 0.1)) * 10.0;
      EXPECT_LT((a->col(4).tail(3) - next).cwiseAbs().maxCoeff(), 1e-9) << "t " << t;
    }
    plain.Push(t, Path(t), other(t));
    previous_plain = plain.Window();
  }
  EXPECT_TRUE(ahead.Window().has_value());
}

// Two frames ahead: the window is the one-frame lookahead window of the previous frame, plus the
// velocity over the frame after its next.
TEST(FeatureWindow, TwoFrameLookaheadAddsTheFrameAfterNext) {
  const auto other = [](double t) { return Eigen::Vector3d(std::sin(t), 0.3 * t * t, -0.1 * t); };
  FeatureWindow two(10.0, 5, 3, 3, false, false, 2);
  FeatureWindow one(10.0, 5, 3, 3, false, false, 1);
  EXPECT_EQ(two.lookahead_frames(), 2);
  std::optional<Sequence> previous_one;
  int full = 0;
  for (int i = 0; i <= 20; ++i) {
    const double t = i / 10.0;
    two.Push(t, Path(t), other(t));
    if (const auto a = two.Window()) {
      ++full;
      ASSERT_TRUE(previous_one.has_value()) << "two frames ahead need one frame more than one";
      ASSERT_EQ(a->rows(), 18);
      EXPECT_EQ(a->topRows(15), *previous_one) << "t " << t;
      const Eigen::Vector3d after_next = (other(t) - other(t - 0.1)) * 10.0;
      EXPECT_LT((a->col(4).tail(3) - after_next).cwiseAbs().maxCoeff(), 1e-9) << "t " << t;
    }
    one.Push(t, Path(t), other(t));
    previous_one = one.Window();
  }
  EXPECT_EQ(full, 21 - 7);  // 21 pushes; the first window needs 5 + 1 back + 2 ahead samples
}

// The extension and speed rows are the norms of the observed hand (rows 6-8) and of its velocity
// (rows 9-11) in each column, after the 12 rows that stay as they were.
TEST(FeatureWindow, NormRowsAreTheObservedHandsExtensionAndSpeed) {
  const auto other = [](double t) { return Eigen::Vector3d(0.3 + 0.1 * t, -0.4 * t, 0.2); };
  FeatureWindow twelve(10.0, 5, 3, 3);
  FeatureWindow fourteen(10.0, 5, 3, 3, true, true);
  FeatureWindow extension_only(10.0, 5, 3, 3, true, false);
  for (int i = 0; i <= 30; ++i) {
    const double t = i / 30.0;
    twelve.Push(t, Path(t), other(t));
    fourteen.Push(t, Path(t), other(t));
    extension_only.Push(t, Path(t), other(t));
  }
  const auto a = twelve.Window();
  const auto b = fourteen.Window();
  const auto e = extension_only.Window();
  ASSERT_TRUE(a && b && e);
  ASSERT_EQ(b->rows(), 14);
  ASSERT_EQ(e->rows(), 13);
  EXPECT_EQ(b->topRows(12), *a);
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR((*b)(12, i), a->col(i).segment<3>(6).norm(), 1e-12);
    EXPECT_NEAR((*b)(13, i), a->col(i).segment<3>(9).norm(), 1e-12);
    EXPECT_NEAR((*e)(12, i), (*b)(12, i), 1e-12);
    // |(0.1, -0.4, 0)| m/s, a straight line at constant speed.
    EXPECT_NEAR((*b)(13, i), std::hypot(0.1, 0.4), 1e-9);
  }
  EXPECT_THROW(FeatureWindow(10.0, 5, 2, 2, true, false), std::invalid_argument);
  EXPECT_THROW(FeatureWindow(10.0, 5, 3, 0, false, true), std::invalid_argument);
}

TEST(SpottingOptions, ExtraRowsAndClassComponents) {
  SpottingOptions o;
  o.observed_lookahead = false;
  o.observed_speed = false;
  o.observed_extension = true;
  EXPECT_EQ(o.feature_dim(), 13);
  o.observed_speed = true;
  EXPECT_EQ(o.feature_dim(), 14);
  EXPECT_NO_THROW(o.Validate());
  o.observed_velocity = false;
  EXPECT_THROW(o.Validate(), std::invalid_argument);  // speed needs the velocity rows
  o = SpottingOptions{};
  o.class_components = {5, 0, 1};
  EXPECT_EQ(o.components_of(Phase::kNonGesture), 5);
  EXPECT_EQ(o.components_of(Phase::kMoveTo), o.components);
  EXPECT_EQ(o.components_of(Phase::kPointTo), 1);
  o.class_components[1] = -1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(SpottingOptions, ObservedVelocityNeedsTheObservedHand) {
  SpottingOptions o;
  EXPECT_EQ(o.feature_dim(), 16);  // the hand's velocity one model frame ahead
  o.observed_velocity = false;
  EXPECT_THROW(o.Validate(), std::invalid_argument);  // lookahead needs the velocity rows
  o.observed_velocity = true;
  o.observed_lookahead = false;
  EXPECT_EQ(o.feature_dim(), 13);
  o.observed_speed = false;
  EXPECT_EQ(o.feature_dim(), 12);
  o.observed_velocity = false;
  EXPECT_EQ(o.feature_dim(), 9);
  o.observed_hand = false;
  EXPECT_EQ(o.feature_dim(), 6);
  o.observed_velocity = true;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(SpottingModel, LogPriorShiftsTheDecision) {
  SpottingOptions o;
  o.observed_hand = false;
  o.observed_velocity = false;
  o.observed_speed = false;
  o.observed_lookahead = false;
  std::array<Hmm, kPhaseCount> models;
  for (int c = 0; c < 3; ++c)
    models[c] = Hmm(Eigen::VectorXd::Ones(1), Eigen::MatrixXd::Ones(1, 1),
                    {GaussianMixture::Isotropic(Eigen::VectorXd::Zero(6), 1.0)});
  SpottingModel ml(o, models);
  EXPECT_EQ(ml.Classify({-1.0, -0.5, -2.0}), Phase::kMoveTo);
  o.log_prior = {0.0, -1.0, 0.0};
  SpottingModel map(o, models);
  EXPECT_EQ(map.Classify({-1.0, -0.5, -2.0}), Phase::kNonGesture);
}

TEST(FeatureWindow, NoWindowUntilHalfASecondOfHistory) {
  FeatureWindow w(10.0, 5);
  for (int i = 0; i < 5; ++i) {
    w.Push(i * 0.1, Eigen::Vector3d::Zero());
    EXPECT_FALSE(w.Window().has_value()) << i;
  }
  w.Push(0.5, Eigen::Vector3d::Zero());
  EXPECT_TRUE(w.Window().has_value());
  w.Push(0.5, Eigen::Vector3d::Ones());  // repeated time: ignored
  EXPECT_EQ(w.Window()->col(4).head<3>(), Eigen::Vector3d::Zero());
  w.Push(0.6, Eigen::Vector3d(NAN, 0, 0));  // non-finite: ignored
  EXPECT_TRUE(w.Window()->allFinite());
}

// Synthetic 6D windows: still low hand (non_gesture), fast rising (move_to), still raised
// (point_to).
Sequence SyntheticWindow(int cls, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 0.02);
  Sequence w(6, 5);
  for (int t = 0; t < 5; ++t) {
    Eigen::Vector3d p, v;
    if (cls == 0) {
      p = Eigen::Vector3d(0.05, -0.6, 0.1);
      v = Eigen::Vector3d::Zero();
    } else if (cls == 1) {
      p = Eigen::Vector3d(0.2, -0.5 + 0.12 * t, 0.3);
      v = Eigen::Vector3d(0.0, 1.2, 0.3);
    } else {
      p = Eigen::Vector3d(0.3, 0.05, 0.55);
      v = Eigen::Vector3d::Zero();
    }
    for (int k = 0; k < 3; ++k) {
      w(k, t) = p(k) + n(rng);
      w(3 + k, t) = v(k) + 5 * n(rng);
    }
  }
  return w;
}

TEST(SpottingModel, ClassifiesSeparableWindowsAndExposesThreeLikelihoods) {
  std::mt19937_64 rng(8);
  std::array<std::vector<Sequence>, kPhaseCount> train;
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 80; ++i) train[c].push_back(SyntheticWindow(c, rng));
  SpottingTrainingSummary s;
  SpottingOptions o;
  o.observed_hand = false;  // the paper's 6 features
  o.observed_velocity = false;
  o.observed_speed = false;
  o.observed_lookahead = false;
  const SpottingModel m = SpottingModel::Train(train, o, &s);
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(s.windows[c], 80);
    // Left-right topology survives Baum-Welch.
    const Eigen::MatrixXd& a = m.models()[c].transition();
    EXPECT_EQ(a(1, 0), 0.0);
    EXPECT_EQ(a(2, 0), 0.0);
    EXPECT_EQ(a(2, 1), 0.0);
    EXPECT_EQ(a(0, 2), 0.0);
  }
  int correct = 0;
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 50; ++i) {
      const auto ll = m.LogLikelihoods(SyntheticWindow(c, rng));
      for (double v : ll) EXPECT_TRUE(std::isfinite(v));
      correct += m.Classify(ll) == static_cast<Phase>(c);
    }
  EXPECT_GE(correct, 147);  // >= 98 % on clearly separated classes
}

TEST(SpottingOptions, WindowIsDefinedInSeconds) {
  SpottingOptions o;
  EXPECT_EQ(o.window_frames(), 5);  // paper: 5 frames at 10 frames/s
  o.model_fps = 30;
  EXPECT_EQ(o.window_frames(), 15);
  o.window_s = -1;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace pointing::hmm

namespace pointing::hmm {
namespace {

SpottingModel SeparableModel(SpottingDecision decision) {
  std::mt19937_64 rng(8);
  std::array<std::vector<Sequence>, kPhaseCount> train;
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 80; ++i) train[c].push_back(SyntheticWindow(c, rng));
  SpottingOptions o;
  o.observed_hand = false;
  o.observed_velocity = false;
  o.observed_speed = false;
  o.observed_lookahead = false;
  o.decision = decision;
  o.network.emission_weight = 1.0;
  return SpottingModel::Train(train, o);
}

TEST(PhaseFilter, JoinedTransitionsKeepTheTopologyAndRowsSumToOne) {
  const SpottingModel m = SeparableModel(SpottingDecision::kNetwork);
  const PhaseFilter f(&m);
  const Eigen::MatrixXd& a = f.transition();
  ASSERT_EQ(a.rows(), 9);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(a.row(i).sum(), 1.0, 1e-12) << i;
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j) {
      const bool same_class = i / 3 == j / 3;
      // Left-right inside a class; only the first state of another class can be entered.
      if (same_class && j < i) {
        EXPECT_EQ(a(i, j), 0.0) << i << "," << j;
      }
      if (!same_class && j % 3 != 0) {
        EXPECT_EQ(a(i, j), 0.0) << i << "," << j;
      }
      if (!same_class && j % 3 == 0) {
        EXPECT_GT(a(i, j), 0.0) << i << "," << j;
      }
    }
}

TEST(PhaseFilter, EqualsTheForwardAlgorithmOnTheJoinedHmm) {
  // Property: the online filter's class probabilities are the normalised forward variables of
  // the joined 9-state HMM, summed per class.
  const SpottingModel m = SeparableModel(SpottingDecision::kNetwork);
  PhaseFilter f(&m);
  std::vector<GaussianMixture> emissions;
  for (const Hmm& h : m.models())
    for (const auto& e : h.emissions()) emissions.push_back(e);
  Eigen::VectorXd start = f.transition().row(0).transpose();  // one step from state 0
  const Hmm joined(start, f.transition(), emissions);
  std::mt19937_64 rng(3);
  Sequence o(6, 12);
  for (int t = 0; t < 12; ++t) o.col(t) = SyntheticWindow(t < 4 ? 0 : (t < 7 ? 1 : 2), rng).col(2);
  const ForwardResult fw = joined.Forward(o);
  for (int t = 0; t < 12; ++t) {
    std::array<double, kPhaseCount> p{};
    f.Update(o.col(t), &p);
    const Eigen::VectorXd la = fw.log_alpha.col(t);
    const Eigen::VectorXd alpha = (la.array() - la.maxCoeff()).exp();
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(p[c], alpha.segment(3 * c, 3).sum() / alpha.sum(), 1e-9) << t << " " << c;
  }
}

TEST(PhaseFilter, FollowsNonGestureMoveToPointTo) {
  const SpottingModel m = SeparableModel(SpottingDecision::kNetwork);
  PhaseFilter f(&m);
  std::mt19937_64 rng(4);
  int correct = 0, total = 0;
  for (int c : {0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 2, 2, 0, 0, 0, 0}) {
    const Phase p = f.Update(SyntheticWindow(c, rng).col(2));
    correct += p == static_cast<Phase>(c);
    ++total;
  }
  EXPECT_GE(correct, total - 2);  // at most one frame of lag at each of the two switches
  EXPECT_THROW(f.Update(Eigen::VectorXd::Constant(6, NAN)), std::invalid_argument);
}

// The cascade's path (score the window, then step on its newest column's densities) decides
// exactly as Update on the column, on sliding windows with the fixed-lag decision.
TEST(PhaseFilter, UpdateFromTheScoredWindowEqualsUpdate) {
  const SpottingModel m = SeparableModel(SpottingDecision::kNetwork);
  PhaseFilter by_column(&m, 2), by_scored(&m, 2);
  std::array<Hmm::Workspace, kPhaseCount> workspaces;
  std::mt19937_64 rng(5);
  const int frames = m.options().window_frames();
  Sequence stream(6, 30 + frames);
  for (int t = 0; t < stream.cols(); ++t)
    stream.col(t) = SyntheticWindow(t < 12 ? 0 : (t < 18 ? 1 : 2), rng).col(2);
  for (int t = 0; t + frames <= stream.cols(); ++t) {
    const Sequence window = stream.middleCols(t, frames);
    m.LogLikelihoods(window, &workspaces);
    std::array<double, kPhaseCount> a{}, b{};
    EXPECT_EQ(by_scored.UpdateFromScored(workspaces, &b, 0.1 * t),
              by_column.Update(window.col(frames - 1), &a, 0.1 * t));
    EXPECT_EQ(a, b) << "t " << t;  // bit-identical
  }
  EXPECT_THROW(by_scored.UpdateFromScored(std::array<Hmm::Workspace, kPhaseCount>{}),
               std::invalid_argument);
}

// Property: with a lag of L frames the decision after frame t is the forward-backward posterior
// P(q_(t-L) | o_1..o_t) of the joined 9-state HMM (about frame 0 while t < L), summed per class.
TEST(PhaseFilter, FixedLagDecisionEqualsForwardBackwardOnTheJoinedHmm) {
  const SpottingModel m = SeparableModel(SpottingDecision::kNetwork);
  std::vector<GaussianMixture> emissions;
  for (const Hmm& h : m.models())
    for (const auto& e : h.emissions()) emissions.push_back(e);
  std::mt19937_64 rng(9);
  Sequence o(6, 14);
  for (int t = 0; t < 14; ++t) o.col(t) = SyntheticWindow(t < 5 ? 0 : (t < 8 ? 1 : 2), rng).col(2);
  for (int lag : {0, 1, 3}) {
    PhaseFilter f(&m, lag);
    const Hmm joined(f.transition().row(0).transpose(), f.transition(), emissions);
    for (int t = 0; t < 14; ++t) {
      std::array<double, kPhaseCount> p{};
      f.Update(o.col(t), &p);
      const int about = std::max(0, t - lag);
      EXPECT_EQ(f.lag(), t - about);
      const Eigen::MatrixXd gamma = joined.Posteriors(o.leftCols(t + 1));
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(p[c], gamma.col(about).segment(3 * c, 3).sum(), 1e-9)
            << "lag " << lag << " t " << t << " class " << c;
    }
  }
  EXPECT_THROW(PhaseFilter(&m, -1), std::invalid_argument);
}

// Property: a frame without an observation is a frame whose emission is the same for every
// state. Two filters, one given a column that all nine states score equally, one Predict().
TEST(PhaseFilter, PredictIsAnUpdateWhoseEmissionIsTheSameForEveryState) {
  const SpottingModel trained = SeparableModel(SpottingDecision::kNetwork);
  std::array<Hmm, kPhaseCount> flat = trained.models();
  const GaussianMixture same = GaussianMixture::Isotropic(Eigen::VectorXd::Zero(6), 1.0);
  for (Hmm& h : flat)
    h = Hmm(h.initial(), h.transition(), std::vector<GaussianMixture>(h.states(), same));
  const SpottingModel uniform(trained.options(), flat);
  PhaseFilter observed(&uniform), predicted(&uniform);
  std::mt19937_64 rng(6);
  for (int t = 0; t < 25; ++t) {
    std::array<double, kPhaseCount> a{}, b{};
    const Phase pa = observed.Update(SyntheticWindow(t % 3, rng).col(2), &a);
    const Phase pb = predicted.Predict(&b);
    EXPECT_EQ(pa, pb) << t;
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], 1e-12) << t << " " << c;
  }
}

// Without observations the grammar alone moves the phase: from move_to on to point_to (its
// likeliest successor), and the probabilities stay a distribution.
TEST(PhaseFilter, PredictFromMoveToReachesPointTo) {
  const SpottingModel m = SeparableModel(SpottingDecision::kNetwork);
  PhaseFilter f(&m);
  std::mt19937_64 rng(5);
  for (int c : {0, 0, 0, 1, 1, 1}) f.Update(SyntheticWindow(c, rng).col(2));
  std::array<double, kPhaseCount> p{};
  ASSERT_EQ(f.Update(SyntheticWindow(1, rng).col(2), &p), Phase::kMoveTo);
  bool reached = false;
  for (int t = 0; t < 20 && !reached; ++t) {
    reached = f.Predict(&p) == Phase::kPointTo;
    EXPECT_NEAR(p[0] + p[1] + p[2], 1.0, 1e-12);
  }
  EXPECT_TRUE(reached);
}

TEST(SpottingOptions, NetworkRowsMustSumToOne) {
  SpottingOptions o;
  o.network.switch_probability[1] = {0.5, 0.0, 0.6};
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = SpottingOptions{};
  o.network.mean_segment_s[2] = 0.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace pointing::hmm
