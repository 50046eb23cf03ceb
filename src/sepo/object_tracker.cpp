#include "sepo/object_tracker.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>
#include <stdexcept>
#include <vector>

#include "capture/depth.h"
#include "common/check.h"

namespace pointing::sepo {

Eigen::Vector2d StereoGeometry::Project(const Eigen::Vector3d& p_camera) const {
  return {cx_px + focal_px * p_camera.x() / p_camera.z(),
          cy_px + focal_px * p_camera.y() / p_camera.z()};
}

Eigen::Vector3d StereoGeometry::Backproject(double u_px, double v_px, double z_m) const {
  return {(u_px - cx_px) * z_m / focal_px, (v_px - cy_px) * z_m / focal_px, z_m};
}

std::string_view ToString(TrackStatus status) {
  switch (status) {
    case TrackStatus::kTracking:
      return "tracking";
    case TrackStatus::kNotStarted:
      return "not_started";
    case TrackStatus::kCollapsed:
      return "collapsed";
    case TrackStatus::kTooSmall:
      return "too_small";
    case TrackStatus::kLeftImage:
      return "left_image";
    case TrackStatus::kNoDepth:
      return "no_depth";
    case TrackStatus::kNoContrast:
      return "no_contrast";
    case TrackStatus::kSpread:
      return "spread";
  }
  return "not_started";
}

bool ObjectTrackerOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(start_window_m > 0)) return fail("start_window_m must be > 0");
  if (min_start_window_px < 3) return fail("min_start_window_px must be >= 3");
  if (hue_bins < 2 || hue_bins > 180) return fail("hue_bins must be in [2, 180]");
  if (min_saturation < 0 || min_saturation > 255 || min_value < 0 || min_value > 255)
    return fail("min_saturation and min_value must be in [0, 255]");
  if (max_iterations < 1 || !(epsilon_px > 0)) return fail("CamShift termination must be > 0");
  if (min_window_px < 1) return fail("min_window_px must be >= 1");
  if (!(max_window_fraction > 0 && max_window_fraction <= 1))
    return fail("max_window_fraction must be in (0, 1]");
  if (!(min_contrast >= 1)) return fail("min_contrast must be >= 1");
  if (!(min_coloured_fraction >= 0 && min_coloured_fraction <= 1))
    return fail("min_coloured_fraction must be in [0, 1]");
  if (!(min_back_projection >= 0 && min_back_projection < 255))
    return fail("min_back_projection must be in [0, 255)");
  if (object_back_projection < 1 || object_back_projection > 255)
    return fail("object_back_projection must be in [1, 255]");
  if (!(border_margin_px >= 0)) return fail("border_margin_px must be >= 0");
  if (min_depth_pixels < 1) return fail("min_depth_pixels must be >= 1");
  if (!(depth_inlier_m > 0)) return fail("depth_inlier_m must be > 0");
  if (band_margin_px < 0) return fail("band_margin_px must be >= 0");
  if (num_disparities < 16 || num_disparities % 16 != 0)
    return fail("num_disparities must be a positive multiple of 16");
  if (block_size < 3 || block_size % 2 == 0) return fail("block_size must be odd and >= 3");
  return true;
}

struct ObjectTracker::Impl {
  StereoGeometry camera;
  ObjectTrackerOptions options;
  capture::DisparityEstimator stereo;
  bool running = false;
  cv::Mat hist;
  cv::Rect window;
  cv::Mat hsv, colour_mask, back_projection, disparity, band_depth;  // reused buffers

  Impl(const StereoGeometry& c, const ObjectTrackerOptions& o)
      : camera(c), options(o), stereo([&] {
          capture::DisparityOptions d;
          d.algorithm = capture::DisparityAlgorithm::kSemiGlobal;
          d.num_disparities = o.num_disparities;
          d.block_size = o.block_size;
          return d;
        }()) {}

  static void CheckImages(const TrackerImages& images) {
    POINTING_CHECK(!images.left_bgr.empty() && images.left_bgr.type() == CV_8UC3,
                   "ObjectTracker: the left image must be a non-empty CV_8UC3 image");
    if (!images.depth_m.empty()) {
      POINTING_CHECK(
          images.depth_m.type() == CV_32FC1 && images.depth_m.size() == images.left_bgr.size(),
          "ObjectTracker: depth_m must be CV_32FC1 of the left image's size");
    }
    if (images.depth_m.empty() && !images.right_bgr.empty()) {
      POINTING_CHECK(
          images.right_bgr.type() == CV_8UC3 && images.right_bgr.size() == images.left_bgr.size(),
          "ObjectTracker: right_bgr must be CV_8UC3 of the left image's size");
    }
  }

  // HSV, the mask of coloured pixels and the back-projection of the histogram.
  void Prepare(const cv::Mat& left) {
    cv::cvtColor(left, hsv, cv::COLOR_BGR2HSV);
    cv::inRange(hsv, cv::Scalar(0, options.min_saturation, options.min_value),
                cv::Scalar(180, 256, 256), colour_mask);
  }
  void BackProject() {
    const int channels[] = {0};
    const float hue_range[] = {0, 180};
    const float* ranges[] = {hue_range};
    cv::calcBackProject(&hsv, 1, channels, hist, back_projection, ranges);
    back_projection &= colour_mask;
  }

  TrackResult Fill(TrackStatus status, const cv::RotatedRect& box) const {
    TrackResult r;
    r.status = status;
    r.centre_px = Eigen::Vector2d(box.center.x, box.center.y);
    r.x_px = window.x;
    r.y_px = window.y;
    r.width_px = window.width;
    r.height_px = window.height;
    return r;
  }

  // Depth of the window's pixels: the caller's depth image, else SGBM on a band of the pair.
  const cv::Mat* DepthFor(const TrackerImages& images, const cv::Rect& roi) {
    if (!images.depth_m.empty()) return &images.depth_m;
    if (images.right_bgr.empty()) return nullptr;
    const cv::Rect image(0, 0, images.left_bgr.cols, images.left_bgr.rows);
    const int m = options.band_margin_px;
    // The band reaches num_disparities to the left so matching has its search range.
    cv::Rect band(roi.x - m - options.num_disparities, roi.y - m,
                  roi.width + 2 * m + options.num_disparities, roi.height + 2 * m);
    band &= image;
    if (band.area() == 0) return nullptr;
    stereo.Compute(images.left_bgr, images.right_bgr, &disparity, band);
    band_depth.create(disparity.size(), CV_32FC1);
    const float fb = static_cast<float>(camera.focal_px * camera.baseline_m);
    for (int v = 0; v < disparity.rows; ++v) {
      const float* d = disparity.ptr<float>(v);
      float* z = band_depth.ptr<float>(v);
      for (int u = 0; u < disparity.cols; ++u)
        z[u] = std::isfinite(d[u]) && d[u] > 0.5f ? fb / d[u] : NAN;
    }
    return &band_depth;
  }

  // Mean 3D point of the window's object pixels with depth (median-depth inliers).
  std::optional<Eigen::Vector3d> Locate(const TrackerImages& images, const cv::Rect& roi,
                                        int* used) {
    *used = 0;
    const cv::Mat* depth = DepthFor(images, roi);
    if (depth == nullptr) return std::nullopt;
    std::vector<float> zs;
    std::vector<cv::Point> pixels;
    for (int v = roi.y; v < roi.y + roi.height; ++v) {
      const std::uint8_t* bp = back_projection.ptr<std::uint8_t>(v);
      const float* z = depth->ptr<float>(v);
      for (int u = roi.x; u < roi.x + roi.width; ++u) {
        if (bp[u] < options.object_back_projection) continue;
        if (!std::isfinite(z[u]) || z[u] <= 0) continue;
        zs.push_back(z[u]);
        pixels.emplace_back(u, v);
      }
    }
    if (static_cast<int>(zs.size()) < options.min_depth_pixels) return std::nullopt;
    std::vector<float> sorted = zs;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double median = sorted[sorted.size() / 2];
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (std::size_t k = 0; k < zs.size(); ++k) {
      if (std::abs(zs[k] - median) > options.depth_inlier_m) continue;
      sum += camera.Backproject(pixels[k].x, pixels[k].y, zs[k]);
      ++n;
    }
    *used = n;
    if (n < options.min_depth_pixels) return std::nullopt;
    return sum / n;
  }

  TrackResult Step(const TrackerImages& images) {
    const cv::Mat& left = images.left_bgr;
    const cv::Rect image(0, 0, left.cols, left.rows);
    BackProject();
    const cv::RotatedRect box =
        cv::CamShift(back_projection, window,
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT,
                                      options.max_iterations, options.epsilon_px));
    window &= image;
    auto lose = [&](TrackStatus status) {
      running = false;
      return Fill(status, box);
    };
    if (window.area() == 0 || box.size.width <= 0 || box.size.height <= 0)
      return lose(TrackStatus::kCollapsed);
    const double mean_bp = cv::mean(back_projection(window))[0];
    if (mean_bp < options.min_back_projection) {
      TrackResult r = lose(TrackStatus::kCollapsed);
      r.back_projection = mean_bp;
      return r;
    }
    if (std::min(window.width, window.height) < options.min_window_px)
      return lose(TrackStatus::kTooSmall);
    if (window.area() > options.max_window_fraction * image.area())
      return lose(TrackStatus::kSpread);
    const double m = options.border_margin_px;
    if (box.center.x < m || box.center.y < m || box.center.x > left.cols - 1 - m ||
        box.center.y > left.rows - 1 - m)
      return lose(TrackStatus::kLeftImage);
    int used = 0;
    const auto p = Locate(images, window, &used);
    TrackResult r = Fill(TrackStatus::kTracking, box);
    r.back_projection = mean_bp;
    r.depth_pixels = used;
    if (!p) {
      running = false;
      r.status = TrackStatus::kNoDepth;
      return r;
    }
    r.p_camera = p;
    return r;
  }

  TrackResult Start(const TrackerImages& images, const Eigen::Vector3d& hit) {
    running = false;
    const cv::Mat& left = images.left_bgr;
    TrackResult lost;
    if (!hit.allFinite() || hit.z() <= 1e-3) {
      lost.status = TrackStatus::kLeftImage;
      return lost;
    }
    const Eigen::Vector2d uv = camera.Project(hit);
    lost.centre_px = uv;
    const cv::Rect image(0, 0, left.cols, left.rows);
    if (!(uv.x() >= 0 && uv.y() >= 0 && uv.x() <= left.cols - 1 && uv.y() <= left.rows - 1)) {
      lost.status = TrackStatus::kLeftImage;
      return lost;
    }
    const int side =
        std::max(options.min_start_window_px,
                 static_cast<int>(std::lround(options.start_window_m * camera.focal_px / hit.z())));
    window = cv::Rect(static_cast<int>(std::lround(uv.x())) - side / 2,
                      static_cast<int>(std::lround(uv.y())) - side / 2, side, side) &
             image;
    if (window.area() == 0) {
      lost.status = TrackStatus::kLeftImage;
      return lost;
    }
    Prepare(left);
    const cv::Mat mask_roi = colour_mask(window);
    const double coloured = cv::countNonZero(mask_roi) / static_cast<double>(window.area());
    if (coloured < options.min_coloured_fraction) {
      lost.status = TrackStatus::kNoContrast;
      return lost;
    }
    const int channels[] = {0};
    const int bins[] = {options.hue_bins};
    const float hue_range[] = {0, 180};
    const float* ranges[] = {hue_range};
    const cv::Mat hsv_roi = hsv(window);
    cv::calcHist(&hsv_roi, 1, channels, mask_roi, hist, 1, bins, ranges);
    // Background-weighted histogram (Comaniciu, Ramesh, Meer 2003, "Kernel-based object
    // tracking", sec. 6.1): a hue also common in the ring around the window (the table under a
    // box, the wall behind a clock) is weighted down by min(o* / o(b), 1), o the ring's hue
    // histogram and o* its smallest non-zero bin.
    const cv::Rect ring_box = cv::Rect(window.x - window.width, window.y - window.height,
                                       3 * window.width, 3 * window.height) &
                              image;
    cv::Mat ring_mask = colour_mask(ring_box).clone();
    ring_mask(window - ring_box.tl()).setTo(0);
    const cv::Mat hsv_ring = hsv(ring_box);
    cv::Mat ring_hist;
    cv::calcHist(&hsv_ring, 1, channels, ring_mask, ring_hist, 1, bins, ranges);
    float ring_min = 0;
    for (int b = 0; b < options.hue_bins; ++b) {
      const float o = ring_hist.at<float>(b);
      if (o > 0 && (ring_min == 0 || o < ring_min)) ring_min = o;
    }
    for (int b = 0; b < options.hue_bins; ++b) {
      const float o = ring_hist.at<float>(b);
      if (o > 0) hist.at<float>(b) *= std::min(1.0f, ring_min / o);
    }
    cv::normalize(hist, hist, 0, 255, cv::NORM_MINMAX);
    BackProject();
    // Contrast: the window's colour must be rarer in the ring around it (3x the window).
    const double inside_sum = cv::sum(back_projection(window))[0];
    const double ring_sum = cv::sum(back_projection(ring_box))[0] - inside_sum;
    const double inside = inside_sum / window.area();
    const double ring = ring_sum / std::max(1, ring_box.area() - window.area());
    if (inside < options.min_contrast * ring || inside < options.min_back_projection) {
      lost.status = TrackStatus::kNoContrast;
      lost.back_projection = inside;
      return lost;
    }
    running = true;
    TrackResult r = Step(images);
    return r;
  }
};

ObjectTracker::ObjectTracker(const StereoGeometry& camera, const ObjectTrackerOptions& options) {
  std::string why;
  POINTING_CHECK(options.IsValid(&why), "ObjectTrackerOptions: " + why);
  POINTING_CHECK(camera.focal_px > 0 && camera.baseline_m > 0,
                 "StereoGeometry: focal_px and baseline_m must be > 0");
  impl_ = std::make_unique<Impl>(camera, options);
}
ObjectTracker::~ObjectTracker() = default;
ObjectTracker::ObjectTracker(ObjectTracker&&) noexcept = default;
ObjectTracker& ObjectTracker::operator=(ObjectTracker&&) noexcept = default;

TrackResult ObjectTracker::Start(const TrackerImages& images, const Eigen::Vector3d& hit_camera) {
  Impl::CheckImages(images);
  return impl_->Start(images, hit_camera);
}

TrackResult ObjectTracker::Update(const TrackerImages& images) {
  Impl::CheckImages(images);
  if (!impl_->running) return TrackResult{};
  impl_->Prepare(images.left_bgr);
  return impl_->Step(images);
}

bool ObjectTracker::tracking() const { return impl_->running; }
void ObjectTracker::Stop() { impl_->running = false; }

}  // namespace pointing::sepo
