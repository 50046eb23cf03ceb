#include "common/stats.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace pointing {
namespace {

// Known answers from the nearest-rank definition by hand, which is numpy.quantile's
// method="inverted_cdf" (Hyndman & Fan type 1): for n = 4 sorted {1, 2, 3, 4},
// q = 0.5 -> ceil(2.0) = 2nd -> 2; q = 0.51 -> ceil(2.04) = 3rd -> 3; q = 0.25 -> 1st -> 1;
// q = 0 -> 1st -> 1; q = 1 -> 4th -> 4.
TEST(Quantile, NearestRankOnAnEvenSample) {
  const std::vector<double> v = {4.0, 1.0, 3.0, 2.0};
  EXPECT_EQ(*Quantile(v, 0.5), 2.0);
  EXPECT_EQ(*Quantile(v, 0.51), 3.0);
  EXPECT_EQ(*Quantile(v, 0.25), 1.0);
  EXPECT_EQ(*Quantile(v, 0.0), 1.0);
  EXPECT_EQ(*Quantile(v, 1.0), 4.0);
}

// n = 5 sorted {10, 20, 30, 40, 50}: q = 0.5 -> ceil(2.5) = 3rd -> 30; q = 0.9 -> ceil(4.5) = 5th
// -> 50; q = 0.2 -> ceil(1.0) = 1st -> 10; q = 0.21 -> 2nd -> 20.
TEST(Quantile, NearestRankOnAnOddSample) {
  const std::vector<double> v = {50.0, 10.0, 40.0, 20.0, 30.0};
  EXPECT_EQ(*Quantile(v, 0.5), 30.0);
  EXPECT_EQ(*Quantile(v, 0.9), 50.0);
  EXPECT_EQ(*Quantile(v, 0.2), 10.0);
  EXPECT_EQ(*Quantile(v, 0.21), 20.0);
}

// n = 100 values 1..100: the p99 is the 99th smallest, 99.
TEST(Quantile, P99OfAHundred) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  EXPECT_EQ(*Quantile(v, 0.99), 99.0);
  EXPECT_EQ(*Quantile(v, 0.995), 100.0);
}

TEST(Quantile, EmptySampleHasNone) { EXPECT_FALSE(Quantile({}, 0.5).has_value()); }

TEST(Quantile, RejectsQOutsideZeroToOne) {
  EXPECT_THROW(Quantile({1.0}, -0.1), std::invalid_argument);
  EXPECT_THROW(Quantile({1.0}, 1.5), std::invalid_argument);
}

// numpy.median by hand: {3, 1, 2} -> 2; {4, 1, 3, 2} -> (2 + 3) / 2 = 2.5; {7} -> 7.
TEST(Median, MiddleValueOrMeanOfTheTwoMiddleValues) {
  EXPECT_EQ(*Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(*Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(*Median({7.0}), 7.0);
  EXPECT_EQ(*Median({-1.0, 5.0, 5.0, 100.0}), 5.0);
  EXPECT_FALSE(Median({}).has_value());
}

}  // namespace
}  // namespace pointing
