#include "direction/ray.h"

#include <gtest/gtest.h>

#include <random>

namespace pointing::direction {
namespace {

TEST(Ray, ThroughGivesUnitDirectionAndReach) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    const auto ray = Ray::Through(a, b);
    if ((b - a).norm() < 1e-3) continue;
    ASSERT_TRUE(ray);
    EXPECT_NEAR(ray->direction.norm(), 1.0, 1e-12);
    EXPECT_NEAR(ray->reach_m, (b - a).norm(), 1e-12);
    EXPECT_LT((ray->At(ray->reach_m) - b).norm(), 1e-9);
  }
}

TEST(Ray, ThroughCoincidentOrNonFinitePointsIsNullopt) {
  const Eigen::Vector3d a(0.1, 0.2, 2.0);
  EXPECT_FALSE(Ray::Through(a, a));
  EXPECT_FALSE(Ray::Through(a, a + Eigen::Vector3d(0, 0, 1e-4)));
  EXPECT_FALSE(Ray::Through(a, Eigen::Vector3d(NAN, 0, 0)));
}

TEST(Ray, FromDirectionRejectsZero) {
  EXPECT_THROW(Ray::FromDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_NEAR(Ray::FromDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 3, 4)).direction.y(),
              0.6, 1e-12);
}

// Known vectors, worked by hand from REP-103 (x forward, y left, z up) and OpenCV's camera axes.
TEST(RobotFromCamera, LevelCameraMapsAxes) {
  const Eigen::Isometry3d X_robot_camera = RobotFromCamera({.height_m = 1.3, .pitch_deg = 0.0});
  const Eigen::Matrix3d R = X_robot_camera.linear();
  EXPECT_TRUE((R * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d(1, 0, 0)));   // forward
  EXPECT_TRUE((R * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(0, -1, 0)));  // right
  EXPECT_TRUE((R * Eigen::Vector3d::UnitY()).isApprox(Eigen::Vector3d(0, 0, -1)));  // down
  // The lens is 1.3 m above the robot origin; the camera-frame floor point (0, 1.3, 0) is on z=0.
  EXPECT_TRUE((X_robot_camera * Eigen::Vector3d::Zero()).isApprox(Eigen::Vector3d(0, 0, 1.3)));
  EXPECT_NEAR((X_robot_camera * Eigen::Vector3d(0, 1.3, 0)).z(), 0.0, 1e-12);
  EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(RobotFromCamera, PitchedCameraLooksDown) {
  const Eigen::Isometry3d X = RobotFromCamera({.height_m = 1.0, .pitch_deg = 30.0});
  const Eigen::Vector3d forward = X.linear() * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(forward.x(), std::cos(M_PI / 6), 1e-12);
  EXPECT_NEAR(forward.z(), -0.5, 1e-12);  // positive pitch = looking down
  // The optical axis meets the floor (z = 0) at 1 m / tan(30 deg) ahead.
  const Ray axis =
      Transform(X, Ray::FromDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()));
  const double t = -axis.origin.z() / axis.direction.z();
  EXPECT_NEAR(axis.At(t).x(), 1.0 / std::tan(M_PI / 6), 1e-9);
  EXPECT_NEAR(X.linear().determinant(), 1.0, 1e-12);
}

TEST(RobotFromCamera, TransformKeepsUnitDirectionAndReach) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pitch(-60.0, 60.0);
  for (int trial = 0; trial < 200; ++trial) {
    const auto X = RobotFromCamera({.height_m = 1.0 + u(rng), .pitch_deg = pitch(rng)});
    auto ray = Ray::Through(Eigen::Vector3d(u(rng), u(rng), 2 + u(rng)),
                            Eigen::Vector3d(u(rng), u(rng), 1 + u(rng)));
    if (!ray) continue;
    const Ray r = Transform(X, *ray);
    EXPECT_NEAR(r.direction.norm(), 1.0, 1e-12);
    EXPECT_NEAR(r.reach_m, ray->reach_m, 0.0);
    EXPECT_LT((r.At(1.7) - X * ray->At(1.7)).norm(), 1e-9);
  }
}

TEST(AngleDeg, KnownAngles) {
  EXPECT_NEAR(AngleDeg(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()), 90.0, 1e-12);
  EXPECT_NEAR(AngleDeg(Eigen::Vector3d(1, 1, 0), Eigen::Vector3d::UnitX()), 45.0, 1e-12);
  EXPECT_NEAR(AngleDeg(Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ()), 180.0, 1e-12);
  EXPECT_NEAR(AngleDeg(Eigen::Vector3d(1, 1e-9, 0), Eigen::Vector3d::UnitX()), 1e-9 * 180 / M_PI,
              1e-15);
}

TEST(BodyParts, FromTrackRowSelectsSides) {
  dataset::TrackRow row;
  row.head = Eigen::Vector3d(0, -0.5, 2);
  row.left_hand = Eigen::Vector3d(0.3, 0, 2);
  row.right_elbow = Eigen::Vector3d(-0.2, -0.1, 2);
  const BodyParts parts = BodyParts::FromTrackRow(row);
  EXPECT_EQ(parts.Hand(dataset::Hand::kLeft), row.left_hand);
  EXPECT_FALSE(parts.Hand(dataset::Hand::kRight));
  EXPECT_FALSE(parts.Hand(dataset::Hand::kNone));
  EXPECT_EQ(parts.Elbow(dataset::Hand::kRight), row.right_elbow);
}

}  // namespace
}  // namespace pointing::direction
