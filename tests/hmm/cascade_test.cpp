#include "hmm/cascade.h"

#include "hmm/model_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace pointing::hmm {
namespace {

BodyFrame Person(double t, const Eigen::Vector3d& right_hand) {
  BodyFrame f;
  f.time_s = t;
  f.head_camera = Eigen::Vector3d(0.0, -0.3, 3.0);
  f.left_hand_camera = Eigen::Vector3d(0.2, 0.45, 3.05);  // hanging: the person's left = camera +x
  f.right_hand_camera = right_hand;
  return f;
}

TEST(BodyEstimator, FacingTheCameraPutsTheRightShoulderAtMinusX) {
  BodyEstimator b;
  const auto e = b.Update(Person(0.0, Eigen::Vector3d(-0.2, 0.45, 3.05)));
  ASSERT_TRUE(e.has_value());
  EXPECT_LT(e->right_shoulder_camera.x(), e->left_shoulder_camera.x());
  EXPECT_NEAR(e->camera_R_body.col(2).z(), -1.0, 1e-9);  // forward = towards the camera
  EXPECT_NEAR(e->camera_R_body.col(0).x(), -1.0, 1e-9);  // the person's right = camera -x
  EXPECT_NEAR(e->arm_length_m, 0.386 * 1.70, 1e-12);
}

TEST(BodyEstimator, PicksTheRaisedHandWithHysteresis) {
  BodyEstimator b;
  // Left hand raised forward (towards the camera), right hanging.
  BodyFrame f = Person(0.0, Eigen::Vector3d(-0.2, 0.45, 3.05));
  f.left_hand_camera = Eigen::Vector3d(0.25, -0.15, 2.4);
  EXPECT_EQ(b.Update(f)->pointing_hand, Hand::kLeft);
  // Both about equally low: keep the left.
  f.left_hand_camera = Eigen::Vector3d(0.2, 0.45, 3.05);
  EXPECT_EQ(b.Update(f)->pointing_hand, Hand::kLeft);
  const auto mirrored = b.Update(f)->camera_R_arm;
  EXPECT_NEAR(mirrored.col(0).x(), 1.0, 1e-9);  // outward for the left arm = camera +x
}

// Stereo depth noise on a still head is averaged out of the head the shoulders are placed from;
// a jump beyond head_reset_distance_m restarts the filter; frames that do not advance hold it.
TEST(BodyEstimator, HeadFilterAveragesDepthNoiseAndRestartsAfterAJump) {
  BodyEstimator filtered;  // head_time_constant_s = 1 s
  BodyOptions raw_options;
  raw_options.head_time_constant_s = 0.0;
  BodyEstimator raw(raw_options);
  const Eigen::Vector3d hand(-0.2, 0.45, 3.05);
  double worst_filtered = 0.0;
  for (int i = 0; i < 60; ++i) {
    BodyFrame f = Person(0.1 * i, hand);
    f.head_camera->z() += (i % 2 == 0 ? 0.1 : -0.1);  // +-10 cm depth noise around 3 m
    const auto e = filtered.Update(f);
    const auto r = raw.Update(f);
    ASSERT_TRUE(e && e->head_camera && r && r->head_camera);
    EXPECT_LT((*r->head_camera - *f.head_camera).norm(), 1e-12);  // 0 s: the raw head
    if (i >= 40) worst_filtered = std::max(worst_filtered, std::abs(e->head_camera->z() - 3.0));
    // The shoulders follow the head they were placed from.
    EXPECT_NEAR((e->right_shoulder_camera - *e->head_camera).norm(),
                (r->right_shoulder_camera - *r->head_camera).norm(), 1e-9);
  }
  // An EMA with alpha = 1 - exp(-0.1) leaves 0.1 * alpha / (2 - alpha) = 5 mm of a +-10 cm
  // alternation (plus the decayed start offset of 10 cm * exp(-4) = 1.8 mm by frame 40).
  EXPECT_LT(worst_filtered, 0.01);
  // A frame that does not advance sees the held head.
  BodyFrame moved = Person(6.0, hand);
  moved.head_camera->x() += 0.2;
  const Eigen::Vector3d before = *filtered.Update(moved, /*advance=*/false)->head_camera;
  EXPECT_LT(std::abs(before.x() - 0.0), 0.01);
  // One metre away (the person walked, or another person): restart at the raw head.
  BodyFrame jumped = Person(6.1, hand);
  jumped.head_camera->x() += 1.0;
  EXPECT_LT((*filtered.Update(jumped)->head_camera - *jumped.head_camera).norm(), 1e-12);
}

// SEPO's protocol: the other hand raised over the shoulder confirms and does not take over.
TEST(BodyEstimator, UnderSepoTheConfirmingRaisedHandIsNotThePointingHand) {
  BodyFrame f = Person(0.0, Eigen::Vector3d(-0.35, 0.0, 2.5));  // right arm pointing forward-down
  f.left_hand_camera = Eigen::Vector3d(0.3, -0.75, 3.0);        // left hand high over the head
  BodyEstimator plain;
  EXPECT_EQ(plain.Update(f)->pointing_hand, Hand::kLeft);  // the more raised hand
  BodyOptions o;
  o.confirming_raise_deg = kSepoConfirmingRaiseDeg;
  BodyEstimator sepo(o);
  o.handedness = Hand::kLeft;
  BodyEstimator sepo_left_prior(o);
  EXPECT_EQ(sepo.Update(f)->pointing_hand, Hand::kRight);
  EXPECT_EQ(sepo_left_prior.Update(f)->pointing_hand, Hand::kRight);
  // Both over the shoulder (pointing high and confirming): the chosen hand is held.
  f.right_hand_camera = Eigen::Vector3d(-0.3, -0.6, 2.6);
  EXPECT_EQ(sepo.Update(f)->pointing_hand, Hand::kRight);
  // One hand high, the other hanging: pointing high (a poster's top row), not a confirmation.
  f.right_hand_camera = Eigen::Vector3d(-0.2, 0.45, 3.05);
  EXPECT_EQ(sepo.Update(f)->pointing_hand, Hand::kLeft);
  // Without a raise the ordinary rule holds: the left hand pointing forward is kept.
  f.left_hand_camera = Eigen::Vector3d(0.35, -0.2, 2.3);
  f.right_hand_camera = Eigen::Vector3d(-0.2, 0.45, 3.05);  // hanging
  EXPECT_EQ(sepo.Update(f)->pointing_hand, Hand::kLeft);
}

// SEPO's wall: the pointing hand goes up first (the top of a poster), then the other rises to
// confirm; on its way up the confirming hand must not take over.
TEST(BodyEstimator, UnderSepoAHandPointingHighStaysPointingWhileTheOtherRises) {
  BodyOptions o;
  o.confirming_raise_deg = kSepoConfirmingRaiseDeg;
  BodyEstimator sepo(o);
  BodyFrame f = Person(0.0, Eigen::Vector3d(-0.2, 0.45, 3.05));  // both hanging
  f.left_hand_camera = Eigen::Vector3d(0.2, 0.45, 3.05);
  EXPECT_EQ(sepo.Update(f)->pointing_hand, Hand::kRight);
  f.left_hand_camera = Eigen::Vector3d(0.2, 0.45, 3.05);
  f.right_hand_camera = Eigen::Vector3d(-0.35, -0.75, 2.7);  // right pointing high (> 110 deg)
  f.time_s = 0.1;
  EXPECT_EQ(sepo.Update(f)->pointing_hand, Hand::kRight);
  // The left hand on its way up: forward at shoulder height (~90 deg), below the raise angle.
  f.left_hand_camera = Eigen::Vector3d(0.3, -0.1, 2.45);
  f.time_s = 0.2;
  EXPECT_EQ(sepo.Update(f)->pointing_hand, Hand::kRight);
  // Both high (confirming), then the left comes down again: the right still points.
  f.left_hand_camera = Eigen::Vector3d(0.3, -0.75, 3.0);
  f.time_s = 0.3;
  EXPECT_EQ(sepo.Update(f)->pointing_hand, Hand::kRight);
  f.left_hand_camera = Eigen::Vector3d(0.3, -0.1, 2.45);
  f.time_s = 0.4;
  EXPECT_EQ(sepo.Update(f)->pointing_hand, Hand::kRight);
  // Without the history (a fresh estimator, the right hand already high when the left is seen
  // rising), the ordinary SEPO rule applies: the raised hand confirms.
  BodyEstimator fresh(o);
  EXPECT_EQ(fresh.Update(f)->pointing_hand, Hand::kLeft);
}

TEST(Cascade, MissingAndNanPartsAreCarriedNeverPropagated) {
  auto stage1 = std::make_shared<const HemisphereModel>(HemisphereModel::Prior());
  Cascade c(stage1, nullptr);
  CascadeOutput out;
  for (int i = 0; i < 10; ++i) out = c.Process(Person(0.1 * i, Eigen::Vector3d(-0.25, -0.2, 2.5)));
  ASSERT_TRUE(out.ray_camera.has_value());
  EXPECT_FALSE(out.carried);
  EXPECT_NEAR(out.ray_camera->direction_camera.norm(), 1.0, 1e-12);
  const int state = out.state;
  BodyFrame nan_frame = Person(1.0, Eigen::Vector3d(NAN, 0.0, 3.0));
  nan_frame.left_hand_camera.reset();
  out = c.Process(nan_frame);
  EXPECT_TRUE(out.carried);
  EXPECT_EQ(out.state, state);
  ASSERT_TRUE(out.mapped_hand_camera.has_value());
  EXPECT_TRUE(out.mapped_hand_camera->allFinite());
  BodyFrame no_head = Person(1.1, Eigen::Vector3d(-0.25, -0.2, 2.5));
  no_head.head_camera = Eigen::Vector3d(NAN, NAN, NAN);
  out = c.Process(no_head);
  EXPECT_TRUE(out.carried);
  out = c.Process(Person(1.2, Eigen::Vector3d(-0.25, -0.2, 2.5)));
  EXPECT_FALSE(out.carried);
  EXPECT_TRUE(out.mapped_hand_camera->allFinite());
  EXPECT_TRUE(out.window.has_value() && out.window->allFinite());
}

// Models trained without shoulder columns ignore the input's shoulders: the outputs are those of
// the same frames without them. Models trained with them take them as the body's shoulders.
TEST(Cascade, TheInputsShouldersCountOnlyForModelsTrainedWithThem) {
  HemisphereModel with = HemisphereModel::Prior();
  with.set_shoulder_columns(true);
  Cascade head_placed(std::make_shared<const HemisphereModel>(HemisphereModel::Prior()), nullptr);
  Cascade bare(std::make_shared<const HemisphereModel>(HemisphereModel::Prior()), nullptr);
  Cascade columns(std::make_shared<const HemisphereModel>(with), nullptr);
  const Eigen::Vector3d right_shoulder(-0.18, -0.02, 3.08);  // 8 cm lower than the head places it
  int windows = 0;
  for (int i = 0; i < 12; ++i) {
    const BodyFrame plain = Person(0.1 * i, Eigen::Vector3d(-0.25 - 0.02 * i, -0.2, 2.5));
    BodyFrame shouldered = plain;
    shouldered.left_shoulder_camera = Eigen::Vector3d(0.18, -0.02, 3.08);
    shouldered.right_shoulder_camera = right_shoulder;
    const CascadeOutput a = head_placed.Process(shouldered), b = bare.Process(plain);
    const CascadeOutput c = columns.Process(shouldered);
    EXPECT_FALSE(a.shoulder_columns);
    EXPECT_TRUE(c.shoulder_columns);
    ASSERT_TRUE(a.body && b.body && c.body);
    EXPECT_EQ(a.body->shoulder_camera, b.body->shoulder_camera);
    EXPECT_FALSE(a.body->shoulder_observed);
    EXPECT_EQ(a.state, b.state);
    ASSERT_EQ(a.mapped_hand_posterior_camera.has_value(),
              b.mapped_hand_posterior_camera.has_value());
    if (a.mapped_hand_posterior_camera) {
      EXPECT_EQ(*a.mapped_hand_posterior_camera, *b.mapped_hand_posterior_camera);
    }
    ASSERT_EQ(a.window.has_value(), b.window.has_value());
    if (a.window) {
      EXPECT_EQ(*a.window, *b.window);
      ++windows;
    }
    EXPECT_TRUE(c.body->shoulder_observed);
    EXPECT_TRUE(c.body->shoulder_camera.isApprox(right_shoulder, 1e-12));
    EXPECT_GT((c.body->shoulder_camera - a.body->shoulder_camera).norm(), 0.05);
  }
  EXPECT_GT(windows, 3);  // the features compared, not only the body
}

// The mapped hands lie on the sphere of direction_radius arm lengths around the shoulder, and the
// same state gives the same direction from the shoulder at any radius.
TEST(Cascade, MappedHandsLieOnTheDirectionSphere) {
  HemisphereOptions wide;
  wide.direction_radius = 2.5;
  Cascade paper(std::make_shared<const HemisphereModel>(HemisphereModel::Prior()), nullptr);
  Cascade far(std::make_shared<const HemisphereModel>(HemisphereModel::Prior(wide)), nullptr);
  CascadeOutput a, b;
  for (int i = 0; i < 10; ++i) {
    const BodyFrame f = Person(0.1 * i, Eigen::Vector3d(-0.25, -0.2, 2.5));
    a = paper.Process(f);
    b = far.Process(f);
  }
  ASSERT_TRUE(a.mapped_hand_camera && b.mapped_hand_camera && a.body && b.body);
  ASSERT_EQ(a.state, b.state);
  const Eigen::Vector3d& shoulder = a.body->shoulder_camera;
  const double arm = a.body->arm_length_m;
  EXPECT_NEAR((*a.mapped_hand_camera - shoulder).norm(), arm, 1e-9);
  EXPECT_NEAR((*b.mapped_hand_camera - shoulder).norm(), 2.5 * arm, 1e-9);
  EXPECT_NEAR((*b.mapped_hand_posterior_camera - shoulder).norm(),
              2.5 * (*a.mapped_hand_posterior_camera - shoulder).norm(), 1e-9);
  EXPECT_TRUE((*b.mapped_hand_camera - shoulder)
                  .normalized()
                  .isApprox((*a.mapped_hand_camera - shoulder).normalized(), 1e-12));
}

TEST(Cascade, CarriedOutputsExpireAfterResetAfter) {
  auto stage1 = std::make_shared<const HemisphereModel>(HemisphereModel::Prior());
  CascadeOptions options;
  options.reset_after_s = 1.0;
  Cascade c(stage1, nullptr, options);
  CascadeOutput out;
  for (int i = 0; i < 10; ++i) out = c.Process(Person(0.1 * i, Eigen::Vector3d(-0.25, -0.2, 2.5)));
  ASSERT_TRUE(out.ray_camera && out.mapped_hand_camera);
  const Hand hand = out.pointing_hand;
  // Both hands gone (down behind the body, or the person left): held for reset_after_s...
  BodyFrame gone = Person(1.0, Eigen::Vector3d::Zero());
  gone.left_hand_camera.reset();
  gone.right_hand_camera.reset();
  for (double t = 1.0; t <= 1.85; t += 0.1) {
    gone.time_s = t;
    out = c.Process(gone);
    EXPECT_TRUE(out.carried);
    EXPECT_TRUE(out.ray_camera && out.mapped_hand_camera) << "t " << t;
    EXPECT_EQ(out.pointing_hand, hand);
  }
  // ...then nothing is held.
  gone.time_s = 2.0;
  out = c.Process(gone);
  EXPECT_TRUE(out.carried);
  EXPECT_FALSE(out.ray_camera || out.ray_posterior_camera || out.mapped_hand_camera ||
               out.mapped_hand_posterior_camera || out.log_likelihoods);
  EXPECT_EQ(out.phase, Phase::kNonGesture);
  EXPECT_EQ(out.state, -1);
  EXPECT_EQ(out.pointing_hand, Hand::kNone);
  // The hand back: a fresh start.
  out = c.Process(Person(2.1, Eigen::Vector3d(-0.25, -0.2, 2.5)));
  EXPECT_FALSE(out.carried);
  EXPECT_TRUE(out.ray_camera.has_value());
}

// With the network decision and a lag, each decision is about the model tick decision_lag_s
// before the frame (once the filter has that much history), and the phase of a frame whose hand
// is unseen still steps on the model clock; with lag 0 it is about the frame itself.
TEST(Cascade, DecisionIsAboutTheFrameDecisionLagEarlier) {
  auto stage1 = std::make_shared<const HemisphereModel>(
      LoadHemisphereModel(POINTING_SOURCE_DIR "/models/hemisphere.yml"));
  auto stage2 = std::make_shared<const SpottingModel>(
      LoadSpottingModel(POINTING_SOURCE_DIR "/models/spotting.yml"));
  ASSERT_EQ(stage2->options().decision, SpottingDecision::kNetwork);
  ASSERT_TRUE(stage2->options().observed_lookahead);  // one model frame of the lag
  for (double lag_s : {0.1, 0.2, 0.3}) {
    CascadeOptions options;
    options.decision_lag_s = lag_s;
    Cascade c(stage1, stage2, options);
    const int window = stage2->options().window_frames();
    for (int i = 0; i < 30; ++i) {
      const double t = 0.1 * i;
      BodyFrame f = Person(t, Eigen::Vector3d(-0.25 - 0.01 * i, -0.2, 2.5));
      if (i == 20) f.right_hand_camera.reset();  // carried: the phase still steps
      const CascadeOutput out = c.Process(f);
      // Filter steps so far: one per tick from the first full window on (one frame later with
      // lookahead), each about the tick before.
      const int steps = i - window;
      if (steps <= 0) {
        EXPECT_DOUBLE_EQ(out.phase_time_s, t) << i;
        continue;
      }
      const int back = 1 + std::min(steps - 1, static_cast<int>(std::lround(lag_s * 10)) - 1);
      EXPECT_NEAR(out.phase_time_s, t - 0.1 * back, 1e-9) << "lag " << lag_s << " frame " << i;
    }
  }
  CascadeOptions bad;
  bad.decision_lag_s = -0.1;
  EXPECT_THROW(Cascade(stage1, stage2, bad), std::invalid_argument);
  bad.decision_lag_s = 0.0;  // less than the lookahead's one model frame
  EXPECT_THROW(Cascade(stage1, stage2, bad), std::invalid_argument);
}

// A window that looks k model frames ahead is about the frame k ticks back.
TEST(Cascade, LookaheadWindowIsAboutTheFrameItsFramesBack) {
  auto stage1 = std::make_shared<const HemisphereModel>(HemisphereModel::Prior());
  for (int k : {1, 2, 3}) {
    SpottingOptions window;
    window.lookahead_frames = k;
    Cascade c(stage1, nullptr, {}, window);
    int windows = 0;
    for (int i = 0; i < 20; ++i) {
      const double t = 0.1 * i;
      const CascadeOutput out = c.Process(Person(t, Eigen::Vector3d(-0.3, 0.1 - 0.01 * i, 2.7)));
      if (!out.window) continue;
      ++windows;
      EXPECT_NEAR(out.window_time_s, t - 0.1 * k, 1e-9) << "k " << k << " frame " << i;
      EXPECT_EQ(out.window->rows(), 13 + 3 * k);
    }
    EXPECT_EQ(windows, 20 - window.window_frames() - k) << "k " << k;
  }
}

// A 10 frames/s camera's timestamps jitter (here +-20 ms): every frame is still a model tick.
TEST(Cascade, TimestampJitterAtTheModelRateSkipsNoTick) {
  auto stage1 = std::make_shared<const HemisphereModel>(HemisphereModel::Prior());
  Cascade c(stage1, nullptr);
  const double jitter_s[] = {0.0, -0.02, 0.015, -0.01, 0.02, -0.018, 0.005, 0.019, -0.02, 0.0};
  int windows = 0;
  for (int k = 0; k < 40; ++k) {
    const double t = 100.0 + 0.1 * k + jitter_s[k % 10];
    const CascadeOutput out = c.Process(Person(t, Eigen::Vector3d(-0.3, 0.1 - 0.01 * k, 2.7)));
    if (k >= 10) windows += out.window.has_value();
  }
  EXPECT_EQ(windows, 30);
  // A camera clock that restarts: the model clock follows (stage 1 keeps stepping).
  auto sweep = [](int k) {
    return Eigen::Vector3d(-0.3 - 0.05 * k, 0.45 - 0.1 * k, 3.0 - 0.05 * k);
  };
  const int state = c.Process(Person(0.0, sweep(0))).state;
  int changed = 0;
  for (int k = 1; k < 10; ++k) changed += c.Process(Person(0.1 * k, sweep(k))).state != state;
  EXPECT_GT(changed, 0) << "stage 1 froze after the time went back";
}

TEST(Cascade, MappedHandLiesOnTheShoulderSphere) {
  auto stage1 = std::make_shared<const HemisphereModel>(HemisphereModel::Prior());
  Cascade c(stage1, nullptr);
  for (int i = 0; i < 20; ++i) {
    const CascadeOutput out =
        c.Process(Person(0.1 * i, Eigen::Vector3d(-0.3, -0.1 - 0.02 * i, 2.6)));
    ASSERT_TRUE(out.body && out.mapped_hand_camera);
    EXPECT_NEAR((*out.mapped_hand_camera - out.body->shoulder_camera).norm(),
                out.body->arm_length_m, 1e-9);
    EXPECT_NEAR((*out.mapped_hand_posterior_camera - out.body->shoulder_camera).norm(),
                out.body->arm_length_m, 1e-9);
  }
}

// Issue 4 (frame rate): with model_rate_stages (default) the body state, stage 1 and the window
// move only on the model's 10 Hz clock, so a 30 frames/s camera gives exactly the 10 frames/s
// outputs at the instants both see, whatever the frames in between hold (here: a raised left
// hand that would take over, and a crouching head that would pull the height filter).
TEST(Cascade, ThirtyFramesPerSecondGiveTheTenFramesPerSecondOutputsAtSharedInstants) {
  auto stage1 = std::make_shared<const HemisphereModel>(HemisphereModel::Prior());
  CascadeOptions options;
  options.body.floor_point_camera = Eigen::Vector3d(0, 1.2, 3);
  options.body.floor_normal_camera = Eigen::Vector3d(0, -1, 0);
  auto frame_at = [](double t) {  // the right hand sweeps up, the head sways
    BodyFrame f = Person(t, Eigen::Vector3d(-0.3, 0.3 - 0.4 * std::sin(t), 2.9 - 0.2 * t));
    f.head_camera->y() += 0.02 * std::sin(7 * t);
    return f;
  };
  Cascade at10(stage1, nullptr, options), at30(stage1, nullptr, options);
  std::vector<CascadeOutput> out10, out30;
  for (int k = 0; k < 40; ++k) out10.push_back(at10.Process(frame_at(k / 10.0)));
  for (int k = 0; k < 120; ++k) {
    BodyFrame f = frame_at(k / 30.0);
    if (k % 3 != 0) {
      f.left_hand_camera = Eigen::Vector3d(0.35, -0.5, 2.6);  // raised high
      f.head_camera->y() += 0.3;                              // crouching
    }
    out30.push_back(at30.Process(f));
  }
  for (int k = 0; k < 40; ++k) {
    const CascadeOutput &a = out10[k], &b = out30[3 * k];
    ASSERT_TRUE(a.body && b.body && a.mapped_hand_camera && b.mapped_hand_camera) << k;
    EXPECT_EQ(a.pointing_hand, b.pointing_hand) << k;
    EXPECT_EQ(a.state, b.state) << k;
    EXPECT_EQ(a.body->height_m, b.body->height_m) << k;
    EXPECT_EQ(*a.mapped_hand_posterior_camera, *b.mapped_hand_posterior_camera) << k;
    ASSERT_EQ(a.window.has_value(), b.window.has_value()) << k;
    if (a.window) {
      EXPECT_EQ(*a.window, *b.window) << k;
    }
  }
  // Between the ticks the held state is used: the raised left hand did not take over.
  EXPECT_EQ(out30[1].pointing_hand, Hand::kRight);
}

}  // namespace
}  // namespace pointing::hmm
