// StreamPairer: pairs by timestamp, never mixes, counts what it drops.
#include "capture/pairing.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace pointing::capture {
namespace {

/// A 1x1 image carrying an id, so a test can tell which images were paired.
TimedImage Tagged(int id, double time_s) {
  return {cv::Mat(1, 1, CV_32SC1, cv::Scalar(id)), time_s};
}
int Id(const TimedImage& image) { return image.image.at<int>(0, 0); }

TEST(StreamPairer, PairsSimultaneousStreamsCompletely) {
  StreamPairer pairer(0.005);
  int pairs = 0;
  for (int i = 0; i < 100; ++i) {
    pairer.PushLeft(Tagged(i, i / 30.0));
    pairer.PushRight(Tagged(i, i / 30.0 + 0.001));
    while (auto p = pairer.PopPair()) {
      EXPECT_EQ(Id(p->first), Id(p->second));
      ++pairs;
    }
  }
  EXPECT_EQ(pairs, 100);
  EXPECT_EQ(pairer.stats().pairs, 100);
  EXPECT_EQ(pairer.stats().unpaired_left, 0);
  EXPECT_EQ(pairer.stats().unpaired_right, 0);
  EXPECT_NEAR(pairer.stats().max_skew_s, 0.001, 1e-12);
  EXPECT_NEAR(pairer.stats().mean_skew_s(), 0.001, 1e-12);
  EXPECT_NEAR(pairer.stats().source_fps(), 30.0, 1e-9);
}

TEST(StreamPairer, CountsLeftImagesWhoseRightImageWasLost) {
  StreamPairer pairer(0.005);
  std::set<int> lost;
  int pairs = 0;
  for (int i = 0; i < 90; ++i) {
    pairer.PushLeft(Tagged(i, i / 30.0));
    if (i % 3 == 1) {
      lost.insert(i);
    } else {
      pairer.PushRight(Tagged(i, i / 30.0));
    }
    while (auto p = pairer.PopPair()) {
      EXPECT_EQ(Id(p->first), Id(p->second)) << "mixed a left and a right of different frames";
      EXPECT_EQ(lost.count(Id(p->first)), 0u);
      ++pairs;
    }
  }
  pairer.Flush();
  EXPECT_EQ(pairs, 60);
  EXPECT_EQ(pairer.stats().unpaired_left, 30);
  EXPECT_EQ(pairer.stats().unpaired_right, 0);
}

TEST(StreamPairer, NeverPairsBeyondMaxSkew) {
  // Property over random streams: every pair is within max_skew, ids of both sides increase,
  // and every image is either paired, counted unpaired or still queued.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.012, 0.012);
  std::bernoulli_distribution lose(0.1);
  for (int trial = 0; trial < 200; ++trial) {
    const double max_skew = 0.008;
    StreamPairer pairer(max_skew, 4);
    int last_left = -1, last_right = -1;
    for (int i = 0; i < 60; ++i) {
      const double t = i / 30.0;
      if (!lose(rng)) pairer.PushLeft(Tagged(i, t + jitter(rng)));
      if (!lose(rng)) pairer.PushRight(Tagged(i, t + jitter(rng)));
      while (auto p = pairer.PopPair()) {
        ASSERT_LE(std::abs(p->first.time_s - p->second.time_s), max_skew);
        ASSERT_GT(Id(p->first), last_left);
        ASSERT_GT(Id(p->second), last_right);
        last_left = Id(p->first);
        last_right = Id(p->second);
      }
    }
    const SourceStats& s = pairer.stats();
    EXPECT_EQ(s.left_images, s.pairs + s.unpaired_left + static_cast<int>(pairer.queued_left()));
    EXPECT_EQ(s.right_images, s.pairs + s.unpaired_right + static_cast<int>(pairer.queued_right()));
    EXPECT_LE(s.max_skew_s, max_skew);
  }
}

TEST(StreamPairer, BoundsTheBacklogOfAStalledStream) {
  StreamPairer pairer(0.005, 8);
  for (int i = 0; i < 50; ++i) pairer.PushLeft(Tagged(i, i / 30.0));
  EXPECT_EQ(pairer.queued_left(), 8u);
  EXPECT_EQ(pairer.stats().unpaired_left, 42);
  EXPECT_FALSE(pairer.PopPair().has_value());
}

TEST(StreamPairer, RejectsNegativeSkew) { EXPECT_THROW(StreamPairer(-0.1), std::invalid_argument); }

}  // namespace
}  // namespace pointing::capture
