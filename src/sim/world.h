// The simulated world: the paper's room, the robot's stereo head and the objects people point at.
//
// Frame: the left rectified camera frame of the recording format (metres; x right, y down,
// z forward). The camera looks level, 1.3 m above the floor, so the floor is the plane y = +1.3.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "capture/calibration.h"
#include "dataset/types.h"

namespace pointing::sim {

/// A rectified stereo pair with square pixels and the right camera displaced along +x.
struct StereoCameraModel {
  int width_px = 320;
  int height_px = 240;
  double focal_px = 400.0;   ///< paper: Videre STH-MDCS2, 6 mm lens at 320x240 -> ~400 px
  double baseline_m = 0.09;  ///< paper's stereo head: 9 cm
  double cx_px = 159.5;      ///< principal point (image centre)
  double cy_px = 119.5;

  /// 320x240 -> f = 400 px; 640x480 -> f = 800 px (same lens, double resolution).
  /// @throws std::invalid_argument for any other size.
  static StereoCameraModel ForResolution(int width_px, int height_px);
  /// Parses "320x240" or "640x480". @throws std::invalid_argument naming the value otherwise.
  static StereoCameraModel FromString(std::string_view resolution);

  /// Left-image pixel of a point in the camera frame (z > 0).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_camera) const;
  /// Disparity (px) of a point at depth z_m.
  double Disparity(double z_m) const { return focal_px * baseline_m / z_m; }
  bool InImage(const Eigen::Vector2d& uv, double margin_px = 0.0) const;
  /// calibration.yml contents: K1 = K2, D = 0, R = I, T = (-b, 0, 0), rectified = true.
  capture::StereoCalibration ToCalibration() const;
};

/// The paper's room (7 m x 4.5 m x 2.4 m) as an axis-aligned box around the camera.
struct Room {
  double width_m = 4.5;                ///< along x; paper: 4.5 m
  double depth_m = 7.0;                ///< along z; paper: 7 m
  double height_m = 2.4;               ///< paper: 2.4 m
  double camera_height_m = 1.3;        ///< paper: lens ~1.3 m above the floor
  double camera_to_back_wall_m = 1.0;  ///< the robot stands 1 m in front of the wall behind it

  double min_x() const { return -0.5 * width_m; }
  double max_x() const { return 0.5 * width_m; }
  double floor_y() const { return camera_height_m; }
  double ceiling_y() const { return camera_height_m - height_m; }
  double min_z() const { return -camera_to_back_wall_m; }
  double max_z() const { return depth_m - camera_to_back_wall_m; }
  bool Contains(const Eigen::Vector3d& p_camera, double margin_m = 0.0) const;
  /// Where a ray from a point inside the room first meets a wall, the floor or the ceiling.
  /// @throws std::invalid_argument if the origin is outside or the direction is zero.
  Eigen::Vector3d Intersect(const Eigen::Vector3d& origin_camera,
                            const Eigen::Vector3d& direction_camera) const;
};

/// Everything static of one take: room, camera and the scene file's objects. Later issues add
/// scene variants (SEPO wall/table/floor scenes, moved objects) by building other Worlds.
struct World {
  Room room;
  dataset::Scene scene;  ///< what scene.yml says (floor plane and the 8 objects)
};

/// The default furnished room: 8 objects on walls, shelves and the floor, one a TV used as the
/// virtual-mouse screen (id "tv").
World MakeDefaultWorld(const Room& room = {});

/// Screen point of a screen object at cursor (u, v) in 0..1 (origin top-left, u along up x normal,
/// v along -up), on the screen's front face.
Eigen::Vector3d ScreenPoint(const dataset::SceneObject& screen, double u, double v);

/// True if p lies on (or within tolerance_m of) the axis-aligned box of `object`.
bool OnObject(const dataset::SceneObject& object, const Eigen::Vector3d& p_camera,
              double tolerance_m = 1e-6);

/// Ray-box intersection (slab method); the entry distance along `direction` or nullopt.
std::optional<double> IntersectBox(const Eigen::Vector3d& center, const Eigen::Vector3d& size,
                                   const Eigen::Vector3d& origin, const Eigen::Vector3d& direction);

}  // namespace pointing::sim
