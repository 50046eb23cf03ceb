#include "sim/world.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/check.h"

namespace pointing::sim {

StereoCameraModel StereoCameraModel::ForResolution(int width_px, int height_px) {
  StereoCameraModel camera;
  if (width_px == 320 && height_px == 240) {
    camera.focal_px = 400.0;
  } else if (width_px == 640 && height_px == 480) {
    camera.focal_px = 800.0;
  } else {
    throw std::invalid_argument("unknown resolution " + std::to_string(width_px) + "x" +
                                std::to_string(height_px) + " (expected 320x240 or 640x480)");
  }
  camera.width_px = width_px;
  camera.height_px = height_px;
  camera.cx_px = 0.5 * width_px - 0.5;
  camera.cy_px = 0.5 * height_px - 0.5;
  return camera;
}

StereoCameraModel StereoCameraModel::FromString(std::string_view resolution) {
  if (resolution == "320x240") return ForResolution(320, 240);
  if (resolution == "640x480") return ForResolution(640, 480);
  throw std::invalid_argument("unknown resolution '" + std::string(resolution) +
                              "' (expected 320x240 or 640x480)");
}

Eigen::Vector2d StereoCameraModel::Project(const Eigen::Vector3d& p_camera) const {
  return {cx_px + focal_px * p_camera.x() / p_camera.z(),
          cy_px + focal_px * p_camera.y() / p_camera.z()};
}

bool StereoCameraModel::InImage(const Eigen::Vector2d& uv, double margin_px) const {
  return uv.x() >= -0.5 + margin_px && uv.y() >= -0.5 + margin_px &&
         uv.x() <= width_px - 0.5 - margin_px && uv.y() <= height_px - 0.5 - margin_px;
}

capture::StereoCalibration StereoCameraModel::ToCalibration() const {
  capture::StereoCalibration c;
  c.image_width = width_px;
  c.image_height = height_px;
  c.K1 = cv::Matx33d(focal_px, 0, cx_px, 0, focal_px, cy_px, 0, 0, 1);
  c.K2 = c.K1;
  c.D1 = cv::Mat::zeros(1, 5, CV_64F);
  c.D2 = cv::Mat::zeros(1, 5, CV_64F);
  c.R = cv::Matx33d::eye();
  c.T = cv::Vec3d(-baseline_m, 0, 0);  // p_right = p_left + T: right camera at +x
  c.rectified = true;
  return c;
}

bool Room::Contains(const Eigen::Vector3d& p, double margin_m) const {
  return p.x() >= min_x() + margin_m && p.x() <= max_x() - margin_m &&
         p.y() >= ceiling_y() + margin_m && p.y() <= floor_y() - margin_m &&
         p.z() >= min_z() + margin_m && p.z() <= max_z() - margin_m;
}

Eigen::Vector3d Room::Intersect(const Eigen::Vector3d& origin,
                                const Eigen::Vector3d& direction) const {
  POINTING_CHECK(Contains(origin, -1e-9), "ray origin outside the room");
  POINTING_CHECK(direction.norm() > 1e-12, "zero ray direction");
  const Eigen::Vector3d lo(min_x(), ceiling_y(), min_z());
  const Eigen::Vector3d hi(max_x(), floor_y(), max_z());
  double t_exit = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (direction[i] > 1e-12) t_exit = std::min(t_exit, (hi[i] - origin[i]) / direction[i]);
    if (direction[i] < -1e-12) t_exit = std::min(t_exit, (lo[i] - origin[i]) / direction[i]);
  }
  return origin + t_exit * direction;
}

World MakeDefaultWorld(const Room& room) {
  World world;
  world.room = room;
  dataset::Scene& scene = world.scene;
  scene.format_version = 1;
  scene.floor_point = Eigen::Vector3d(0, room.floor_y(), 0);
  scene.floor_normal = Eigen::Vector3d(0, -1, 0);
  scene.camera_pose = dataset::CameraPose{room.camera_height_m, 0.0};
  const double floor = room.floor_y();
  auto add = [&](std::string id, Eigen::Vector3d center, Eigen::Vector3d size) {
    dataset::SceneObject o;
    o.id = std::move(id);
    o.kind = dataset::SceneObject::Kind::kObject;
    o.center = center;
    o.size = size;
    scene.objects.push_back(o);
  };
  // The TV on a stand right of the robot, facing the people (normal +z).
  dataset::SceneObject tv;
  tv.id = "tv";
  tv.kind = dataset::SceneObject::Kind::kScreen;
  tv.center = Eigen::Vector3d(1.5, -0.05, 0.6);
  tv.size = Eigen::Vector3d(0.9, 0.55, 0.05);
  tv.normal = Eigen::Vector3d(0, 0, 1);
  tv.up = Eigen::Vector3d(0, -1, 0);
  scene.objects.push_back(tv);
  // Walls: picture frame (left wall), poster (right wall), clock (wall behind the robot).
  add("picture_frame", {room.min_x() + 0.02, -0.45, 1.6}, {0.03, 0.4, 0.5});
  add("poster", {room.max_x() - 0.02, -0.5, 2.4}, {0.03, 0.6, 0.45});
  add("clock", {-0.9, -0.75, room.min_z() + 0.02}, {0.3, 0.3, 0.04});
  // Shelves and furniture.
  add("bookshelf", {room.max_x() - 0.2, floor - 0.8, 1.2}, {0.35, 1.6, 0.7});
  add("cabinet", {-0.4, floor - 0.4, room.min_z() + 0.25}, {0.8, 0.8, 0.45});
  // On the floor.
  add("plant", {-1.7, floor - 0.35, 0.5}, {0.4, 0.7, 0.4});
  add("basket", {0.7, floor - 0.15, 1.3}, {0.4, 0.3, 0.3});
  return world;
}

Eigen::Vector3d ScreenPoint(const dataset::SceneObject& screen, double u, double v) {
  const Eigen::Vector3d n = screen.normal.normalized();
  const Eigen::Vector3d up = screen.up.normalized();
  const Eigen::Vector3d u_axis = up.cross(n);  // format: u along up x normal
  const double width = std::abs(u_axis.dot(screen.size));
  const double height = std::abs(up.dot(screen.size));
  const double depth = std::abs(n.dot(screen.size));
  const Eigen::Vector3d top_left =
      screen.center + 0.5 * depth * n - 0.5 * width * u_axis + 0.5 * height * up;
  return top_left + u * width * u_axis - v * height * up;
}

bool OnObject(const dataset::SceneObject& object, const Eigen::Vector3d& p, double tolerance_m) {
  const Eigen::Vector3d d = (p - object.center).cwiseAbs() - 0.5 * object.size;
  return (d.array() <= tolerance_m).all();
}

std::optional<double> IntersectBox(const Eigen::Vector3d& center, const Eigen::Vector3d& size,
                                   const Eigen::Vector3d& origin,
                                   const Eigen::Vector3d& direction) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    const double lo = center[i] - 0.5 * size[i], hi = center[i] + 0.5 * size[i];
    if (std::abs(direction[i]) < 1e-15) {
      if (origin[i] < lo || origin[i] > hi) return std::nullopt;
      continue;
    }
    double a = (lo - origin[i]) / direction[i], b = (hi - origin[i]) / direction[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::nullopt;
  }
  return t0;
}

}  // namespace pointing::sim
