#include "detect/hands.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "common/check.h"

namespace pointing::detect {

namespace {

/// The bounding box of component i of cv::connectedComponentsWithStats' `stats`.
cv::Rect ComponentBox(const cv::Mat& stats, int i) {
  return cv::Rect(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                  stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
}

}  // namespace

HandDetector::HandDetector(const HandDetectorOptions& options) : options_(options) {
  POINTING_CHECK(options.opening_px >= 1, "HandDetectorOptions::opening_px must be >= 1");
  POINTING_CHECK(options.min_blob_area_m2 > 0.0,
                 "HandDetectorOptions::min_blob_area_m2 must be > 0");
  POINTING_CHECK(
      options.front_of_person_m <= 0.0 || options.max_front_blob_area_m2 > options.min_blob_area_m2,
      "HandDetectorOptions::max_front_blob_area_m2 must exceed min_blob_area_m2");
  POINTING_CHECK(options.hand_radius_m > 0.0, "HandDetectorOptions::hand_radius_m must be > 0");
  POINTING_CHECK(options.split_min_measured_share >= 0.0 && options.split_min_measured_share <= 1.0,
                 "HandDetectorOptions::split_min_measured_share must be in [0, 1]");
  POINTING_CHECK(options.split_max_reach_m > 0.0,
                 "HandDetectorOptions::split_max_reach_m must be > 0");
  POINTING_CHECK(options.split_max_depth_mad_m >= 0.0,
                 "HandDetectorOptions::split_max_depth_mad_m must be >= 0");
}

cv::Rect HandDetector::SearchRegion(const PersonRegion& person, const StereoCamera& camera) const {
  const int m = static_cast<int>(camera.Pixels(options_.margin_m, person.depth_m));
  return cv::Rect(person.box.x - m, person.box.y - m, person.box.width + 2 * m,
                  person.box.height + m) &
         cv::Rect(0, 0, camera.width, camera.height);
}

int HandDetector::OpeningPx(const StereoCamera& camera) const {
  return std::max(1, static_cast<int>(std::lround(options_.opening_px * camera.width / 640.0)));
}

void HandDetector::Open(int k, cv::Mat* mask) {
  if (k <= 1) return;
  if (open_kernel_.cols != k)
    open_kernel_ = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k));
  // Erosion then dilation by the reflected square. OpenCV's MORPH_OPEN anchors both at the
  // centre, which for an even k (2 at 320x240) does not reflect the kernel: its result is
  // shifted one pixel right and down and is not a subset of the mask.
  cv::erode(*mask, *mask, open_kernel_, cv::Point(0, 0));
  cv::dilate(*mask, *mask, open_kernel_, cv::Point(k - 1, k - 1));
}

double HandDetector::AreaPx(double area_m2, const StereoCamera& camera, double depth_m) {
  const double px_per_m = camera.focal_px / std::max(0.3, depth_m);
  return area_m2 * px_per_m * px_per_m;
}

double HandDetector::HeightAboveFloor(const StereoCamera& camera, double u, double v,
                                      double depth_m) const {
  return options_.floor_normal.normalized().dot(camera.Backproject(u, v, depth_m) -
                                                options_.floor_point);
}

template <typename Keep>
std::optional<float> HandDetector::MedianDepth(const cv::Rect& box, int area_px,
                                               double depth_hint_m, DepthProvider* depth,
                                               Keep keep) {
  cv::Mat z;
  // Searched well beyond the person so that a skin-coloured background shows its own depth
  // (and is rejected) instead of a forced match inside the person's range.
  const cv::Rect zr = depth->Roi(box, depth_hint_m - options_.max_depth_offset_m,
                                 depth_hint_m + options_.background_search_m, &z);
  values_.clear();
  for (int r = 0; r < zr.height; ++r) {
    const float* zp = z.ptr<float>(r);
    for (int c = 0; c < zr.width; ++c) {
      if (keep(zr.y + r - mask_rect_.y, zr.x + c - mask_rect_.x) && std::isfinite(zp[c]))
        values_.push_back(zp[c]);
    }
  }
  // Enough measured pixels (a tenth of the blob) -> its own depth.
  if (values_.size() < std::max<std::size_t>(5, static_cast<std::size_t>(area_px / 10)))
    return std::nullopt;
  std::nth_element(values_.begin(), values_.begin() + values_.size() / 2, values_.end());
  return values_[values_.size() / 2];
}

void HandDetector::AllowInFront(const StereoCamera& camera, double depth_hint_m,
                                DepthProvider* depth) {
  // Hand-sized skin components outside the person's component (allowed_), opened like the
  // blobs, above the floor band, each measured on its own box in the range the blobs are
  // measured in: small depth windows, and larger skin-coloured background is no hand anyway.
  cv::bitwise_not(allowed_, outside_);
  cv::bitwise_and(outside_, mask_, outside_);
  Open(OpeningPx(camera), &outside_);
  const int n = cv::connectedComponentsWithStats(outside_, outside_labels_, outside_stats_,
                                                 outside_centroids_, 8, CV_32S);
  const double min_area = AreaPx(options_.min_blob_area_m2, camera, depth_hint_m);
  const double max_area = AreaPx(options_.max_front_blob_area_m2, camera, depth_hint_m);
  const float front_z = static_cast<float>(depth_hint_m - options_.front_of_person_m);
  for (int i = 1; i < n; ++i) {
    const int area = outside_stats_.at<int>(i, cv::CC_STAT_AREA);
    if (area > max_area && options_.split_background_by_depth) {
      AllowFrontOf(i, camera, depth_hint_m, depth);
      continue;
    }
    if (area < min_area || area > max_area) continue;
    if (options_.remove_floor &&
        HeightAboveFloor(camera, outside_centroids_.at<double>(i, 0) + mask_rect_.x,
                         outside_centroids_.at<double>(i, 1) + mask_rect_.y,
                         depth_hint_m) < options_.floor_margin_m) {
      continue;
    }
    const cv::Rect box = ComponentBox(outside_stats_, i);
    const std::optional<float> z =
        MedianDepth(box + mask_rect_.tl(), area, depth_hint_m, depth,
                    [&](int r, int c) { return outside_labels_.at<int>(r, c) == i; });
    if (!z || *z >= front_z) continue;
    for (int r = box.y; r < box.br().y; ++r) {
      const int* lp = outside_labels_.ptr<int>(r);
      auto* ap = allowed_.ptr<std::uint8_t>(r);
      for (int c = box.x; c < box.br().x; ++c) {
        if (lp[c] == i) ap[c] = 255;
      }
    }
  }
}

void HandDetector::AllowFrontOf(int component, const StereoCamera& camera, double depth_hint_m,
                                DepthProvider* depth) {
  // A hand raised against a skin-coloured wall is one skin component with the wall: its pixels
  // measured front_of_person_m or more in front of the person, closed by the hand's radius (a
  // hand's inside has little texture, so little depth) within the component, are its
  // candidates. Closing fills the hand without taking in the wall around it.
  const cv::Rect box = ComponentBox(outside_stats_, component);
  cv::Mat z;
  const cv::Rect zr = depth->Roi(box + mask_rect_.tl(), depth_hint_m - options_.max_depth_offset_m,
                                 depth_hint_m + options_.background_search_m, &z);
  if (zr != box + mask_rect_.tl()) return;
  const float front_z = static_cast<float>(depth_hint_m - options_.front_of_person_m);
  // The component's pixels measured in front of the person.
  const auto in_front = [&](int r, int c) {
    return outside_labels_.at<int>(box.y + r, box.x + c) == component &&
           z.at<float>(r, c) < front_z;
  };
  front_.create(box.size(), CV_8UC1);
  front_.setTo(0);
  int measured = 0;
  for (int r = 0; r < box.height; ++r) {
    auto* fp = front_.ptr<std::uint8_t>(r);
    for (int c = 0; c < box.width; ++c) {
      if (in_front(r, c)) fp[c] = 255, ++measured;
    }
  }
  if (measured == 0) return;
  const int k = 2 * std::max(1, static_cast<int>(camera.Pixels(options_.hand_radius_m,
                                                               std::max(0.3, depth_hint_m)))) +
                1;
  if (close_kernel_.cols != k)
    close_kernel_ = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k));
  cv::morphologyEx(front_, front_, cv::MORPH_CLOSE, close_kernel_);
  for (int r = 0; r < box.height; ++r) {
    const int* lp = outside_labels_.ptr<int>(box.y + r) + box.x;
    auto* fp = front_.ptr<std::uint8_t>(r);
    for (int c = 0; c < box.width; ++c) {
      if (lp[c] != component) fp[c] = 0;
    }
  }
  const int n = cv::connectedComponentsWithStats(front_, front_labels_, front_stats_,
                                                 front_centroids_, 8, CV_32S);
  const double min_area = AreaPx(options_.min_blob_area_m2, camera, depth_hint_m);
  const double max_area = AreaPx(options_.max_front_blob_area_m2, camera, depth_hint_m);
  for (int j = 1; j < n; ++j) {
    const int area = front_stats_.at<int>(j, cv::CC_STAT_AREA);
    if (area < min_area || area > max_area) continue;
    const cv::Rect part = ComponentBox(front_stats_, j);
    // StereoBM on a textured skin-coloured wall gives scattered false near depths: a hand is
    // mostly measured, at one depth, within an arm's reach in front of the person.
    values_.clear();
    for (int r = part.y; r < part.br().y; ++r) {
      const int* lp = front_labels_.ptr<int>(r);
      for (int c = part.x; c < part.br().x; ++c) {
        if (lp[c] == j && in_front(r, c)) values_.push_back(z.at<float>(r, c));
      }
    }
    if (values_.empty() || values_.size() < options_.split_min_measured_share * area) continue;
    const auto mid = values_.begin() + values_.size() / 2;
    std::nth_element(values_.begin(), mid, values_.end());
    const float median = *mid;
    if (median < depth_hint_m - options_.split_max_reach_m) continue;
    for (float& v : values_) v = std::abs(v - median);
    std::nth_element(values_.begin(), mid, values_.end());
    if (*mid > options_.split_max_depth_mad_m) continue;
    for (int r = part.y; r < part.br().y; ++r) {
      const int* lp = front_labels_.ptr<int>(r);
      auto* ap = allowed_.ptr<std::uint8_t>(box.y + r) + box.x;
      for (int c = part.x; c < part.br().x; ++c) {
        if (lp[c] == j) ap[c] = 255;
      }
    }
  }
}

const std::vector<HandBlob>& HandDetector::Blobs(const cv::Mat& bgr, const SkinModel& skin,
                                                 const PersonRegion& person,
                                                 std::span<const cv::Rect> exclude,
                                                 const StereoCamera& camera, DepthProvider* depth,
                                                 std::span<const cv::Rect> exclude_ellipses) {
  std::vector<HandBlob>& blobs = blobs_;
  blobs.clear();
  blobs.reserve(kMaxBlobs);
  values_.reserve(static_cast<std::size_t>(camera.width) * camera.height);
  probe_skin_.reserve(static_cast<std::size_t>(camera.width));
  const double depth_hint_m = person.depth_m;
  mask_rect_ = skin.Classify(bgr, SearchRegion(person, camera), &scores_);
  if (mask_rect_.empty()) {
    mask_.release();
    return blobs;
  }
  cv::threshold(scores_, mask_, skin.threshold() - 1, 255, cv::THRESH_BINARY);
  if (!person.mask.empty() && person.mask.size() == person.box.size()) {
    // The person's depth component, dilated, in the coordinates of the search rectangle.
    allowed_.create(mask_rect_.size(), CV_8UC1);
    allowed_.setTo(0);
    const cv::Rect box_in_image = person.box & mask_rect_;
    if (!box_in_image.empty()) {
      person.mask(box_in_image - person.box.tl()).copyTo(allowed_(box_in_image - mask_rect_.tl()));
    }
    const int d = static_cast<int>(camera.Pixels(options_.mask_dilation_m, depth_hint_m));
    if (d >= 1) {
      if (dilate_kernel_.cols != 2 * d + 1) {
        dilate_kernel_ =
            cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * d + 1, 2 * d + 1));
      }
      cv::dilate(allowed_, allowed_, dilate_kernel_);
    }
    if (options_.front_of_person_m > 0.0 && depth != nullptr)
      AllowInFront(camera, depth_hint_m, depth);
    cv::bitwise_and(mask_, allowed_, mask_);
  }
  for (const auto& e : exclude) {
    const cv::Rect local = (e & mask_rect_) - mask_rect_.tl();
    if (!local.empty()) mask_(local).setTo(0);
  }
  // Rows whose point at the person's depth lies within floor_margin_m of the floor are cut; the
  // columns with skin floor_probe_m lower still are remembered (the floor seen down there).
  int cut_row = mask_rect_.height;
  probe_skin_.assign(static_cast<std::size_t>(mask_rect_.width), 0);
  if (options_.remove_floor) {
    bool probed = false;
    for (int r = 0; r < mask_rect_.height; ++r) {
      const double v = mask_rect_.y + r;
      const double u = mask_rect_.x + 0.5 * mask_rect_.width;
      const double height_m = HeightAboveFloor(camera, u, v, depth_hint_m);
      if (height_m >= options_.floor_margin_m) continue;
      cut_row = std::min(cut_row, r);
      if (!probed && options_.floor_probe_m > 0.0 &&
          height_m < options_.floor_margin_m - options_.floor_probe_m) {
        const auto* mp = mask_.ptr<std::uint8_t>(r);
        for (int c = 0; c < mask_rect_.width; ++c) probe_skin_[c] = mp[c];
        probed = true;
      }
      mask_.row(r).setTo(0);
    }
  }
  const int median =
      options_.median_px > 0
          ? (static_cast<int>(std::lround(options_.median_px * camera.width / 640.0)) | 1)
          : 0;
  if (median >= 3) cv::medianBlur(mask_, mask_, median);
  const int k = OpeningPx(camera);
  Open(k, &mask_);
  // Excluded ellipses (the tracked face): a skin blob is the face's own and goes whole when it
  // lies wholly inside the ellipse's box enlarged by owned_blob_scale, or when it has pixels
  // inside the ellipse and is no larger than the ellipse (the face beside a lagging estimate);
  // a larger blob has a hand attached (raised beside the face), and only the ellipse is cut.
  if (!exclude_ellipses.empty()) {
    const int count =
        cv::connectedComponentsWithStats(mask_, labels_, stats_, centroids_, 8, CV_32S);
    for (const auto& e : exclude_ellipses) {
      if (e.empty() || (e & mask_rect_).empty()) continue;
      const cv::Point2f centre(static_cast<float>(e.x - mask_rect_.x + 0.5 * e.width),
                               static_cast<float>(e.y - mask_rect_.y + 0.5 * e.height));
      const double k = options_.owned_blob_scale;
      const cv::Rect owned(static_cast<int>(centre.x - 0.5 * k * e.width),
                           static_cast<int>(centre.y - 0.5 * k * e.height),
                           static_cast<int>(k * e.width) + 1, static_cast<int>(k * e.height) + 1);
      const cv::Rect local = (e - mask_rect_.tl());
      const double a2 = 0.25 * e.width * e.width, b2 = 0.25 * e.height * e.height;
      const auto inside_ellipse = [&](int r, int c) {
        const double du = c + 0.5 - centre.x, dv = r + 0.5 - centre.y;
        return du * du / a2 + dv * dv / b2 <= 1.0;
      };
      for (int i = 1; i < count; ++i) {
        const cv::Rect blob = ComponentBox(stats_, i);
        const cv::Rect overlap = blob & local;
        if (overlap.empty()) continue;
        bool own = (blob & owned) == blob;
        if (!own && blob.width <= e.width && blob.height <= e.height) {
          for (int r = overlap.y; r < overlap.br().y && !own; ++r) {
            const int* lp = labels_.ptr<int>(r);
            for (int c = overlap.x; c < overlap.br().x; ++c) {
              if (lp[c] == i && inside_ellipse(r, c)) {
                own = true;
                break;
              }
            }
          }
        }
        if (!own) continue;
        for (int r = blob.y; r < blob.br().y; ++r) {
          const int* lp = labels_.ptr<int>(r);
          auto* mp = mask_.ptr<std::uint8_t>(r);
          for (int c = blob.x; c < blob.br().x; ++c) {
            if (lp[c] == i) mp[c] = 0;
          }
        }
      }
      cv::ellipse(mask_, cv::RotatedRect(centre, cv::Size2f(e.size()), 0.f), cv::Scalar(0),
                  cv::FILLED);
    }
  }
  const int n = cv::connectedComponentsWithStats(mask_, labels_, stats_, centroids_, 8, CV_32S);
  const double min_area = AreaPx(options_.min_blob_area_m2, camera, depth_hint_m);
  // The kMaxBlobs largest, kept sorted (a blob displaces only a strictly smaller one).
  for (int i = 1; i < n; ++i) {
    const int area = stats_.at<int>(i, cv::CC_STAT_AREA);
    if (area < min_area) continue;
    // A blob cut by the floor band whose skin goes on down to the probe row is the floor (seen
    // between or beside the legs): a hanging hand ends above it.
    const int left = stats_.at<int>(i, cv::CC_STAT_LEFT);
    const int bottom = stats_.at<int>(i, cv::CC_STAT_TOP) + stats_.at<int>(i, cv::CC_STAT_HEIGHT);
    if (bottom >= cut_row - k &&
        std::any_of(probe_skin_.begin() + left,
                    probe_skin_.begin() + left + stats_.at<int>(i, cv::CC_STAT_WIDTH),
                    [](std::uint8_t m) { return m != 0; })) {
      continue;
    }
    if (blobs.size() == kMaxBlobs && area <= blobs.back().area_px) continue;
    HandBlob blob;
    blob.area_px = area;
    blob.box = ComponentBox(stats_, i) + mask_rect_.tl();
    blob.centre_px = cv::Point2d(centroids_.at<double>(i, 0) + mask_rect_.x,
                                 centroids_.at<double>(i, 1) + mask_rect_.y);
    blob.depth_m = depth_hint_m;
    if (blobs.size() == kMaxBlobs) blobs.pop_back();
    const auto at = std::upper_bound(
        blobs.begin(), blobs.end(), blob,
        [](const HandBlob& a, const HandBlob& b) { return a.area_px > b.area_px; });
    blobs.insert(at, blob);
  }
  // 3D of the blobs from the median depth of their own pixels.
  std::size_t kept = 0;
  for (auto& blob : blobs) {
    if (depth != nullptr) {
      const std::optional<float> z =
          MedianDepth(blob.box, blob.area_px, depth_hint_m, depth, [&](int r, int c) {
            return mask_.at<std::uint8_t>(r, c) != 0 && labels_.at<int>(r, c) > 0;
          });
      if (z) {
        blob.depth_m = *z;
        blob.depth_measured = true;
      }
    }
    if (blob.depth_measured &&
        std::abs(blob.depth_m - depth_hint_m) > options_.max_depth_offset_m) {
      continue;
    }
    blob.p_camera = camera.Backproject(blob.centre_px.x, blob.centre_px.y, blob.depth_m);
    blobs[kept++] = blob;
  }
  blobs.resize(kept);
  return blobs;
}

HandDetection HandDetector::Detect(const cv::Mat& bgr, const SkinModel& skin,
                                   const PersonRegion& person, const cv::Rect& face_box,
                                   const StereoCamera& camera, DepthProvider* depth) {
  HandDetection detection;
  const double s = options_.face_exclusion_scale;
  const cv::Rect face_excluded(static_cast<int>(face_box.x - 0.5 * (s - 1.0) * face_box.width),
                               static_cast<int>(face_box.y - 0.5 * (s - 1.0) * face_box.height),
                               static_cast<int>(s * face_box.width),
                               static_cast<int>(s * face_box.height));
  const std::vector<HandBlob>& found =
      Blobs(bgr, skin, person, std::span<const cv::Rect>(&face_excluded, 1), camera, depth);
  detection.blobs = static_cast<int>(found.size());
  const std::span<const HandBlob> blobs(found.data(), std::min<std::size_t>(2, found.size()));
  const double face_x = face_box.x + 0.5 * face_box.width;
  // Image-right of the face is the person's left when they face the camera.
  auto is_left = [&](const HandBlob& b) {
    return (b.centre_px.x > face_x) == options_.person_faces_camera;
  };
  if (blobs.size() == 2) {
    const bool first_is_more_right = blobs[0].centre_px.x > blobs[1].centre_px.x;
    const HandBlob& image_right = first_is_more_right ? blobs[0] : blobs[1];
    const HandBlob& image_left = first_is_more_right ? blobs[1] : blobs[0];
    detection.left = options_.person_faces_camera ? image_right : image_left;
    detection.right = options_.person_faces_camera ? image_left : image_right;
  } else if (blobs.size() == 1) {
    (is_left(blobs[0]) ? detection.left : detection.right) = blobs[0];
  }
  return detection;
}

}  // namespace pointing::detect
