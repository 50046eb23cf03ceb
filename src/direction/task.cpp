#include "direction/task.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "common/check.h"

namespace pointing::direction {

using dataset::SceneObject;
using dataset::Task;

bool TaskOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(angular_tolerance_deg >= 0.0 && angular_tolerance_deg < 90.0))
    return fail("angular_tolerance_deg must be in [0, 90)");
  if (!(max_object_distance_m > 0.0)) return fail("max_object_distance_m must be > 0");
  if (!(max_floor_distance_m > 0.0)) return fail("max_floor_distance_m must be > 0");
  return true;
}

namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kMinDepth = 1e-4;  // m: the box is clipped to t >= this before projecting

using Vec2 = Eigen::Vector2d;

double Cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// A box's outline after clipping: at most its 8 corners plus one point per clipped edge (12).
constexpr std::size_t kMaxOutline = 20;

// Andrew's monotone chain over pts[0, n) (sorted in place) into hull (room for 2 n points);
// counter-clockwise, no repeated first point. Returns the hull's size. Fixed arrays: no heap
// allocation per call (docs/performance.md).
std::size_t ConvexHull(Vec2* pts, std::size_t n, Vec2* hull) {
  std::sort(pts, pts + n, [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (n < 3) {
    std::copy(pts, pts + n, hull);
    return n;
  }
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && Cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = n - 1, t = k + 1; i-- > 0;) {
    while (k >= t && Cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  return k - 1;
}

double DistanceToSegment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

// Signed distance from the origin to a convex polygon: negative inside.
double SignedDistanceFromOrigin(const Vec2* hull, std::size_t n) {
  const Vec2 o = Vec2::Zero();
  if (n == 1) return hull[0].norm();
  double d = std::numeric_limits<double>::infinity();
  bool inside = n >= 3;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2& a = hull[i];
    const Vec2& b = hull[(i + 1) % n];
    d = std::min(d, DistanceToSegment(o, a, b));
    if (Cross(a, b, o) < 0) inside = false;
  }
  return inside ? -d : d;
}

std::array<Eigen::Vector3d, 8> Corners(const SceneObject& box) {
  std::array<Eigen::Vector3d, 8> c;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 1) ? 0.5 : -0.5, (i & 2) ? 0.5 : -0.5, (i & 4) ? 0.5 : -0.5);
    c[i] = box.center + s.cwiseProduct(box.size);
  }
  return c;
}

bool Inside(const SceneObject& box, const Eigen::Vector3d& p) {
  return ((p - box.center).cwiseAbs().array() <= 0.5 * box.size.array()).all();
}

// Slab test: distance along the ray where it enters the box, nullopt when it misses.
std::optional<double> EnterBox(const Ray& ray, const SceneObject& box) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double lo = box.center[a] - 0.5 * box.size[a], hi = box.center[a] + 0.5 * box.size[a];
    const double o = ray.origin[a], d = ray.direction[a];
    if (std::abs(d) < 1e-12) {
      if (o < lo || o > hi) return std::nullopt;
      continue;
    }
    double ta = (lo - o) / d, tb = (hi - o) / d;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  return t0;
}

// Extent of an axis-aligned box along a unit direction w.
double Extent(const Eigen::Vector3d& size, const Eigen::Vector3d& w) {
  return w.cwiseAbs().dot(size);
}

}  // namespace

std::optional<TargetCandidate> AngularDistance(const Ray& ray, const SceneObject& box) {
  TargetCandidate c;
  c.id = box.id;
  c.distance_m = (box.center - ray.origin).norm();
  if (Inside(box, ray.origin)) {
    c.angle_deg = 0.0;
    c.signed_angle_deg = -90.0;
    return c;
  }
  const Eigen::Vector3d& d = ray.direction;
  const Eigen::Vector3d e1 = d.unitOrthogonal();
  const Eigen::Vector3d e2 = d.cross(e1);
  const auto corners = Corners(box);
  std::array<double, 8> t;
  for (int i = 0; i < 8; ++i) t[i] = (corners[i] - ray.origin).dot(d);
  std::array<Vec2, kMaxOutline> projected;
  std::size_t n = 0;
  auto add = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d r = p - ray.origin;
    const double depth = std::max(r.dot(d), kMinDepth);
    projected[n++] = Vec2(r.dot(e1) / depth, r.dot(e2) / depth);
  };
  for (int i = 0; i < 8; ++i) {
    if (t[i] >= kMinDepth) add(corners[i]);
  }
  // Box edges join corners that differ in one index bit; clip those crossing t = kMinDepth.
  for (int i = 0; i < 8; ++i) {
    for (int bit : {1, 2, 4}) {
      const int j = i | bit;
      if (j == i) continue;
      if ((t[i] >= kMinDepth) == (t[j] >= kMinDepth)) continue;
      const double s = (kMinDepth - t[i]) / (t[j] - t[i]);
      add(corners[i] + s * (corners[j] - corners[i]));
    }
  }
  if (n == 0) return std::nullopt;
  std::array<Vec2, 2 * kMaxOutline> hull;
  const std::size_t hull_size = ConvexHull(projected.data(), n, hull.data());
  const double signed_dist = SignedDistanceFromOrigin(hull.data(), hull_size);
  c.signed_angle_deg = std::copysign(std::atan(std::abs(signed_dist)) * kRadToDeg, signed_dist);
  c.angle_deg = std::max(0.0, c.signed_angle_deg);
  return c;
}

std::optional<CursorHit> IntersectScreen(const Ray& ray, const SceneObject& screen) {
  const Eigen::Vector3d n = screen.normal.normalized();
  const Eigen::Vector3d up = (screen.up - screen.up.dot(n) * n).normalized();
  const Eigen::Vector3d u_axis = up.cross(n);
  const double width = Extent(screen.size, u_axis), height = Extent(screen.size, up);
  if (!(width > 0.0 && height > 0.0) || !n.allFinite() || !up.allFinite()) return std::nullopt;
  const Eigen::Vector3d face = screen.center + 0.5 * Extent(screen.size, n) * n;
  const double denom = ray.direction.dot(n);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const double t = (face - ray.origin).dot(n) / denom;
  if (!(t > 0.0)) return std::nullopt;
  const Eigen::Vector3d hit = ray.At(t);
  const Eigen::Vector3d rel = hit - face;
  CursorHit c;
  c.screen = screen.id;
  c.u_m = rel.dot(u_axis) + 0.5 * width;
  c.v_m = 0.5 * height - rel.dot(up);
  if (c.u_m < 0.0 || c.u_m > width || c.v_m < 0.0 || c.v_m > height) return std::nullopt;
  c.u = c.u_m / width;
  c.v = c.v_m / height;
  c.p_camera = hit;
  c.distance_m = t;
  return c;
}

std::optional<Eigen::Vector3d> IntersectPlane(const Ray& ray, const Eigen::Vector3d& point,
                                              const Eigen::Vector3d& normal,
                                              double max_distance_m) {
  const double denom = ray.direction.dot(normal);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const double t = (point - ray.origin).dot(normal) / denom;
  if (!(t > 0.0) || t > max_distance_m) return std::nullopt;
  return ray.At(t);
}

TaskResolution ResolveTask(const Ray& ray, const dataset::Scene& scene,
                           const TaskOptions& options) {
  TaskResolution out;
  ResolveTask(ray, scene, options, &out);
  return out;
}

void ResolveTask(const Ray& ray, const dataset::Scene& scene, const TaskOptions& options,
                 TaskResolution* resolution) {
  std::string why;
  POINTING_CHECK(options.IsValid(&why), "TaskOptions: " + why);
  TaskResolution& out = *resolution;
  out.candidates.clear();                        // keeps its capacity
  out.candidates.reserve(scene.objects.size());  // so it grows once, not when more candidates come
  out.confidence = 0.0;
  out.cursor.reset();
  out.direction_camera = ray.direction;
  out.floor_point_camera =
      IntersectPlane(ray, scene.floor_point, scene.floor_normal, options.max_floor_distance_m);
  out.floor_reach_m = 0.0;
  if (out.floor_point_camera) {
    const Eigen::Vector3d n = scene.floor_normal.normalized();
    const Eigen::Vector3d d = *out.floor_point_camera - ray.origin;
    out.floor_reach_m = (d - d.dot(n) * n).norm();
  }

  std::optional<CursorHit> cursor;
  for (const SceneObject& object : scene.objects) {
    if (object.kind == SceneObject::Kind::kScreen) {
      auto hit = IntersectScreen(ray, object);
      if (hit && (!cursor || hit->distance_m < cursor->distance_m)) cursor = std::move(hit);
      continue;
    }
    auto c = AngularDistance(ray, object);
    if (c && c->angle_deg <= options.angular_tolerance_deg &&
        c->distance_m <= options.max_object_distance_m) {
      out.candidates.push_back(std::move(*c));
    }
  }
  std::sort(out.candidates.begin(), out.candidates.end(),
            [](const TargetCandidate& a, const TargetCandidate& b) {
              return a.angle_deg < b.angle_deg ||
                     (a.angle_deg == b.angle_deg && a.distance_m < b.distance_m);
            });

  if (cursor) {
    // An object the ray really hits in front of the screen occludes it.
    bool occluded = false;
    if (!out.candidates.empty() && out.candidates.front().angle_deg == 0.0) {
      const SceneObject* obj = scene.Find(out.candidates.front().id);
      const auto t_enter = obj ? EnterBox(ray, *obj) : std::nullopt;
      occluded = t_enter && *t_enter < cursor->distance_m;
    }
    if (!occluded) {
      out.task = Task::kVirtualMouse;
      out.cursor = std::move(cursor);
      return;
    }
  }
  if (!out.candidates.empty()) {
    out.task = Task::kTargetSelection;
    const double tol = options.angular_tolerance_deg;
    const double s = out.candidates.front().signed_angle_deg;
    out.confidence =
        tol > 0.0 ? std::clamp((tol - s) / (2.0 * tol), 0.0, 1.0) : (s <= 0 ? 1.0 : 0.0);
    return;
  }
  out.task = Task::kRobotGuidance;
}

}  // namespace pointing::direction
