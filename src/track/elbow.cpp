#include "track/elbow.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "common/check.h"

namespace pointing::track {

bool ElbowOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(upper_arm_ratio > 0.0) || !(forearm_ratio > 0.0))
    return fail("upper_arm_ratio and forearm_ratio must be > 0");
  if (!(head_height_ratio > 0.0 && head_height_ratio <= 1.0))
    return fail("head_height_ratio must be in (0, 1]");
  if (!(min_elevation_deg >= 0.0 && min_elevation_deg < 180.0))
    return fail("min_elevation_deg must be in [0, 180)");
  if (candidates < 4) return fail("candidates must be >= 4");
  if (forearm_samples < 2 || upper_arm_samples < 2) return fail("samples must be >= 2");
  if (!(forearm_extent > 0.0 && forearm_extent <= 1.0) ||
      !(upper_arm_start >= 0.0 && upper_arm_start < 1.0)) {
    return fail("forearm_extent must be in (0, 1], upper_arm_start in [0, 1)");
  }
  if (!(depth_sigma_m > 0.0) || !(disparity_sigma_px >= 0.0) || !(arm_radius_m >= 0.0))
    return fail("depth_sigma_m must be > 0, disparity_sigma_px and arm_radius_m >= 0");
  if (!(neutral_score >= 0.0 && neutral_score <= 1.0))
    return fail("neutral_score must be in [0, 1]");
  if (!(depth_search_near_m >= 0.0) || !(depth_search_far_m >= 0.0))
    return fail("depth_search_near_m and depth_search_far_m must be >= 0");
  return true;
}

std::optional<ElbowEstimate> EstimateElbow(const detect::StereoCamera& camera,
                                           detect::DepthProvider* depth,
                                           const Eigen::Vector3d& shoulder_camera,
                                           const Eigen::Vector3d& hand_camera, double height_m,
                                           const Eigen::Vector3d& down_camera,
                                           const ElbowOptions& options) {
  std::string why;
  POINTING_CHECK(options.IsValid(&why), "ElbowOptions: " + why);
  POINTING_CHECK(depth != nullptr && height_m > 0.0, "EstimateElbow needs depth and a height");
  const Eigen::Vector3d& s = shoulder_camera;
  const Eigen::Vector3d& h = hand_camera;
  const double a = options.upper_arm_ratio * height_m, b = options.forearm_ratio * height_m;
  const Eigen::Vector3d sh = h - s;
  const double d = sh.norm();
  if (d < 1e-3 || s.z() < 0.2 || h.z() < 0.2) return std::nullopt;
  const Eigen::Vector3d axis = sh / d;
  if (axis.dot(down_camera.normalized()) > std::cos(options.min_elevation_deg * M_PI / 180.0))
    return std::nullopt;  // hanging at rest
  ElbowEstimate out;
  // The circle: centre on the shoulder-hand line at x from the shoulder, radius r.
  double x = a, r = 0.0;
  if (d < a + b) {
    x = (d * d + a * a - b * b) / (2.0 * d);
    r = std::sqrt(std::max(0.0, a * a - x * x));
  } else {
    out.straight = true;
  }
  const Eigen::Vector3d centre = s + x * axis;
  // In-plane basis: e1 the downward direction across the line (the circle's lowest point), e2.
  Eigen::Vector3d e1 = down_camera - down_camera.dot(axis) * axis;
  if (e1.norm() < 1e-6) e1 = axis.unitOrthogonal();
  e1.normalize();
  const Eigen::Vector3d e2 = axis.cross(e1);

  // The depth over every candidate's arm.
  Eigen::Vector2d lo = camera.Project(s).cwiseMin(camera.Project(h));
  Eigen::Vector2d hi = camera.Project(s).cwiseMax(camera.Project(h));
  double z_near = std::min(s.z(), h.z()), z_far = std::max(s.z(), h.z());
  for (const double sign : {-1.0, 1.0}) {
    for (const Eigen::Vector3d& e : {e1, e2}) {
      const Eigen::Vector3d p = centre + sign * r * e;
      if (p.z() < 0.2) continue;
      lo = lo.cwiseMin(camera.Project(p)), hi = hi.cwiseMax(camera.Project(p));
      z_near = std::min(z_near, p.z()), z_far = std::max(z_far, p.z());
    }
  }
  const cv::Rect wanted(
      cv::Point(static_cast<int>(std::floor(lo.x())) - 2, static_cast<int>(std::floor(lo.y())) - 2),
      cv::Point(static_cast<int>(std::ceil(hi.x())) + 3, static_cast<int>(std::ceil(hi.y())) + 3));
  cv::Mat z;
  const cv::Rect zr = depth->Roi(wanted, z_near - options.depth_search_near_m,
                                 z_far + options.depth_search_far_m, &z);
  if (zr.empty()) return std::nullopt;

  const double fb = camera.focal_px * camera.baseline_m;
  const auto score_of = [&](const Eigen::Vector3d& p, int* samples) {
    if (p.z() < 0.2) return 0.0;
    const Eigen::Vector2d uv = camera.Project(p);
    const int u = static_cast<int>(std::floor(uv.x())) - zr.x;
    const int v = static_cast<int>(std::floor(uv.y())) - zr.y;
    if (u < 0 || v < 0 || u >= z.cols || v >= z.rows) return 0.0;
    const float measured = z.at<float>(v, u);
    if (!std::isfinite(measured)) return options.neutral_score;
    ++*samples;
    const double expected = p.z() - options.arm_radius_m;
    const double sigma =
        std::max(options.depth_sigma_m,
                 fb > 0.0 ? expected * expected * options.disparity_sigma_px / fb : 0.0);
    const double dz = measured - expected;
    if (dz < -2.0 * sigma) return options.neutral_score;  // hidden behind something nearer
    return std::exp(-dz * dz / (2.0 * sigma * sigma));
  };
  const auto arm_score = [&](const Eigen::Vector3d& elbow, int* samples) {
    double sum = 0.0;
    for (int i = 0; i < options.forearm_samples; ++i) {
      const double t = options.forearm_extent * i / (options.forearm_samples - 1);
      sum += score_of(elbow + t * (h - elbow), samples);
    }
    for (int i = 0; i < options.upper_arm_samples; ++i) {
      const double t = options.upper_arm_start +
                       (1.0 - options.upper_arm_start) * i / (options.upper_arm_samples - 1);
      sum += score_of(s + t * (elbow - s), samples);
    }
    return sum;
  };

  if (out.straight) {
    out.p_camera = centre;
    out.score = arm_score(centre, &out.samples);
    if (out.samples == 0) return std::nullopt;
    return out;
  }
  double best = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < options.candidates; ++k) {
    const double angle = 2.0 * M_PI * k / options.candidates;
    const Eigen::Vector3d elbow = centre + r * (std::cos(angle) * e1 + std::sin(angle) * e2);
    int samples = 0;
    const double score = arm_score(elbow, &samples);
    const double total = score + options.hanging_prior * std::cos(angle);
    if (samples > 0 && total > best) {
      best = total;
      out.p_camera = elbow;
      out.score = score;
      out.samples = samples;
    }
  }
  if (out.samples == 0) return std::nullopt;
  return out;
}

}  // namespace pointing::track
