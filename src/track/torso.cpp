#include "track/torso.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "common/check.h"

namespace pointing::track {

bool TorsoOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(band_height_m > 0.0) || !(band_half_width_ratio > 0.0))
    return fail("band_height_m and band_half_width_ratio must be > 0");
  if (!(depth_near_m > 0.0) || !(depth_far_m > 0.0))
    return fail("depth_near_m and depth_far_m must be > 0");
  if (max_samples < 2 || min_samples < 2) return fail("max_samples and min_samples must be >= 2");
  if (rounds < 0) return fail("rounds must be >= 0");
  if (!(outlier_sigmas > 0.0) || !(min_sigma_m > 0.0))
    return fail("outlier_sigmas and min_sigma_m must be > 0");
  if (!(min_span_m >= 0.0)) return fail("min_span_m must be >= 0");
  if (!(max_yaw_deg > 0.0 && max_yaw_deg < 90.0)) return fail("max_yaw_deg must be in (0, 90)");
  if (!(time_constant_s >= 0.0)) return fail("time_constant_s must be >= 0");
  if (!(max_hold_s >= 0.0)) return fail("max_hold_s must be >= 0");
  return true;
}

namespace {

struct Line {
  double a = 0.0, b = 0.0;  // z = a + b (x - x0)
};

// Least squares of z on x over the samples with keep[i].
bool Fit(const std::vector<Eigen::Vector2d>& xz, const std::vector<char>& keep, Line* line) {
  double n = 0, sx = 0, sz = 0, sxx = 0, sxz = 0;
  for (std::size_t i = 0; i < xz.size(); ++i) {
    if (!keep[i]) continue;
    n += 1, sx += xz[i].x(), sz += xz[i].y();
    sxx += xz[i].x() * xz[i].x(), sxz += xz[i].x() * xz[i].y();
  }
  const double det = n * sxx - sx * sx;
  if (n < 2 || !(det > 1e-12)) return false;
  line->b = (n * sxz - sx * sz) / det;
  line->a = (sz - line->b * sx) / n;
  return true;
}

// Reorders *v: in place, so the per-frame fit allocates nothing (pointing::Median takes a copy);
// the upper middle value for an even count.
double Median(std::vector<double>* v) {
  const auto mid = v->begin() + static_cast<std::ptrdiff_t>(v->size() / 2);
  std::nth_element(v->begin(), mid, v->end());
  return *mid;
}

}  // namespace

TorsoEstimator::TorsoEstimator(const TorsoOptions& options) : options_(options) {
  std::string why;
  POINTING_CHECK(options.IsValid(&why), "TorsoOptions: " + why);
  const auto n = static_cast<std::size_t>(options.max_samples) * 2;
  xz_.reserve(n);
  keep_.reserve(n);
  values_.reserve(n);
}

std::optional<TorsoEstimate> TorsoEstimator::Estimate(const detect::StereoCamera& camera,
                                                      detect::DepthProvider* depth,
                                                      const Eigen::Vector3d& face_camera,
                                                      double drop_m, double half_width_m) {
  const TorsoOptions& options = options_;
  POINTING_CHECK(depth != nullptr, "EstimateTorso needs depth");
  const Eigen::Vector3d& f = face_camera;
  if (f.z() < 0.3 || !(half_width_m > 0.0)) return std::nullopt;
  const double w = options.band_half_width_ratio * half_width_m;
  const Eigen::Vector2d lo = camera.Project(f + Eigen::Vector3d(-w, drop_m, 0.0));
  const Eigen::Vector2d hi =
      camera.Project(f + Eigen::Vector3d(w, drop_m + options.band_height_m, 0.0));
  const cv::Rect wanted(
      cv::Point(static_cast<int>(std::floor(lo.x())), static_cast<int>(std::floor(lo.y()))),
      cv::Point(static_cast<int>(std::ceil(hi.x())) + 1, static_cast<int>(std::ceil(hi.y())) + 1));
  if (wanted.width < 2 || wanted.height < 1) return std::nullopt;
  cv::Mat z;
  const double z_lo = f.z() - options.depth_near_m, z_hi = f.z() + options.depth_far_m;
  const cv::Rect zr = depth->Roi(wanted, z_lo, z_hi, &z);
  if (zr.empty()) return std::nullopt;
  const int step = std::max(
      1,
      static_cast<int>(std::ceil(std::sqrt(static_cast<double>(zr.area()) / options.max_samples))));
  // Samples (x - x_face, z), metres, of the measured pixels.
  std::vector<Eigen::Vector2d>& xz = xz_;
  xz.clear();
  for (int v = 0; v < z.rows; v += step) {
    const float* row = z.ptr<float>(v);
    for (int u = 0; u < z.cols; u += step) {
      const float d = row[u];
      // RGB-D depths are not limited to the searched range.
      if (!std::isfinite(d) || d < z_lo || d > z_hi) continue;
      const Eigen::Vector3d p = camera.Backproject(zr.x + u + 0.5, zr.y + v + 0.5, d);
      xz.emplace_back(p.x() - f.x(), p.z());
    }
  }
  if (static_cast<int>(xz.size()) < options.min_samples) return std::nullopt;

  // Start flat at the median depth, keeping what lies within the depth band of a body.
  std::vector<double>& values = values_;
  values.clear();
  for (const auto& s : xz) values.push_back(s.y());
  Line line{Median(&values), 0.0};
  std::vector<char>& keep = keep_;
  keep.assign(xz.size(), 1);
  const auto residual = [&](std::size_t i) { return xz[i].y() - (line.a + line.b * xz[i].x()); };
  double sigma = 0.25 / options.outlier_sigmas;
  for (int round = 0; round <= options.rounds; ++round) {
    for (std::size_t i = 0; i < xz.size(); ++i) {
      keep[i] = std::abs(residual(i)) <= options.outlier_sigmas * sigma;
    }
    if (!Fit(xz, keep, &line)) return std::nullopt;
    values.clear();
    for (std::size_t i = 0; i < xz.size(); ++i) {
      if (keep[i]) values.push_back(std::abs(residual(i)));
    }
    sigma = std::max(options.min_sigma_m, 1.4826 * Median(&values));
  }
  TorsoEstimate out;
  double x_lo = 1e9, x_hi = -1e9, ss = 0.0;
  for (std::size_t i = 0; i < xz.size(); ++i) {
    if (!keep[i]) continue;
    const double r = residual(i);
    ++out.samples, ss += r * r;
    x_lo = std::min(x_lo, xz[i].x()), x_hi = std::max(x_hi, xz[i].x());
  }
  if (out.samples < options.min_samples || x_hi - x_lo < options.min_span_m) return std::nullopt;
  out.rms_m = std::sqrt(ss / out.samples);
  const double max_yaw = options.max_yaw_deg * M_PI / 180.0;
  out.yaw_rad = std::clamp(std::atan(line.b), -max_yaw, max_yaw);
  out.surface_camera = Eigen::Vector3d(f.x(), f.y() + drop_m, line.a);
  return out;
}

std::optional<TorsoEstimate> TorsoEstimator::Update(const detect::StereoCamera& camera,
                                                    detect::DepthProvider* depth,
                                                    const Eigen::Vector3d& face_camera,
                                                    double drop_m, double half_width_m,
                                                    double time_s) {
  const auto now = Estimate(camera, depth, face_camera, drop_m, half_width_m);
  if (!now) {
    filtered_.reset();
    return now;
  }
  if (!filtered_ || options_.time_constant_s <= 0.0 || !(time_s > last_time_s_)) {
    filtered_ = now;
  } else {
    const double alpha = 1.0 - std::exp(-(time_s - last_time_s_) / options_.time_constant_s);
    filtered_->yaw_rad += alpha * (now->yaw_rad - filtered_->yaw_rad);
    const double z = filtered_->surface_camera.z() +
                     alpha * (now->surface_camera.z() - filtered_->surface_camera.z());
    // The surface follows the face across the image; only its depth is filtered.
    filtered_->surface_camera =
        Eigen::Vector3d(now->surface_camera.x(), now->surface_camera.y(), z);
    filtered_->samples = now->samples;
    filtered_->rms_m = now->rms_m;
  }
  last_time_s_ = time_s;
  return filtered_;
}

std::optional<TorsoEstimate> TorsoEstimator::Hold(double time_s) const {
  if (!filtered_ || !(options_.max_hold_s > 0.0) || time_s - last_time_s_ > options_.max_hold_s)
    return std::nullopt;
  return filtered_;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> TurnedShoulders(const Eigen::Vector3d& centre_camera,
                                                            double yaw_rad, double half_width_m,
                                                            bool faces_camera) {
  const Eigen::Vector3d across(std::cos(yaw_rad), 0.0, std::sin(yaw_rad));  // towards camera +x
  const double side = faces_camera ? 1.0 : -1.0;
  return {centre_camera + side * half_width_m * across,
          centre_camera - side * half_width_m * across};
}

}  // namespace pointing::track
