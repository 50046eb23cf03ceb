#include "direction/hit_point.h"

#include <algorithm>
#include <limits>
#include <numeric>

#include "common/check.h"

namespace pointing::direction {

namespace {
constexpr long long kAxisCells = 1LL << 21;  // 21 bits per axis in a key
constexpr std::uint64_t kNoKey = std::numeric_limits<std::uint64_t>::max();
}  // namespace

bool HitPointOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(sphere_radius_m > 0.0)) return fail("sphere_radius_m must be > 0");
  if (!(step_fraction > 0.0 && step_fraction <= 2.0))
    return fail("step_fraction must be in (0, 2]");
  if (!(start_beyond_reach_m >= 0.0)) return fail("start_beyond_reach_m must be >= 0");
  if (!(max_range_m > 0.0)) return fail("max_range_m must be > 0");
  if (min_points < 1) return fail("min_points must be >= 1");
  return true;
}

VoxelGrid::Key VoxelGrid::KeyOf(long long i, long long j, long long k) const {
  if (i < 0 || j < 0 || k < 0 || i >= kAxisCells || j >= kAxisCells || k >= kAxisCells)
    return kNoKey;
  return (static_cast<Key>(i) << 42) | (static_cast<Key>(j) << 21) | static_cast<Key>(k);
}

VoxelGrid::VoxelGrid(std::span<const Eigen::Vector3f> cloud, double voxel_m) : voxel_m_(voxel_m) {
  POINTING_CHECK(voxel_m > 0.0, "VoxelGrid: voxel_m must be > 0");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  std::vector<Eigen::Vector3f> finite;
  finite.reserve(cloud.size());
  for (const auto& p : cloud) {
    if (!p.allFinite()) continue;  // stereo clouds carry NaN/inf for unmatched pixels
    finite.push_back(p);
    lo = lo.cwiseMin(p.cast<double>());
    hi = hi.cwiseMax(p.cast<double>());
  }
  if (finite.empty()) return;
  // One empty voxel of margin so that neighbour lookups never go negative for in-cloud queries.
  origin_ = lo - Eigen::Vector3d::Constant(voxel_m);
  POINTING_CHECK(((hi - origin_) / voxel_m).maxCoeff() < static_cast<double>(kAxisCells - 2),
                 "VoxelGrid: cloud extent too large for the voxel size");
  std::vector<std::pair<Key, std::uint32_t>> keyed(finite.size());
  for (std::uint32_t n = 0; n < finite.size(); ++n) {
    const Eigen::Vector3d rel = (finite[n].cast<double>() - origin_) / voxel_m_;
    keyed[n] = {KeyOf(static_cast<long long>(std::floor(rel.x())),
                      static_cast<long long>(std::floor(rel.y())),
                      static_cast<long long>(std::floor(rel.z()))),
                n};
  }
  std::sort(keyed.begin(), keyed.end());
  points_.reserve(finite.size());
  for (std::uint32_t n = 0; n < keyed.size(); ++n) {
    points_.push_back(finite[keyed[n].second]);
    auto [it, inserted] = cells_.try_emplace(keyed[n].first, n, n + 1);
    if (!inserted) it->second.second = n + 1;
  }
  lo_ = lo;
  hi_ = hi;
}

std::optional<HitPoint> FindHitPoint(const VoxelGrid& grid, const Ray& ray,
                                     const HitPointOptions& options) {
  std::string why;
  POINTING_CHECK(options.IsValid(&why), "HitPointOptions: " + why);
  const double r = options.sphere_radius_m;
  POINTING_CHECK(grid.voxel_m() >= r, "FindHitPoint: the grid's voxel is smaller than the radius");
  if (grid.size() == 0) return std::nullopt;

  double t_begin = ray.reach_m + options.start_beyond_reach_m;
  double t_end = options.max_range_m;
  // Clip the sweep to the cloud's bounding box grown by r (slab test).
  const Eigen::Vector3d lo = grid.lower() - Eigen::Vector3d::Constant(r);
  const Eigen::Vector3d hi = grid.upper() + Eigen::Vector3d::Constant(r);
  for (int a = 0; a < 3; ++a) {
    const double o = ray.origin[a], d = ray.direction[a];
    if (std::abs(d) < 1e-12) {
      if (o < lo[a] || o > hi[a]) return std::nullopt;
      continue;
    }
    double ta = (lo[a] - o) / d, tb = (hi[a] - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t_begin = std::max(t_begin, ta);
    t_end = std::min(t_end, tb);
  }
  if (t_begin > t_end) return std::nullopt;

  const double step = options.step_fraction * r;
  HitPoint hit;
  // Sweep spheres (SEPO eq. 2: radius r at l(t)) until one holds min_points points; then the hit
  // is the point nearest to the line among that sphere's and the next one's points (the next
  // sphere contains the line's own crossing of a surface that the first one only grazed).
  std::optional<double> first_hit_t;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (double t = t_begin; t <= t_end + step; t += step) {
    if (!first_hit_t && t > t_end + 1e-12) break;
    ++hit.spheres_tested;
    const Eigen::Vector3d centre = ray.At(t);
    int count = 0;
    grid.ForEachWithin(centre, r, [&](const Eigen::Vector3d& p) {
      ++count;
      const double tp = (p - ray.origin).dot(ray.direction);
      const double d2 = (p - ray.At(tp)).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        hit.p = p;
        hit.t_m = tp;
      }
    });
    if (first_hit_t) break;  // the sphere after the first hit has been added
    if (count >= options.min_points) {
      first_hit_t = t;
    } else {
      best_d2 = std::numeric_limits<double>::infinity();  // too few points: not a hit
    }
  }
  if (!first_hit_t) return std::nullopt;
  hit.distance_to_ray_m = std::sqrt(best_d2);
  return hit;
  return std::nullopt;
}

}  // namespace pointing::direction
