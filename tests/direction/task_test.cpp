#include "direction/task.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace pointing::direction {
namespace {

using dataset::Scene;
using dataset::SceneObject;
using dataset::Task;

SceneObject Box(std::string id, Eigen::Vector3d c, Eigen::Vector3d size) {
  SceneObject o;
  o.id = std::move(id);
  o.center = c;
  o.size = size;
  return o;
}

SceneObject Screen(std::string id, Eigen::Vector3d c, Eigen::Vector3d size) {
  SceneObject o = Box(std::move(id), c, size);
  o.kind = SceneObject::Kind::kScreen;
  return o;
}

// The example scene of the recording format (issue 2).
Scene ExampleScene() {
  Scene s;
  s.camera_pose = dataset::CameraPose{1.3, 0.0};
  s.objects.push_back(Screen("tv", {1.6, 0.0, 0.8}, {0.9, 0.55, 0.05}));
  s.objects.push_back(Box("picture_frame", {-2.2, -0.5, 2.0}, {0.03, 0.3, 0.4}));
  return s;
}

// Brute force: smallest angle to a dense sample of the box (surface and interior).
double BruteForceAngleDeg(const Ray& ray, const SceneObject& box) {
  double best = 180.0;
  const int n = 24;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        const Eigen::Vector3d s(double(i) / n - 0.5, double(j) / n - 0.5, double(k) / n - 0.5);
        const Eigen::Vector3d p = box.center + s.cwiseProduct(box.size);
        best = std::min(best, AngleDeg(ray.direction, p - ray.origin));
      }
  return best;
}

TEST(AngularDistance, KnownAnswerWorkedByHand) {
  // Ray along +z from the origin; box x in [0.4, 0.6], y in [-0.1, 0.1], z in [1.9, 2.1]:
  // the closest direction is to (0.4, 0, 2.1), atan(0.4 / 2.1) = 10.7843 deg.
  const Ray ray = Ray::FromDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  const auto c = AngularDistance(ray, Box("b", {0.5, 0, 2}, {0.2, 0.2, 0.2}));
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->angle_deg, std::atan(0.4 / 2.1) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(c->signed_angle_deg, c->angle_deg, 1e-12);
  // Box straddling the axis (x in [-0.1, 0.2], y in [-0.2, 0.2], z in [1.9, 2.1]): the nearest
  // outline of its silhouette is the front edge x = -0.1 at z = 1.9, so signed = -atan(0.1 / 1.9).
  const auto hit = AngularDistance(ray, Box("h", {0.05, 0, 2}, {0.3, 0.4, 0.2}));
  EXPECT_EQ(hit->angle_deg, 0.0);
  EXPECT_NEAR(hit->signed_angle_deg, -std::atan(0.1 / 1.9) * 180 / M_PI, 1e-9);
  // A box behind the origin is not a candidate.
  EXPECT_FALSE(AngularDistance(ray, Box("back", {0, 0, -2}, {0.2, 0.2, 0.2})));
}

TEST(AngularDistance, MatchesBruteForceOnRandomBoxes) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> u(-1.0, 1.0), size(0.02, 0.6);
  for (int trial = 0; trial < 60; ++trial) {
    const Ray ray = Ray::FromDirection(Eigen::Vector3d(u(rng), u(rng), u(rng)),
                                       Eigen::Vector3d(u(rng), u(rng), 1.0 + u(rng)));
    const SceneObject box = Box("r", ray.At(2.0) + Eigen::Vector3d(u(rng), u(rng), u(rng)),
                                Eigen::Vector3d(size(rng), size(rng), size(rng)));
    const auto c = AngularDistance(ray, box);
    ASSERT_TRUE(c);
    const double brute = BruteForceAngleDeg(ray, box);
    // The exact value is a lower bound of the sampled one, and close to it.
    EXPECT_LE(c->angle_deg, brute + 1e-9);
    EXPECT_NEAR(c->angle_deg, brute, 0.6);
  }
}

TEST(ResolveTask, RayThroughObjectCentreSelectsIt) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    Scene scene;
    for (int k = 0; k < 5; ++k) {
      std::string id = "o";
      id += std::to_string(k);  // (not "o" + ...: GCC 12 -Wrestrict false positive)
      scene.objects.push_back(
          Box(id, Eigen::Vector3d(3 * u(rng), u(rng), 3 + 2 * u(rng)),
              Eigen::Vector3d(0.2, 0.2, 0.2) + 0.1 * Eigen::Vector3d::Random().cwiseAbs()));
    }
    const int k = trial % 5;
    const Eigen::Vector3d head(0.3 * u(rng), -0.5, 0.5 * u(rng));
    const auto ray = Ray::Through(head, scene.objects[k].center);
    const TaskResolution r = ResolveTask(*ray, scene);
    ASSERT_EQ(r.task, Task::kTargetSelection);
    ASSERT_TRUE(r.target());
    // An object hit nearer on the same line may occlude; otherwise the aimed one wins.
    if (r.target()->id != scene.objects[k].id) {
      EXPECT_EQ(r.target()->angle_deg, 0.0);
      EXPECT_LT(r.target()->distance_m, (scene.objects[k].center - head).norm());
    }
    EXPECT_GE(r.confidence, 0.5);
    EXPECT_LE(r.confidence, 1.0);
  }
}

TEST(ResolveTask, ToleranceWidensTheBox) {
  Scene scene;
  scene.objects.push_back(Box("cup", {0.0, 0.0, 3.0}, {0.1, 0.1, 0.1}));
  const Eigen::Vector3d origin(0, 0, 0);
  // Direction 3 deg off the box outline (outline at atan(0.05 / 2.95) = 0.971 deg).
  const double outline = std::atan(0.05 / 2.95);
  auto ray_at = [&](double deg) {
    const double a = outline + deg * M_PI / 180;
    return Ray::FromDirection(origin, Eigen::Vector3d(std::sin(a), 0, std::cos(a)));
  };
  TaskOptions o;
  o.angular_tolerance_deg = 5.0;
  const auto near = ResolveTask(ray_at(3.0), scene, o);
  EXPECT_EQ(near.task, Task::kTargetSelection);
  EXPECT_NEAR(near.candidates.front().angle_deg, 3.0, 1e-6);
  EXPECT_NEAR(near.confidence, (5.0 - 3.0) / 10.0, 1e-6);
  EXPECT_EQ(ResolveTask(ray_at(6.0), scene, o).task, Task::kRobotGuidance);
  o.angular_tolerance_deg = 2.0;
  EXPECT_EQ(ResolveTask(ray_at(3.0), scene, o).task, Task::kRobotGuidance);
}

TEST(ResolveTask, SmallestAngleThenNearestWins) {
  Scene scene;
  scene.objects.push_back(Box("far", {0, 0, 4}, {0.2, 0.2, 0.2}));
  scene.objects.push_back(Box("near", {0, 0, 2}, {0.2, 0.2, 0.2}));
  scene.objects.push_back(Box("aside", {0.3, 0, 3}, {0.2, 0.2, 0.2}));
  const Ray ray = Ray::FromDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ());
  const auto r = ResolveTask(ray, scene);
  ASSERT_EQ(r.candidates.size(), 3u);
  EXPECT_EQ(r.target()->id, "near");
  EXPECT_EQ(r.candidates[1].id, "far");
  EXPECT_EQ(r.candidates[2].id, "aside");
  // Tilted so it misses "near" and "far" but passes through "aside".
  const Ray tilted = Ray::FromDirection(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.2, 0, 3));
  EXPECT_EQ(ResolveTask(tilted, scene).target()->id, "aside");
}

TEST(ResolveTask, ScreenCornersGiveZeroAndOne) {
  const Scene scene = ExampleScene();
  const SceneObject& tv = scene.objects[0];
  // u along up x normal = (0,-1,0) x (0,0,1) = (-1,0,0); v along -up = +y. The face is at
  // z = 0.8 + 0.025. Top-left: x = 1.6 + 0.45, y = -0.275.
  const Eigen::Vector3d face_tl(1.6 + 0.45, -0.275, 0.825), face_br(1.6 - 0.45, 0.275, 0.825);
  const Eigen::Vector3d head(0.2, -0.4, 3.0);
  auto shrink = [&](const Eigen::Vector3d& p) { return tv.center + (1 - 1e-9) * (p - tv.center); };
  const auto tl = ResolveTask(*Ray::Through(head, shrink(face_tl)), scene);
  ASSERT_EQ(tl.task, Task::kVirtualMouse);
  EXPECT_EQ(tl.cursor->screen, "tv");
  EXPECT_NEAR(tl.cursor->u, 0.0, 1e-6);
  EXPECT_NEAR(tl.cursor->v, 0.0, 1e-6);
  const auto br = ResolveTask(*Ray::Through(head, shrink(face_br)), scene);
  ASSERT_EQ(br.task, Task::kVirtualMouse);
  EXPECT_NEAR(br.cursor->u, 1.0, 1e-6);
  EXPECT_NEAR(br.cursor->v, 1.0, 1e-6);
  EXPECT_NEAR(br.cursor->u_m, 0.9, 1e-6);
  EXPECT_NEAR(br.cursor->v_m, 0.55, 1e-6);
  EXPECT_FALSE(br.target());
  const auto centre = ResolveTask(*Ray::Through(head, Eigen::Vector3d(1.6, 0.0, 0.825)), scene);
  EXPECT_NEAR(centre.cursor->u, 0.5, 1e-9);
  EXPECT_NEAR(centre.cursor->v, 0.5, 1e-9);
}

TEST(ResolveTask, ScreenIsNeverATargetButAnObjectInFrontOccludesIt) {
  Scene scene = ExampleScene();
  // 0.1 m beside the ray at 1.85 m (about 3 deg): within the tolerance, not hit.
  scene.objects.push_back(Box("lamp", {1.11, -0.124, 1.5}, {0.1, 0.1, 0.1}));
  const Eigen::Vector3d head(0.2, -0.4, 3.0);
  // Aimed at the screen just beside the lamp's line: the lamp is within tolerance but the screen
  // takes the cursor.
  const auto r = ResolveTask(*Ray::Through(head, Eigen::Vector3d(1.3, 0.0, 0.825)), scene);
  ASSERT_FALSE(r.candidates.empty());
  EXPECT_EQ(r.candidates.front().id, "lamp");
  EXPECT_EQ(r.task, Task::kVirtualMouse);
  EXPECT_FALSE(r.target());
  // An object the ray truly hits in front of the screen is selected.
  scene.objects.push_back(Box("vase", {1.2, -0.05, 1.5}, {0.3, 0.3, 0.3}));
  const auto occ = ResolveTask(*Ray::Through(head, Eigen::Vector3d(1.2, -0.05, 1.5)), scene);
  ASSERT_EQ(occ.task, Task::kTargetSelection);
  EXPECT_EQ(occ.target()->id, "vase");
}

TEST(ResolveTask, FloorPointLiesOnTheFloorPlane) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Scene scene;  // no objects: guidance only
  for (int trial = 0; trial < 500; ++trial) {
    scene.floor_normal = Eigen::Vector3d(0.1 * u(rng), -1, 0.1 * u(rng)).normalized();
    scene.floor_point = Eigen::Vector3d(u(rng), 1.3 + 0.2 * u(rng), u(rng));
    const Ray ray = Ray::FromDirection(Eigen::Vector3d(u(rng), -0.5, 2 + u(rng)),
                                       Eigen::Vector3d(u(rng), 0.3 + u(rng), u(rng)));
    const auto r = ResolveTask(ray, scene);
    ASSERT_EQ(r.task, Task::kRobotGuidance);
    EXPECT_LT((r.direction_camera - ray.direction).norm(), 1e-12);
    const bool goes_down = ray.direction.dot(scene.floor_normal) < 0;
    if (r.floor_point_camera) {
      EXPECT_TRUE(goes_down);
      EXPECT_NEAR((*r.floor_point_camera - scene.floor_point).dot(scene.floor_normal), 0.0, 1e-9);
      // ... and on the ray, in front of its origin.
      const Eigen::Vector3d rel = *r.floor_point_camera - ray.origin;
      EXPECT_LT(rel.cross(ray.direction).norm(), 1e-9);
      EXPECT_GT(rel.dot(ray.direction), 0.0);
      // floor_reach_m: from the origin's foot on the plane to the floor point.
      const Eigen::Vector3d n = scene.floor_normal.normalized();
      const Eigen::Vector3d foot = ray.origin - (ray.origin - scene.floor_point).dot(n) * n;
      EXPECT_NEAR(r.floor_reach_m, (*r.floor_point_camera - foot).norm(), 1e-9);
    } else {
      EXPECT_EQ(r.floor_reach_m, 0.0);
      // Upwards or beyond the maximum distance.
      const double t = (scene.floor_point - ray.origin).dot(scene.floor_normal) /
                       ray.direction.dot(scene.floor_normal);
      EXPECT_TRUE(!goes_down || t > TaskOptions{}.max_floor_distance_m);
    }
  }
}

TEST(ResolveTask, FloorReachKnownAnswer) {
  Scene scene;  // level floor 1.3 m below the camera
  // From a head 1.6 m above the floor to a floor point 0.3 m right of and 0.4 m nearer the
  // camera than it: a 3-4-5 triangle on the floor, 0.5 m.
  const Ray ray = *Ray::Through({0.0, -0.3, 3.0}, {0.3, 1.3, 2.6});
  const auto r = ResolveTask(ray, scene);
  ASSERT_TRUE(r.floor_point_camera);
  EXPECT_NEAR(r.floor_reach_m, 0.5, 1e-12);
}

TEST(ResolveTask, InvalidOptionsThrow) {
  TaskOptions o;
  o.angular_tolerance_deg = -1;
  EXPECT_THROW(ResolveTask(Ray{}, Scene{}, o), std::invalid_argument);
}

}  // namespace
}  // namespace pointing::direction
