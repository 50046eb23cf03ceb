// SEPO's 3D hit point (seed 000, eq. 1-2): the first point of a point cloud along a pointing ray,
// found by sweeping spheres of radius r along the line over a voxel grid built from the cloud.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

#include "direction/ray.h"

namespace pointing::direction {

struct HitPointOptions {
  /// Radius r of the swept spheres (SEPO eq. 2), metres; also the voxel edge. SEPO gives no number;
  /// 3 cm is about one object-size tolerance of its ~10 cm accuracy.
  double sphere_radius_m = 0.03;
  /// Distance between consecutive sphere centres, as a fraction of the radius (<= 2 leaves no
  /// gaps along the line).
  double step_fraction = 1.0;
  /// The sweep starts this far beyond the ray's reach (the hand), metres, so the arm and hand
  /// in the cloud are not hit.
  double start_beyond_reach_m = 0.15;
  /// The sweep ends this far along the ray from its origin, metres.
  double max_range_m = 10.0;
  /// A sphere hits when it holds at least this many points (1 = SEPO; more rejects stray points).
  int min_points = 1;

  bool IsValid(std::string* why = nullptr) const;
};

struct HitPoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< the hit cloud point, camera frame
  double t_m = 0.0;                             ///< its distance along the ray (projection), metres
  double distance_to_ray_m = 0.0;               ///< its distance from the line, metres
  int spheres_tested = 0;                       ///< spheres swept before the hit
};

/// A hashed voxel grid over a point cloud (non-finite points are dropped). Invariant: every
/// finite point is stored exactly once, in the voxel containing it.
class VoxelGrid {
 public:
  /// @throws std::invalid_argument if voxel_m <= 0.
  VoxelGrid(std::span<const Eigen::Vector3f> cloud, double voxel_m);

  double voxel_m() const { return voxel_m_; }
  std::size_t size() const { return points_.size(); }
  std::size_t occupied_voxels() const { return cells_.size(); }
  /// Bounding box of the finite points (meaningless when size() == 0).
  const Eigen::Vector3d& lower() const { return lo_; }
  const Eigen::Vector3d& upper() const { return hi_; }

  /// Calls f(point) for every point within `radius_m` of `centre` (radius_m <= voxel_m).
  template <class F>
  void ForEachWithin(const Eigen::Vector3d& centre, double radius_m, F&& f) const;

 private:
  using Key = std::uint64_t;
  Key KeyOf(long long i, long long j, long long k) const;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d lo_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi_ = Eigen::Vector3d::Zero();
  double voxel_m_ = 0.0;
  std::vector<Eigen::Vector3f> points_;                                     // sorted by voxel
  std::unordered_map<Key, std::pair<std::uint32_t, std::uint32_t>> cells_;  // [begin, end)
};

/// The SEPO sweep: spheres of radius r centred at origin + t*direction, t from
/// reach + start_beyond_reach_m to max_range_m (clipped to the cloud's bounding box); at the
/// first sphere holding >= min_points points, the point nearest to the line among that sphere's
/// and the next sphere's points (so a surface the first sphere only grazes is hit where the line
/// crosses it). nullopt when the ray meets no point.
/// @throws std::invalid_argument if the options are invalid or the grid's voxel is smaller than
/// the radius.
std::optional<HitPoint> FindHitPoint(const VoxelGrid& grid, const Ray& ray,
                                     const HitPointOptions& options = {});

// ---- implementation of the template ----
template <class F>
void VoxelGrid::ForEachWithin(const Eigen::Vector3d& centre, double radius_m, F&& f) const {
  const Eigen::Vector3d rel = (centre - origin_) / voxel_m_;
  const long long ci = static_cast<long long>(std::floor(rel.x()));
  const long long cj = static_cast<long long>(std::floor(rel.y()));
  const long long ck = static_cast<long long>(std::floor(rel.z()));
  const double r2 = radius_m * radius_m;
  for (long long i = ci - 1; i <= ci + 1; ++i) {
    for (long long j = cj - 1; j <= cj + 1; ++j) {
      for (long long k = ck - 1; k <= ck + 1; ++k) {
        const auto it = cells_.find(KeyOf(i, j, k));
        if (it == cells_.end()) continue;
        for (std::uint32_t n = it->second.first; n < it->second.second; ++n) {
          const Eigen::Vector3d p = points_[n].cast<double>();
          if ((p - centre).squaredNorm() <= r2) f(p);
        }
      }
    }
  }
}

}  // namespace pointing::direction
