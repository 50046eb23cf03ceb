// The left rectified camera of a stereo pair as a pinhole model (OpenCV axes: x right, y down,
// z forward, metres), with the stereo baseline that turns disparity into depth.
#pragma once

#include <Eigen/Core>

namespace pointing::detect {

struct StereoCamera {
  double focal_px = 0.0;  ///< rectified focal length, pixels
  double cx = 0.0;        ///< principal point, pixels
  double cy = 0.0;
  double baseline_m = 0.0;  ///< rectified baseline, metres (0 for RGB-D: no disparity)
  int width = 0;            ///< image size, pixels
  int height = 0;

  bool IsValid() const { return focal_px > 0.0 && width > 0 && height > 0; }
  /// Pixel (u, v) of a point in the camera frame (z > 0).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_camera) const {
    return {cx + focal_px * p_camera.x() / p_camera.z(),
            cy + focal_px * p_camera.y() / p_camera.z()};
  }
  /// The point at depth z_m seen at pixel (u, v).
  Eigen::Vector3d Backproject(double u, double v, double z_m) const {
    return {(u - cx) * z_m / focal_px, (v - cy) * z_m / focal_px, z_m};
  }
  /// Disparity (pixels) of a point at depth z_m, and its inverse.
  double DisparityPx(double z_m) const { return focal_px * baseline_m / z_m; }
  double DepthM(double disparity_px) const { return focal_px * baseline_m / disparity_px; }
  /// Image size in pixels of an object of size_m at depth z_m.
  double Pixels(double size_m, double z_m) const { return focal_px * size_m / z_m; }
  /// The same camera for images resized by `factor` (0.5 = half size).
  StereoCamera Scaled(double factor) const;
};

}  // namespace pointing::detect
