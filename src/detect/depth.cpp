#include "detect/depth.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "common/check.h"

namespace pointing::detect {
namespace {

constexpr float kUnknown = std::numeric_limits<float>::quiet_NaN();

int RoundUp16(int n) { return std::max(16, (n + 15) / 16 * 16); }

/// Points `view` at the top-left `size` of `buffer` (grown to the image size once), so that
/// create()/cvtColor()/compute() on it find the right size and do not allocate per frame.
void View(cv::Mat* buffer, cv::Size full, int type, cv::Size size, cv::Mat* view) {
  if (buffer->type() != type || buffer->cols < full.width || buffer->rows < full.height) {
    buffer->create(full, type);
  }
  *view = (*buffer)(cv::Rect(0, 0, size.width, size.height));
}

}  // namespace

DepthProvider::DepthProvider(const StereoCamera& camera, const DepthOptions& options)
    : camera_(camera), options_(options) {
  POINTING_CHECK(camera.IsValid(), "DepthProvider needs a camera with focal length and size");
  POINTING_CHECK(options.block_size >= 5 && options.block_size <= 21 && options.block_size % 2 == 1,
                 "DepthOptions::block_size must be odd in 5..21");
  POINTING_CHECK(options.coarse_block_size >= 5 && options.coarse_block_size % 2 == 1,
                 "DepthOptions::coarse_block_size must be odd and >= 5");
  POINTING_CHECK(options.min_depth_m > 0.0 && options.max_depth_m > options.min_depth_m,
                 "DepthOptions: need 0 < min_depth_m < max_depth_m");
  POINTING_CHECK(options.coarse_factor >= 1, "DepthOptions::coarse_factor must be >= 1");
  bm_ = cv::StereoBM::create(16, options.block_size);
  bm_->setTextureThreshold(options.texture_threshold);
  bm_->setUniquenessRatio(options.uniqueness_ratio);
  bm_->setPreFilterCap(options.prefilter_cap);
  bm_->setSpeckleWindowSize(0);
}

void DepthProvider::SetStereo(const cv::Mat& left, const cv::Mat& right) {
  POINTING_CHECK(left.cols == camera_.width && left.rows == camera_.height,
                 "DepthProvider::SetStereo: left image size differs from the camera's");
  POINTING_CHECK(right.size() == left.size(), "DepthProvider::SetStereo: right size != left size");
  POINTING_CHECK(camera_.baseline_m > 0.0, "DepthProvider::SetStereo: camera has no baseline");
  left_ = left;
  right_ = right;
  depth_mm_.release();
}

void DepthProvider::SetDepthImage(const cv::Mat& depth_mm) {
  POINTING_CHECK(depth_mm.type() == CV_16UC1, "DepthProvider::SetDepthImage: need CV_16UC1 mm");
  POINTING_CHECK(depth_mm.cols == camera_.width && depth_mm.rows == camera_.height,
                 "DepthProvider::SetDepthImage: depth size differs from the camera's");
  depth_mm_ = depth_mm;
  left_.release();
  right_.release();
}

void DepthProvider::ToGray(const cv::Mat& image, const cv::Rect& rect, cv::Mat* gray) const {
  if (image.channels() == 1) {
    image(rect).copyTo(*gray);
  } else {
    cv::cvtColor(image(rect), *gray, cv::COLOR_BGR2GRAY);
  }
}

cv::Rect DepthProvider::Roi(const cv::Rect& roi, double z_near_m, double z_far_m,
                            cv::Mat* depth_m) {
  const cv::Rect image_rect(0, 0, camera_.width, camera_.height);
  const cv::Rect clipped = roi & image_rect;
  if (clipped.empty()) {
    depth_m->release();
    return clipped;
  }
  const cv::Size full(camera_.width, camera_.height);
  View(&out_buffer_, full, CV_32FC1, clipped.size(), &out_);
  if (!depth_mm_.empty()) {
    for (int r = 0; r < clipped.height; ++r) {
      const auto* in = depth_mm_.ptr<std::uint16_t>(clipped.y + r) + clipped.x;
      auto* out = out_.ptr<float>(r);
      for (int c = 0; c < clipped.width; ++c) out[c] = in[c] == 0 ? kUnknown : 0.001f * in[c];
    }
    *depth_m = out_;
    return clipped;
  }
  POINTING_CHECK(!left_.empty(), "DepthProvider::Roi called before SetStereo/SetDepthImage");
  z_near_m = std::max(z_near_m, options_.min_depth_m);
  z_far_m = std::min(std::max(z_far_m, z_near_m + 0.05), options_.max_depth_m);
  const int d_lo = std::max(0, static_cast<int>(std::floor(camera_.DisparityPx(z_far_m))) - 1);
  const int d_hi = static_cast<int>(std::ceil(camera_.DisparityPx(z_near_m))) + 1;
  const int num = RoundUp16(d_hi - d_lo + 1);
  const int half = options_.block_size / 2;
  // StereoBM leaves the first (min + num - 1 + half) columns of its input unmatched, so the crop
  // extends that far to the left of the rectangle (with match_left_border padded by
  // replication where that is left of the image); rows get the half window.
  const int want_x0 = clipped.x - (d_lo + num - 1) - half - 1;
  const int pad = options_.match_left_border ? std::max(0, -want_x0) : 0;
  const int x0 = std::max(0, want_x0);
  const int x1 = std::min(camera_.width, clipped.br().x + half + 1);
  const int y0 = std::max(0, clipped.y - half - 1);
  const int y1 = std::min(camera_.height, clipped.br().y + half + 1);
  const cv::Rect crop(x0, y0, x1 - x0, y1 - y0);
  out_.setTo(kUnknown);
  if (crop.width + pad <= num + options_.block_size || crop.height <= options_.block_size) {
    *depth_m = out_;
    return clipped;
  }
  // Twice the image width holds any padded crop (pad < the image width).
  const cv::Size padded_full(2 * camera_.width, camera_.height);
  const cv::Size padded(crop.width + pad, crop.height);
  View(&left_gray_buffer_, padded_full, CV_8UC1, padded, &left_gray_);
  View(&right_gray_buffer_, padded_full, CV_8UC1, padded, &right_gray_);
  View(&disparity_buffer_, padded_full, CV_16SC1, padded, &disparity_);
  for (auto [image, gray] : {std::pair{&left_, &left_gray_}, std::pair{&right_, &right_gray_}}) {
    cv::Mat inner = (*gray)(cv::Rect(pad, 0, crop.width, crop.height));
    ToGray(*image, crop, &inner);
    for (int r = 0; r < crop.height && pad > 0; ++r) {
      auto* row = gray->ptr<std::uint8_t>(r);
      std::fill(row, row + pad, row[pad]);
    }
  }
  bm_->setBlockSize(options_.block_size);
  bm_->setMinDisparity(d_lo);
  bm_->setNumDisparities(num);
  bm_->compute(left_gray_, right_gray_, disparity_);
  const double fb = camera_.focal_px * camera_.baseline_m;
  const int min_valid = d_lo * 16;
  for (int r = 0; r < clipped.height; ++r) {
    const auto* d = disparity_.ptr<std::int16_t>(clipped.y - y0 + r) + (clipped.x - x0 + pad);
    auto* out = out_.ptr<float>(r);
    for (int c = 0; c < clipped.width; ++c) {
      // A match whose right window reaches into the padding is not one.
      if (d[c] > min_valid && (pad == 0 || d[c] <= 16 * (clipped.x + c - half))) {
        out[c] = static_cast<float>(fb * 16.0 / d[c]);
      }
    }
  }
  *depth_m = out_;
  return clipped;
}

void DepthProvider::Coarse(cv::Mat* depth_m, StereoCamera* coarse_camera) {
  const int f = options_.coarse_factor;
  const StereoCamera coarse = camera_.Scaled(1.0 / f);
  *coarse_camera = coarse;
  const cv::Size size(coarse.width, coarse.height);
  coarse_out_.create(size, CV_32FC1);
  if (!depth_mm_.empty()) {
    for (int r = 0; r < size.height; ++r) {
      const auto* in = depth_mm_.ptr<std::uint16_t>(std::min(camera_.height - 1, r * f + f / 2));
      auto* out = coarse_out_.ptr<float>(r);
      for (int c = 0; c < size.width; ++c) {
        const std::uint16_t mm = in[std::min(camera_.width - 1, c * f + f / 2)];
        out[c] = mm == 0 ? kUnknown : 0.001f * mm;
      }
    }
    *depth_m = coarse_out_;
    return;
  }
  POINTING_CHECK(!left_.empty(), "DepthProvider::Coarse called before SetStereo/SetDepthImage");
  const cv::Rect all(0, 0, camera_.width, camera_.height);
  left_gray_.release();
  right_gray_.release();
  disparity_.release();
  ToGray(left_, all, &left_gray_);
  ToGray(right_, all, &right_gray_);
  if (f > 1) {
    cv::resize(left_gray_, coarse_left_, size, 0, 0, cv::INTER_AREA);
    cv::resize(right_gray_, coarse_right_, size, 0, 0, cv::INTER_AREA);
  } else {
    left_gray_.copyTo(coarse_left_);
    right_gray_.copyTo(coarse_right_);
  }
  const int d_lo =
      std::max(0, static_cast<int>(std::floor(coarse.DisparityPx(options_.max_depth_m))));
  const int d_hi = static_cast<int>(std::ceil(coarse.DisparityPx(options_.min_depth_m)));
  const int num = RoundUp16(d_hi - d_lo + 1);
  // StereoBM leaves its input's first (min + num - 1 + half) columns unmatched: with
  // match_left_border the pair is padded on the left by that much.
  const int coarse_half = options_.coarse_block_size / 2;
  const int pad = options_.match_left_border ? d_lo + num + coarse_half : 0;
  if (pad > 0) {
    cv::copyMakeBorder(coarse_left_, coarse_left_padded_, 0, 0, pad, 0, cv::BORDER_REPLICATE);
    cv::copyMakeBorder(coarse_right_, coarse_right_padded_, 0, 0, pad, 0, cv::BORDER_REPLICATE);
  }
  bm_->setBlockSize(options_.coarse_block_size);
  bm_->setMinDisparity(d_lo);
  bm_->setNumDisparities(num);
  bm_->compute(pad > 0 ? coarse_left_padded_ : coarse_left_,
               pad > 0 ? coarse_right_padded_ : coarse_right_, disparity_);
  const double fb = coarse.focal_px * coarse.baseline_m;
  const int min_valid = d_lo * 16;
  for (int r = 0; r < size.height; ++r) {
    const auto* d = disparity_.ptr<std::int16_t>(r) + pad;
    auto* out = coarse_out_.ptr<float>(r);
    for (int c = 0; c < size.width; ++c) {
      out[c] = d[c] > min_valid && (pad == 0 || d[c] <= 16 * (c - coarse_half))
                   ? static_cast<float>(fb * 16.0 / d[c])
                   : kUnknown;
    }
  }
  *depth_m = coarse_out_;
}

}  // namespace pointing::detect
