#include "detect/camera.h"

#include <gtest/gtest.h>

#include <random>

namespace pointing::detect {
namespace {

StereoCamera Camera640() { return {800.0, 319.5, 239.5, 0.09, 640, 480}; }

TEST(StereoCamera, BackprojectInvertsProject) {
  const StereoCamera camera = Camera640();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> xy(-1.5, 1.5), z(0.5, 6.0);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d p(xy(rng), xy(rng), z(rng));
    const Eigen::Vector2d uv = camera.Project(p);
    EXPECT_LT((camera.Backproject(uv.x(), uv.y(), p.z()) - p).norm(), 1e-9);
  }
}

TEST(StereoCamera, DisparityAndDepthAreInverse) {
  const StereoCamera camera = Camera640();
  // f b / z: 800 px * 0.09 m / 2.4 m = 30 px.
  EXPECT_DOUBLE_EQ(camera.DisparityPx(2.4), 30.0);
  EXPECT_DOUBLE_EQ(camera.DepthM(30.0), 2.4);
}

TEST(StereoCamera, ScaledKeepsRays) {
  const StereoCamera camera = Camera640();
  const StereoCamera half = camera.Scaled(0.5);
  EXPECT_EQ(half.width, 320);
  EXPECT_EQ(half.height, 240);
  const Eigen::Vector3d p(0.3, -0.2, 2.5);
  const Eigen::Vector2d full = camera.Project(p), small = half.Project(p);
  // Pixel centres: (u + 0.5) scales with the image.
  EXPECT_NEAR(small.x() + 0.5, 0.5 * (full.x() + 0.5), 1e-9);
  EXPECT_NEAR(small.y() + 0.5, 0.5 * (full.y() + 0.5), 1e-9);
}

}  // namespace
}  // namespace pointing::detect
