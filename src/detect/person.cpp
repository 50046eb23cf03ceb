#include "detect/person.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "common/check.h"

namespace pointing::detect {

std::string PersonSegmentationSummary::BriefReport() const {
  std::ostringstream out;
  out << "components=" << components << " rejected size/shape/position=" << rejected_size << "/"
      << rejected_shape << "/" << rejected_position << " accepted_cut=" << accepted_cut
      << " valid_pixels=" << valid_pixels;
  return out.str();
}

PersonSegmenter::PersonSegmenter(const PersonSegmenterOptions& options) : options_(options) {
  people_.reserve(8);
}

std::span<const PersonRegion> PersonSegmenter::Segment(const cv::Mat& depth_m,
                                                       const StereoCamera& camera,
                                                       const StereoCamera& full_camera,
                                                       PersonSegmentationSummary* summary) {
  POINTING_CHECK(depth_m.type() == CV_32FC1, "SegmentPersons: depth must be CV_32FC1 metres");
  POINTING_CHECK(camera.IsValid() && full_camera.IsValid(), "SegmentPersons: invalid camera");
  const PersonSegmenterOptions& options = options_;
  PersonSegmentationSummary local;
  PersonSegmentationSummary& s = summary ? *summary : local;
  s = {};
  count_ = 0;
  const int rows = depth_m.rows;
  const int cols = depth_m.cols;
  // Every pixel is pushed at most once.
  stack_.reserve(static_cast<std::size_t>(rows) * cols);
  depths_.reserve(static_cast<std::size_t>(rows) * cols);
  // Valid depth in range and above the floor.
  z_.create(rows, cols, CV_32FC1);
  z_.setTo(0);
  cv::Mat& z = z_;
  const Eigen::Vector3d n = options.floor_normal.normalized();
  first_known_.assign(rows, -1);
  for (int r = 0; r < rows; ++r) {
    const float* in = depth_m.ptr<float>(r);
    float* out = z.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      const float d = in[c];
      if (d > 0.f && first_known_[r] < 0) first_known_[r] = c;
      if (!(d >= options.min_depth_m && d <= options.max_depth_m)) continue;
      if (options.remove_floor) {
        const Eigen::Vector3d p = camera.Backproject(c, r, d);
        if (n.dot(p - options.floor_point) < options.floor_margin_m) continue;
      }
      out[c] = d;
      ++s.valid_pixels;
    }
  }
  // Connected components by flood fill with a depth-agreement test (4-neighbourhood).
  labels_.create(rows, cols, CV_32SC1);
  labels_.setTo(0);
  cv::Mat& labels = labels_;
  std::vector<int>& stack = stack_;
  std::vector<float>& depths = depths_;
  int next_label = 0;
  for (int r0 = 0; r0 < rows; ++r0) {
    for (int c0 = 0; c0 < cols; ++c0) {
      if (z.at<float>(r0, c0) <= 0.f || labels.at<int>(r0, c0) != 0) continue;
      const int label = ++next_label;
      stack.assign(1, r0 * cols + c0);
      labels.at<int>(r0, c0) = label;
      depths.clear();
      int rmin = r0, rmax = r0, cmin = c0, cmax = c0;
      while (!stack.empty()) {
        const int idx = stack.back();
        stack.pop_back();
        const int r = idx / cols, c = idx % cols;
        const float d = z.at<float>(r, c);
        depths.push_back(d);
        rmin = std::min(rmin, r), rmax = std::max(rmax, r);
        cmin = std::min(cmin, c), cmax = std::max(cmax, c);
        const float tol = static_cast<float>(options.join_base_m + options.join_per_m2 * d * d);
        const int nr[4] = {r - 1, r + 1, r, r};
        const int nc[4] = {c, c, c - 1, c + 1};
        for (int k = 0; k < 4; ++k) {
          if (nr[k] < 0 || nr[k] >= rows || nc[k] < 0 || nc[k] >= cols) continue;
          const float dn = z.at<float>(nr[k], nc[k]);
          if (dn <= 0.f || labels.at<int>(nr[k], nc[k]) != 0 || std::abs(dn - d) > tol) continue;
          labels.at<int>(nr[k], nc[k]) = label;
          stack.push_back(nr[k] * cols + nc[k]);
        }
      }
      if (static_cast<int>(depths.size()) < options.min_pixels) continue;
      ++s.components;
      std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
      const double median = depths[depths.size() / 2];
      const int box_w = cmax - cmin + 1, box_h = rmax - rmin + 1;
      const double width_m = box_w * median / camera.focal_px;
      const double height_m = box_h * median / camera.focal_px;
      const bool side_cut = options.keep_cut_by_band && CutAtLeft(label, cmin, rmin, box_w, box_h);
      if (width_m < options.min_width_m && side_cut && rmin > 0 &&
          height_m >= options.min_height_m && height_m <= options.max_height_m &&
          TopHeightM(label, cmin, rmin, box_w, median, camera) >= options.min_cut_top_height_m) {
        ++s.accepted_cut;
      } else if (width_m < options.min_width_m || width_m > options.max_width_m ||
                 height_m < options.min_height_m || height_m > options.max_height_m) {
        ++s.rejected_size;
        continue;
      }
      const double fill = static_cast<double>(depths.size()) / (box_w * box_h);
      if (height_m < options.min_height_over_width * width_m || fill < options.min_fill) {
        ++s.rejected_shape;
        continue;
      }
      if (rmin > options.max_top_fraction * rows) {
        ++s.rejected_position;
        continue;
      }
      if (count_ == people_.size()) people_.emplace_back();
      PersonRegion& person = people_[count_];
      const double sx = static_cast<double>(full_camera.width) / cols;
      const double sy = static_cast<double>(full_camera.height) / rows;
      person.box = cv::Rect(cv::Point(static_cast<int>(std::floor(cmin * sx)),
                                      static_cast<int>(std::floor(rmin * sy))),
                            cv::Point(static_cast<int>(std::ceil((cmax + 1) * sx)),
                                      static_cast<int>(std::ceil((rmax + 1) * sy)))) &
                   cv::Rect(0, 0, full_camera.width, full_camera.height);
      cv::compare(labels(cv::Rect(cmin, rmin, box_w, box_h)), label, coarse_mask_, cv::CMP_EQ);
      cv::resize(coarse_mask_, person.mask, person.box.size(), 0, 0, cv::INTER_NEAREST);
      person.depth_m = median;
      person.width_m = width_m;
      person.height_m = height_m;
      person.pixels = static_cast<int>(depths.size());
      person.touches_border =
          side_cut || rmin == 0 || cmin == 0 || rmax == rows - 1 || cmax == cols - 1;
      ++count_;
    }
  }
  std::sort(people_.begin(), people_.begin() + static_cast<std::ptrdiff_t>(count_),
            [](const PersonRegion& a, const PersonRegion& b) { return a.depth_m < b.depth_m; });
  return {people_.data(), count_};
}

namespace {
constexpr int kMinBand = 2;  ///< unknown-depth band along the left border, depth-image pixels
}  // namespace

bool PersonSegmenter::CutAtLeft(int label, int c0, int r0, int box_w, int box_h) const {
  // Cut when, in at least half of its rows, the component's leftmost pixel is the row's first
  // pixel with known depth and a band of unknown depth lies between it and the border: the
  // body goes on where stereo cannot match. (Not at the image border itself, where a person
  // walking out leaves an arm without the head; not at the right border, whose unknown band is
  // only the block matcher's half window.)
  int rows_with_pixels = 0, cut = 0;
  for (int r = r0; r < r0 + box_h; ++r) {
    const int* row = labels_.ptr<int>(r);
    int a = c0;
    while (a < c0 + box_w && row[a] != label) ++a;
    if (a == c0 + box_w) continue;
    ++rows_with_pixels;
    cut += a <= first_known_[r] + 1 && first_known_[r] >= kMinBand;
  }
  return 2 * cut >= rows_with_pixels;
}

double PersonSegmenter::TopHeightM(int label, int c0, int r0, int box_w, double depth_m,
                                   const StereoCamera& camera) const {
  const int* row = labels_.ptr<int>(r0);
  int c = c0;
  while (c < c0 + box_w - 1 && row[c] != label) ++c;
  const Eigen::Vector3d top = camera.Backproject(c, r0, depth_m);
  return options_.floor_normal.normalized().dot(top - options_.floor_point);
}

std::vector<PersonRegion> SegmentPersons(const cv::Mat& depth_m, const StereoCamera& camera,
                                         const StereoCamera& full_camera,
                                         const PersonSegmenterOptions& options,
                                         PersonSegmentationSummary* summary) {
  PersonSegmenter segmenter(options);
  const std::span<const PersonRegion> people =
      segmenter.Segment(depth_m, camera, full_camera, summary);
  return {people.begin(), people.end()};
}

}  // namespace pointing::detect
