#include "capture/depth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/check.h"

namespace pointing::capture {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

cv::Rect ClipRoi(cv::Rect roi, cv::Size size) {
  const cv::Rect all(0, 0, size.width, size.height);
  return roi.area() == 0 ? all : (roi & all);
}

}  // namespace

bool DisparityOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (num_disparities <= 0 || num_disparities % 16 != 0) {
    return fail("num_disparities must be a positive multiple of 16");
  }
  if (block_size < 1 || block_size % 2 == 0) return fail("block_size must be odd");
  if (algorithm == DisparityAlgorithm::kBlockMatching && (block_size < 5 || block_size > 255)) {
    return fail("StereoBM block_size must be in 5..255");
  }
  if (uniqueness_ratio < 0) return fail("uniqueness_ratio must be >= 0");
  if (speckle_window_size < 0 || speckle_range < 0) return fail("speckle parameters must be >= 0");
  if (pre_filter_cap < 1 || pre_filter_cap > 63) return fail("pre_filter_cap must be in 1..63");
  if (p1_scale < 0 || p2_scale <= p1_scale) return fail("SGBM needs 0 <= p1_scale < p2_scale");
  return true;
}

struct DisparityEstimator::Impl {
  cv::Ptr<cv::StereoMatcher> matcher;
  cv::Mat grey_left, grey_right, raw;  // reused buffers
};

DisparityEstimator::DisparityEstimator(const DisparityOptions& options)
    : options_(options), impl_(std::make_unique<Impl>()) {
  std::string why;
  POINTING_CHECK(options.IsValid(&why), "DisparityOptions: " + why);
  const auto& o = options_;
  if (o.algorithm == DisparityAlgorithm::kBlockMatching) {
    auto bm = cv::StereoBM::create(o.num_disparities, o.block_size);
    bm->setMinDisparity(o.min_disparity);
    bm->setUniquenessRatio(o.uniqueness_ratio);
    bm->setSpeckleWindowSize(o.speckle_window_size);
    bm->setSpeckleRange(o.speckle_range);
    bm->setDisp12MaxDiff(o.disp12_max_diff);
    bm->setPreFilterCap(o.pre_filter_cap);
    bm->setTextureThreshold(o.texture_threshold);
    impl_->matcher = bm;
  } else {
    const int area = o.block_size * o.block_size;  // grey input: one channel
    int mode = cv::StereoSGBM::MODE_SGBM_3WAY;
    if (o.sgbm_mode == SgbmMode::kFivePath) mode = cv::StereoSGBM::MODE_SGBM;
    if (o.sgbm_mode == SgbmMode::kEightPath) mode = cv::StereoSGBM::MODE_HH;
    impl_->matcher =
        cv::StereoSGBM::create(o.min_disparity, o.num_disparities, o.block_size, o.p1_scale * area,
                               o.p2_scale * area, o.disp12_max_diff, o.pre_filter_cap,
                               o.uniqueness_ratio, o.speckle_window_size, o.speckle_range, mode);
  }
}

DisparityEstimator::~DisparityEstimator() = default;
DisparityEstimator::DisparityEstimator(DisparityEstimator&&) noexcept = default;
DisparityEstimator& DisparityEstimator::operator=(DisparityEstimator&&) noexcept = default;

DisparitySummary DisparityEstimator::Compute(const cv::Mat& left, const cv::Mat& right,
                                             cv::Mat* disparity_px, cv::Rect roi) {
  const auto start = std::chrono::steady_clock::now();
  POINTING_CHECK(disparity_px != nullptr, "null disparity output");
  POINTING_CHECK(!left.empty() && !right.empty(), "empty image");
  POINTING_CHECK(left.size() == right.size() && left.type() == right.type(),
                 "left and right images differ in size or type");
  POINTING_CHECK(left.type() == CV_8UC1 || left.type() == CV_8UC3, "expected CV_8UC1 or CV_8UC3");
  const cv::Size size = left.size();
  DisparitySummary summary;
  summary.roi = ClipRoi(roi, size);
  summary.roi_pixels = summary.roi.area();
  disparity_px->create(size, CV_32FC1);
  if (summary.roi.area() < size.area()) disparity_px->setTo(kNaN);
  if (summary.roi_pixels == 0) return summary;

  // Context the matcher needs around the roi: the search range plus half a window on the left;
  // the same on the right for the left-right consistency check; half a window plus the
  // prefilter's half size (4 px for OpenCV's default 9) above and below. With it, StereoBM gives
  // inside the roi what it gives on the whole image (speckle filtering off); StereoSGBM
  // aggregates along whole image paths, so it differs slightly near the roi's border.
  const int half = options_.block_size / 2;
  const int reach = std::max(0, options_.min_disparity) + options_.num_disparities + half;
  const int vertical = half + 4;
  const cv::Rect work = cv::Rect(summary.roi.x - reach, summary.roi.y - vertical,
                                 summary.roi.width + 2 * reach, summary.roi.height + 2 * vertical) &
                        cv::Rect(0, 0, size.width, size.height);
  auto grey = [](const cv::Mat& in, cv::Mat* out) {
    if (in.channels() == 3) {
      cv::cvtColor(in, *out, cv::COLOR_BGR2GRAY);
    } else {
      in.copyTo(*out);
    }
  };
  grey(left(work), &impl_->grey_left);
  grey(right(work), &impl_->grey_right);
  impl_->matcher->compute(impl_->grey_left, impl_->grey_right, impl_->raw);  // CV_16S, px * 16

  const int min_raw = options_.min_disparity * 16;
  const int dx = summary.roi.x - work.x, dy = summary.roi.y - work.y;
  int valid = 0;
  for (int y = 0; y < summary.roi.height; ++y) {
    const auto* in = impl_->raw.ptr<std::int16_t>(y + dy) + dx;
    auto* out = disparity_px->ptr<float>(y + summary.roi.y) + summary.roi.x;
    for (int x = 0; x < summary.roi.width; ++x) {
      if (in[x] >= min_raw) {
        out[x] = static_cast<float>(in[x]) * (1.0f / 16.0f);
        ++valid;
      } else {
        out[x] = kNaN;
      }
    }
  }
  summary.valid_pixels = valid;
  summary.density = static_cast<double>(valid) / summary.roi_pixels;
  summary.time_ms =
      1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

RectifiedPixel ProjectRectified(const Rectification& r, const Eigen::Vector3d& p) {
  POINTING_CHECK(p.z() > 0, "ProjectRectified: point must lie in front of the camera (z > 0)");
  const auto project = [&p](const cv::Matx34d& P, double* u, double* v) {
    const double x = P(0, 0) * p.x() + P(0, 1) * p.y() + P(0, 2) * p.z() + P(0, 3);
    const double y = P(1, 0) * p.x() + P(1, 1) * p.y() + P(1, 2) * p.z() + P(1, 3);
    const double w = P(2, 0) * p.x() + P(2, 1) * p.y() + P(2, 2) * p.z() + P(2, 3);
    *u = x / w;
    *v = y / w;
  };
  RectifiedPixel px;
  double u2 = 0, v2 = 0;
  project(r.P1, &px.u_px, &px.v_px);
  project(r.P2, &u2, &v2);
  px.disparity_px = px.u_px - u2;
  return px;
}

std::optional<Eigen::Vector3d> Triangulate(const Rectification& r, double u, double v, double d) {
  // Rectified pair: u1 - u2 = -P2[0][3] / z + (cx1 - cx2)  (P1 = K[I|0], P2 = K[I|t], t =
  // (tx,0,0)).
  const double fx = r.P1(0, 0), fy = r.P1(1, 1), cx = r.P1(0, 2), cy = r.P1(1, 2);
  const double shifted = d - (cx - r.P2(0, 2));
  if (!std::isfinite(d) || !(shifted > 0)) return std::nullopt;
  const double z = -r.P2(0, 3) / shifted;
  if (!(z > 0)) return std::nullopt;
  return Eigen::Vector3d((u - cx) * z / fx, (v - cy) * z / fy, z);
}

void DisparityToDepth(const Rectification& r, const cv::Mat& disparity_px, cv::Mat* depth_m) {
  POINTING_CHECK(disparity_px.type() == CV_32FC1, "disparity must be CV_32FC1");
  depth_m->create(disparity_px.size(), CV_32FC1);
  const double fb = -r.P2(0, 3), offset = r.P1(0, 2) - r.P2(0, 2);
  for (int y = 0; y < disparity_px.rows; ++y) {
    const float* in = disparity_px.ptr<float>(y);
    float* out = depth_m->ptr<float>(y);
    for (int x = 0; x < disparity_px.cols; ++x) {
      const double shifted = in[x] - offset;
      out[x] = shifted > 0 ? static_cast<float>(fb / shifted) : kNaN;  // NaN > 0 is false
    }
  }
}

void DepthMmToMetres(const cv::Mat& depth_mm, cv::Mat* depth_m) {
  POINTING_CHECK(depth_mm.type() == CV_16UC1, "depth must be CV_16UC1 millimetres");
  depth_m->create(depth_mm.size(), CV_32FC1);
  for (int y = 0; y < depth_mm.rows; ++y) {
    const auto* in = depth_mm.ptr<std::uint16_t>(y);
    float* out = depth_m->ptr<float>(y);
    for (int x = 0; x < depth_mm.cols; ++x) out[x] = in[x] ? 1e-3f * in[x] : kNaN;
  }
}

std::optional<Eigen::Vector3d> BackprojectDepth(const cv::Matx33d& K, double u, double v,
                                                double z) {
  if (!std::isfinite(z) || z <= 0) return std::nullopt;
  return Eigen::Vector3d((u - K(0, 2)) * z / K(0, 0), (v - K(1, 2)) * z / K(1, 1), z);
}

double FiniteDensity(const cv::Mat& image, cv::Rect roi) {
  POINTING_CHECK(image.type() == CV_32FC1, "FiniteDensity expects CV_32FC1");
  const cv::Rect r = ClipRoi(roi, image.size());
  if (r.area() == 0) return 0.0;
  int finite = 0;
  for (int y = r.y; y < r.y + r.height; ++y) {
    const float* row = image.ptr<float>(y);
    for (int x = r.x; x < r.x + r.width; ++x) finite += std::isfinite(row[x]) ? 1 : 0;
  }
  return static_cast<double>(finite) / r.area();
}

}  // namespace pointing::capture
