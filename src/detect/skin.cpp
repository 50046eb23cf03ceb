#include "detect/skin.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/check.h"

namespace pointing::detect {

bool SkinModelOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* msg) {
    if (why) *why = msg;
    return false;
  };
  if (!(face_luma_share >= 0.0 && face_luma_share <= 1.0))
    return fail("face_luma_share must be in [0, 1]");
  if (!(dark_face_fraction >= 0.0 && dark_face_fraction <= 1.0))
    return fail("dark_face_fraction must be in [0, 1]");
  if (dark_face_min_luma < 0) return fail("dark_face_min_luma must be >= 0");
  return true;
}

double Bhattacharyya(const ChromaHistogram& a, const ChromaHistogram& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += std::sqrt(static_cast<double>(a[i]) * b[i]);
  return std::min(1.0, sum);
}

double GenericSkinShare(const cv::Mat& bgr, const cv::Rect& roi) {
  POINTING_CHECK(bgr.type() == CV_8UC3, "GenericSkinShare needs a CV_8UC3 BGR image");
  const cv::Rect r = roi & cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (r.empty()) return 0.0;
  // Converted in row pieces into a stack buffer (the conversion is per pixel): no allocation.
  constexpr int kPiece = 256;
  std::array<cv::Vec3b, kPiece> buffer;
  int n = 0;
  for (int row = r.y; row < r.br().y; ++row) {
    for (int x = r.x; x < r.br().x; x += kPiece) {
      const int w = std::min(kPiece, r.br().x - x);
      cv::Mat ycrcb(1, w, CV_8UC3, buffer.data());
      cv::cvtColor(bgr(cv::Rect(x, row, w, 1)), ycrcb, cv::COLOR_BGR2YCrCb);
      for (int c = 0; c < w; ++c) {
        const cv::Vec3b& p = buffer[c];
        n += p[1] >= 133 && p[1] <= 173 && p[2] >= 77 && p[2] <= 127;
      }
    }
  }
  return static_cast<double>(n) / r.area();
}

SkinModel::SkinModel(const Eigen::Vector2d& mean_crcb, const Eigen::Matrix2d& covariance,
                     const SkinModelOptions& options)
    : options_(options), min_luma_(options.min_luma) {
  SetGaussian(mean_crcb, covariance);
}

void SkinModel::SetGaussian(const Eigen::Vector2d& mean_crcb, const Eigen::Matrix2d& covariance) {
  POINTING_CHECK(options_.max_distance > 0.0, "SkinModelOptions::max_distance must be > 0");
  POINTING_CHECK(options_.covariance_inflation >= 1.0, "covariance_inflation must be >= 1");
  Eigen::Matrix2d floored = covariance;
  floored(0, 0) = std::max(floored(0, 0), options_.variance_floor);
  floored(1, 1) = std::max(floored(1, 1), options_.variance_floor);
  POINTING_CHECK(floored.determinant() > 0.0, "SkinModel: covariance must be positive definite");
  mean_ = mean_crcb;
  covariance_ = floored;
  information_ = (options_.covariance_inflation * covariance_).inverse();
  BuildTable();
}

void SkinModel::BuildTable() {
  lut_.assign(256 * 256, 0);
  const double max2 = options_.max_distance * options_.max_distance;
  threshold_ = static_cast<std::uint8_t>(std::max(1.0, std::floor(255.0 * std::exp(-0.5 * max2))));
  for (int cr = 0; cr < 256; ++cr) {
    for (int cb = 0; cb < 256; ++cb) {
      const Eigen::Vector2d d(cr - mean_.x(), cb - mean_.y());
      const double d2 = d.dot(information_ * d);
      if (d2 > max2) continue;
      lut_[(cr << 8) | cb] = static_cast<std::uint8_t>(
          std::max<double>(threshold_, std::lround(255.0 * std::exp(-0.5 * d2))));
    }
  }
}

double SkinModel::Distance2(int b, int g, int r) const {
  const int y = Luma(b, g, r);
  int cb = 0;
  const int cr = Chroma(b, r, y, &cb);
  const Eigen::Vector2d d = Eigen::Vector2d(cr, cb) - MeanAt(y);
  return d.dot(information_ * d);
}

std::optional<SkinModel> SkinModel::FromFace(const cv::Mat& bgr, const cv::Rect& face,
                                             const SkinModelOptions& options) {
  SkinModel model(options);
  if (!model.Refit(bgr, face)) return std::nullopt;
  return model;
}

SkinModel::SkinModel(const SkinModelOptions& options)
    : options_(options), min_luma_(options.min_luma) {}

bool SkinModel::Refit(const cv::Mat& bgr, const cv::Rect& face) {
  const SkinModelOptions& options = options_;
  POINTING_CHECK(bgr.type() == CV_8UC3, "SkinModel::FromFace needs a CV_8UC3 BGR image");
  POINTING_CHECK(options.inner_fraction > 0.0 && options.inner_fraction <= 1.0,
                 "SkinModelOptions::inner_fraction must be in (0, 1]");
  POINTING_CHECK(options.histogram_bins >= 4 && options.histogram_bins <= 256 &&
                     256 % options.histogram_bins == 0,
                 "SkinModelOptions::histogram_bins must divide 256");
  const int iw = static_cast<int>(face.width * options.inner_fraction);
  const int ih = static_cast<int>(face.height * options.inner_fraction);
  const cv::Rect inner =
      cv::Rect(face.x + (face.width - iw) / 2, face.y + (face.height - ih) / 2, iw, ih) &
      cv::Rect(0, 0, bgr.cols, bgr.rows);
  if (inner.area() < options.min_pixels) return false;
  std::string why;
  POINTING_CHECK(options.IsValid(&why), "SkinModelOptions: " + why);
  // The dark floor: min_luma, or a share of a dark face's median luma.
  int min_luma = options.min_luma;
  if (options.face_luma_share > 0.0) {
    std::array<int, 256> lumas{};
    for (int r = inner.y; r < inner.br().y; ++r) {
      const auto* p = bgr.ptr<cv::Vec3b>(r);
      for (int c = inner.x; c < inner.br().x; ++c) ++lumas[Luma(p[c][0], p[c][1], p[c][2])];
    }
    int below = 0;
    for (int y = 0; y < std::clamp(options.min_luma, 0, 256); ++y) below += lumas[y];
    if (below > options.dark_face_fraction * inner.area()) {
      int median = 0;
      for (int seen = 0; median < 255 && (seen += lumas[median]) * 2 < inner.area();) ++median;
      const int share = static_cast<int>(std::lround(options.face_luma_share * median));
      min_luma = std::min(min_luma, std::max(share, options.dark_face_min_luma));
    }
  }
  // The chroma of the usable pixels, visited in the same order on every pass (no pixel list).
  const auto for_each_chroma = [&](const auto& f) {
    for (int r = inner.y; r < inner.br().y; ++r) {
      const auto* p = bgr.ptr<cv::Vec3b>(r);
      for (int c = inner.x; c < inner.br().x; ++c) {
        const int b = p[c][0], g = p[c][1], red = p[c][2];
        const int y = Luma(b, g, red);
        if (y < min_luma || y > options.max_luma) continue;
        int cb = 0;
        const int cr = Chroma(b, red, y, &cb);
        f(cr, cb, y);
      }
    }
  };
  const int bins = options.histogram_bins;
  const int shift = static_cast<int>(std::lround(std::log2(256 / bins)));
  std::vector<float>& histogram = scratch_histogram_;
  histogram.assign(bins * bins, 0.f);
  int usable = 0;
  for_each_chroma([&](int cr, int cb, int) {
    histogram[(cr >> shift) * bins + (cb >> shift)] += 1.f;
    ++usable;
  });
  if (usable < options.min_pixels) return false;
  // Jones-Rehg style histogram: keep the pixels of the dominant bins; then trimmed re-fits keep
  // the pixels within trim_distance of the previous fit.
  const float peak = *std::max_element(histogram.begin(), histogram.end());
  int kept = 0;
  for_each_chroma([&](int cr, int cb, int) {
    kept += histogram[(cr >> shift) * bins + (cb >> shift)] >= options.mode_fraction * peak;
  });
  if (kept < options.min_pixels) return false;
  // Trimmed fits of the mean chroma as a line in luma (luma_slope_min_spread) and of the
  // covariance of the pixels about it.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  Eigen::Vector2d slope = Eigen::Vector2d::Zero();
  double centre = 0.0;
  Eigen::Matrix2d cov = Eigen::Matrix2d::Identity();
  Eigen::Vector2d trim_mean = Eigen::Vector2d::Zero(), trim_slope = Eigen::Vector2d::Zero();
  double trim_centre = 0.0;
  Eigen::Matrix2d trim_info = Eigen::Matrix2d::Identity();
  const double t2 = options.trim_distance * options.trim_distance;
  const double min_spread2 = options.luma_slope_min_spread * options.luma_slope_min_spread;
  double var_y = 0.0;
  for (int iteration = 0; iteration <= options.trim_iterations; ++iteration) {
    const auto keep = [&](int cr, int cb, int y) {
      if (iteration == 0) {
        return histogram[(cr >> shift) * bins + (cb >> shift)] >= options.mode_fraction * peak;
      }
      const Eigen::Vector2d d =
          Eigen::Vector2d(cr, cb) - trim_mean - trim_slope * (y - trim_centre);
      return d.dot(trim_info * d) <= t2;
    };
    Eigen::Vector2d sum_c = Eigen::Vector2d::Zero(), sum_cy = Eigen::Vector2d::Zero();
    double sum_y = 0.0, sum_yy = 0.0;
    int n = 0;
    for_each_chroma([&](int cr, int cb, int y) {
      if (!keep(cr, cb, y)) return;
      const Eigen::Vector2d c(cr, cb);
      sum_c += c, sum_cy += c * y, sum_y += y, sum_yy += static_cast<double>(y) * y, ++n;
    });
    if (n < options.min_pixels) return false;
    centre = sum_y / n;
    mean = sum_c / n;
    var_y = sum_yy / n - centre * centre;
    slope = options.luma_slope_min_spread > 0.0 && var_y >= min_spread2
                ? Eigen::Vector2d((sum_cy / n - mean * centre) / var_y)
                : Eigen::Vector2d::Zero();
    cov.setZero();
    for_each_chroma([&](int cr, int cb, int y) {
      if (!keep(cr, cb, y)) return;
      const Eigen::Vector2d d = Eigen::Vector2d(cr, cb) - mean - slope * (y - centre);
      cov += d * d.transpose();
    });
    cov /= n;
    cov(0, 0) = std::max(cov(0, 0), options.variance_floor);
    cov(1, 1) = std::max(cov(1, 1), options.variance_floor);
    if (iteration == options.trim_iterations) break;
    trim_mean = mean;
    trim_slope = slope;
    trim_centre = centre;
    trim_info = cov.inverse();
  }
  luma_slope_ = slope;
  luma_centre_ = centre;
  luma_reach_ = options.luma_line_sigmas > 0.0
                    ? options.luma_line_sigmas * std::sqrt(std::max(0.0, var_y))
                    : std::numeric_limits<double>::infinity();
  for (int y = 0; y < 256; ++y) {
    const double dy = LumaOffset(y);
    chroma_shift_[static_cast<std::size_t>(y)] = {static_cast<int>(std::lround(slope.x() * dy)),
                                                  static_cast<int>(std::lround(slope.y() * dy))};
  }
  min_luma_ = min_luma;
  SetGaussian(mean, cov);
  const float total = static_cast<float>(usable);
  for (auto& h : histogram) h /= total;
  face_histogram_.swap(scratch_histogram_);
  return true;
}

cv::Rect SkinModel::Classify(const cv::Mat& bgr, const cv::Rect& roi, cv::Mat* scores) const {
  POINTING_CHECK(bgr.type() == CV_8UC3, "SkinModel::Classify needs a CV_8UC3 BGR image");
  const cv::Rect r = roi & cv::Rect(0, 0, bgr.cols, bgr.rows);
  // A caller-provided view of the right size is filled in place (no allocation).
  if (scores->rows != std::max(0, r.height) || scores->cols != std::max(0, r.width) ||
      scores->type() != CV_8UC1) {
    scores->create(std::max(0, r.height), std::max(0, r.width), CV_8UC1);
  }
  for (int row = 0; row < r.height; ++row) {
    const auto* p = bgr.ptr<cv::Vec3b>(r.y + row) + r.x;
    auto* out = scores->ptr<std::uint8_t>(row);
    for (int c = 0; c < r.width; ++c) out[c] = Score(p[c][0], p[c][1], p[c][2]);
  }
  return r;
}

ChromaHistogram SkinModel::Histogram(const cv::Mat& bgr, const cv::Rect& roi) const {
  // 7 x 7 bins of one standard deviation (of the inflated model) around the skin mean, plus one
  // bin for every other colour, so that both the skin tones and the share of non-skin show.
  ChromaHistogram h{};
  const cv::Rect r = roi & cv::Rect(0, 0, bgr.cols, bgr.rows);
  const double sd_cr = std::sqrt(options_.covariance_inflation * covariance_(0, 0));
  const double sd_cb = std::sqrt(options_.covariance_inflation * covariance_(1, 1));
  float n = 0.f;
  for (int row = r.y; row < r.br().y; ++row) {
    const auto* p = bgr.ptr<cv::Vec3b>(row);
    for (int c = r.x; c < r.br().x; ++c) {
      const int b = p[c][0], g = p[c][1], red = p[c][2];
      const int y = Luma(b, g, red);
      int bin = 49;
      if (y >= min_luma_ && y <= options_.max_luma) {
        int cb = 0;
        const int cr = Chroma(b, red, y, &cb);
        const Eigen::Vector2d mean = MeanAt(y);
        const int i = static_cast<int>(std::floor((cr - mean.x()) / sd_cr + 3.5));
        const int j = static_cast<int>(std::floor((cb - mean.y()) / sd_cb + 3.5));
        if (i >= 0 && i < 7 && j >= 0 && j < 7) bin = i * 7 + j;
      }
      h[bin] += 1.f;
      n += 1.f;
    }
  }
  if (n > 0.f) {
    for (auto& v : h) v /= n;
  }
  return h;
}

}  // namespace pointing::detect
