#include "direction/hit_point.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

namespace pointing::direction {
namespace {

// A square patch of a plane through `centre` spanned by unit vectors a, b, sampled every `step_m`.
std::vector<Eigen::Vector3f> PlaneCloud(const Eigen::Vector3d& centre, const Eigen::Vector3d& a,
                                        const Eigen::Vector3d& b, double half_m, double step_m) {
  std::vector<Eigen::Vector3f> cloud;
  for (double s = -half_m; s <= half_m; s += step_m)
    for (double t = -half_m; t <= half_m; t += step_m)
      cloud.push_back((centre + s * a + t * b).cast<float>());
  return cloud;
}

TEST(VoxelGrid, ForEachWithinEqualsBruteForce) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::vector<Eigen::Vector3f> cloud(5000);
  for (auto& p : cloud) p = Eigen::Vector3f(u(rng), u(rng), 2 + u(rng));
  cloud.push_back(Eigen::Vector3f(NAN, 0, 0));
  const VoxelGrid grid(cloud, 0.1);
  EXPECT_EQ(grid.size(), 5000u);
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3d c(u(rng), u(rng), 2 + u(rng));
    std::multiset<std::tuple<float, float, float>> got, want;
    grid.ForEachWithin(c, 0.1, [&](const Eigen::Vector3d& p) {
      got.insert({float(p.x()), float(p.y()), float(p.z())});
    });
    for (int n = 0; n < 5000; ++n)
      if ((cloud[n].cast<double>() - c).norm() <= 0.1)
        want.insert({cloud[n].x(), cloud[n].y(), cloud[n].z()});
    EXPECT_EQ(got, want);
  }
}

TEST(FindHitPoint, PlaneCloudGivesAnalyticIntersectionWithinVoxel) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const HitPointOptions options;  // r = voxel = 3 cm
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector3d normal = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), -1).normalized();
    const Eigen::Vector3d a = normal.unitOrthogonal(), b = normal.cross(a);
    const Eigen::Vector3d centre(0.5 * u(rng), 0.5 * u(rng), 3.0 + 0.5 * u(rng));
    const auto cloud = PlaneCloud(centre, a, b, 1.0, 0.01);
    const VoxelGrid grid(cloud, options.sphere_radius_m);
    const Eigen::Vector3d aim = centre + 0.6 * u(rng) * a + 0.6 * u(rng) * b;
    const Ray ray = *Ray::Through(Eigen::Vector3d(0.3 * u(rng), -0.5, 0.2 * u(rng)),
                                  Eigen::Vector3d(0.3 * u(rng), -0.2, 0.6));
    const Ray to_aim = Ray::FromDirection(ray.origin, aim - ray.origin);
    // Analytic intersection of the line with the plane.
    const double t = (centre - to_aim.origin).dot(normal) / to_aim.direction.dot(normal);
    const Eigen::Vector3d expected = to_aim.At(t);
    const auto hit = FindHitPoint(grid, to_aim, options);
    ASSERT_TRUE(hit);
    EXPECT_LT((hit->p - expected).norm(), grid.voxel_m());
    EXPECT_LE(hit->distance_to_ray_m, options.sphere_radius_m + 1e-9);
    EXPECT_NEAR(hit->t_m, (hit->p - to_aim.origin).dot(to_aim.direction), 1e-9);
  }
}

TEST(FindHitPoint, FirstSurfaceAlongTheRayWins) {
  // Two parallel walls at z = 2 and z = 4: the near one is hit.
  auto cloud = PlaneCloud({0, 0, 4}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 1, 0.01);
  const auto near =
      PlaneCloud({0, 0, 2}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 0.3, 0.01);
  cloud.insert(cloud.end(), near.begin(), near.end());
  const VoxelGrid grid(cloud, 0.03);
  const Ray ray = Ray::FromDirection(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.05, 0, 1));
  const auto hit = FindHitPoint(grid, ray);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->p.z(), 2.0, 0.03);
  // Aimed past the small near wall: the far wall.
  const auto far =
      FindHitPoint(grid, Ray::FromDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.2, 0, 1)));
  ASSERT_TRUE(far);
  EXPECT_NEAR(far->p.z(), 4.0, 0.03);
}

TEST(FindHitPoint, SkipsTheArmAndMissesGiveNullopt) {
  // A blob at the hand (0.6 m along the ray) and a wall at 3 m.
  auto cloud = PlaneCloud({0, 0, 3}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 0.5, 0.01);
  const auto hand =
      PlaneCloud({0, 0, 0.6}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 0.04, 0.01);
  cloud.insert(cloud.end(), hand.begin(), hand.end());
  const VoxelGrid grid(cloud, 0.03);
  const Ray ray = *Ray::Through(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.6));
  const auto hit = FindHitPoint(grid, ray);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->p.z(), 3.0, 0.03);
  HitPointOptions from_origin;
  from_origin.start_beyond_reach_m = 0;
  Ray from_head = ray;
  from_head.reach_m = 0;
  EXPECT_NEAR(FindHitPoint(grid, from_head, from_origin)->p.z(), 0.6, 0.03);
  // Away from the cloud, or an empty cloud.
  EXPECT_FALSE(
      FindHitPoint(grid, Ray::FromDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0.1))));
  EXPECT_FALSE(
      FindHitPoint(grid, Ray::FromDirection(Eigen::Vector3d::Zero(), -Eigen::Vector3d::UnitZ())));
  const VoxelGrid empty(std::vector<Eigen::Vector3f>{}, 0.03);
  EXPECT_FALSE(FindHitPoint(empty, ray));
}

TEST(FindHitPoint, MinPointsRejectsStrayPoints) {
  auto cloud = PlaneCloud({0, 0, 3}, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), 0.5, 0.01);
  cloud.push_back(Eigen::Vector3f(0, 0, 1.5));  // one stray point on the ray
  const VoxelGrid grid(cloud, 0.03);
  const Ray ray = Ray::FromDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(FindHitPoint(grid, ray)->p.z(), 1.5, 1e-6);
  HitPointOptions o;
  o.min_points = 5;
  EXPECT_NEAR(FindHitPoint(grid, ray, o)->p.z(), 3.0, 0.03);
}

TEST(FindHitPoint, ContractViolationsThrow) {
  const VoxelGrid grid(std::vector<Eigen::Vector3f>{Eigen::Vector3f(0, 0, 1)}, 0.01);
  EXPECT_THROW(FindHitPoint(grid, Ray{}), std::invalid_argument);  // voxel < radius
  HitPointOptions o;
  o.sphere_radius_m = 0;
  EXPECT_THROW(FindHitPoint(grid, Ray{}, o), std::invalid_argument);
  EXPECT_THROW(VoxelGrid(std::vector<Eigen::Vector3f>{}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace pointing::direction
