// Hands (paper section 3.1): every pixel of the person region is classified with the face's skin
// model, a morphological opening removes small blobs, the two largest remaining blobs are the
// hands, left or right by their side of the face, centred by image moments, placed in 3D with the
// median depth of their pixels.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include "detect/camera.h"
#include "detect/depth.h"
#include "detect/person.h"
#include "detect/skin.h"

namespace pointing::detect {

struct HandDetectorOptions {
  /// The person box is widened by this on each side and at the top: a stretched arm's hand may
  /// have no depth and fall outside the depth component, metres at the person's depth.
  double margin_m = 0.35;
  /// Only pixels within this distance of the person's depth component are searched (a hand
  /// without measured depth may lie just outside it), metres at the person's depth.
  double mask_dilation_m = 0.0;
  /// Skin pixels outside that component are searched too where their measured depth is at least
  /// this much nearer than the person's (a raised or stretched hand whose thin arm has no depth
  /// in the coarse component), metres; <= 0 = off.
  double front_of_person_m = 0.15;
  /// ... when such a component is hand-sized: at most this frontal area, m^2 (a hand ~0.008, a
  /// hand with its forearm ~0.02; a larger one is skin-coloured background, and is not measured).
  double max_front_blob_area_m2 = 0.03;
  /// A larger such component (a hand raised against a skin-coloured wall is one component with
  /// the wall) is split by depth: its pixels measured front_of_person_m in front of the person,
  /// closed with a disc of hand_radius_m within the component, give the hand-sized candidates.
  bool split_background_by_depth = true;
  /// A hand's half-width, metres (the closing above: a hand's inside has little texture).
  double hand_radius_m = 0.04;
  /// StereoBM on a textured skin-coloured wall gives scattered false near depths, so such a
  /// candidate must have at least this share of its pixels measured in front, their median depth
  /// at most split_max_reach_m (an arm's reach, 0.386 H to the hand's centre) in front of the
  /// person, and their median absolute deviation at most split_max_depth_mad_m. On the 12 seed-1
  /// rendered takes (tracker seed 1) these keep 92 of the 105 candidates within 15 cm of a true
  /// hand and 488 of the 7,229 others (docs/tracking.md). Share, metres, metres.
  double split_min_measured_share = 0.5;
  double split_max_reach_m = 0.7;
  double split_max_depth_mad_m = 0.1;
  /// Side of the square opening kernel, pixels at 640x480 (scaled with the image width).
  int opening_px = 3;
  /// Blobs smaller than this frontal area are dropped, m^2 (a hand is ~0.008 m^2 seen from the
  /// front; a fist or a hand seen edge-on ~0.003).
  double min_blob_area_m2 = 0.0012;
  /// The face box enlarged by this factor is not searched (the face is not a hand; the
  /// cascade's box covers the inner face only, the head is ~1.7 times wider).
  double face_exclusion_scale = 1.8;
  /// A skin blob of an excluded ellipse (the tracked face) is the face's own and is dropped whole
  /// when it fits in the ellipse's box enlarged by this factor, or when it has pixels inside the
  /// ellipse and is no larger than the ellipse's box (the face beside a lagging face estimate); a
  /// larger one is cut by the ellipse only (a hand raised beside the face keeps its pixels).
  double owned_blob_scale = 1.5;
  /// Median filter of the binary skin mask before the opening, pixels at 640x480 (odd; 0 = off):
  /// removes the speckle that sensor noise gives skin-coloured walls and floors.
  int median_px = 0;
  /// Skin less than floor_margin_m above the floor (at the person's depth) is not a hand: wooden
  /// floors are skin-coloured, and hands hang 0.7-0.8 m above the floor.
  /// Same plane as PersonSegmenterOptions (camera 1.3 m above a level floor).
  bool remove_floor = true;
  Eigen::Vector3d floor_point = Eigen::Vector3d(0.0, 1.3, 0.0);
  Eigen::Vector3d floor_normal = Eigen::Vector3d(0.0, -1.0, 0.0);
  double floor_margin_m = 0.6;
  /// A blob reaching down to that cut whose columns still have skin floor_probe_m lower is the
  /// floor itself (seen between or beside the legs) and is dropped: a hanging hand ends above
  /// (fingertips at 0.377 H, 0.57 m or more for H >= 1.5 m), metres; 0 = off.
  double floor_probe_m = 0.15;
  /// A blob whose measured depth is further than this from the person's is not theirs, metres.
  double max_depth_offset_m = 1.2;
  /// Blob depths are searched up to this far behind the person, metres.
  double background_search_m = 3.0;
  /// The person faces the camera: their left hand is on the image's right (larger x).
  bool person_faces_camera = true;
};

struct HandBlob {
  cv::Point2d centre_px;        ///< image-moment centre, full-resolution pixels
  double area_px = 0.0;         ///< skin pixels of the blob
  cv::Rect box;                 ///< bounding box, pixels
  bool depth_measured = false;  ///< depth from the blob's own pixels (else the person's)
  double depth_m = 0.0;
  Eigen::Vector3d p_camera = Eigen::Vector3d::Zero();  ///< centre in 3D, metres
};

struct HandDetection {
  std::optional<HandBlob> left;  ///< the person's left hand
  std::optional<HandBlob> right;
  int blobs = 0;  ///< blobs that survived opening and the size test
};

class HandDetector {
 public:
  explicit HandDetector(const HandDetectorOptions& options = {});

  /// Hands of `person` whose face is `face_box`, in a BGR image.
  HandDetection Detect(const cv::Mat& bgr, const SkinModel& skin, const PersonRegion& person,
                       const cv::Rect& face_box, const StereoCamera& camera, DepthProvider* depth);

  /// Blobs returns at most this many (the largest).
  static constexpr std::size_t kMaxBlobs = 4;

  /// The largest kMaxBlobs skin blobs in the search region of `person` (its box widened,
  /// restricted to its dilated mask when it has one, plus hand-sized skin well in front of the
  /// person outside it), except inside the rectangles `exclude` and
  /// the ellipses inscribed in `exclude_ellipses`, largest first (equal areas: first in scan
  /// order), each placed in 3D using depths near the person's; those whose depth is too far from
  /// the person's are dropped. The detector's storage, valid until the next call (no allocation
  /// per frame).
  const std::vector<HandBlob>& Blobs(const cv::Mat& bgr, const SkinModel& skin,
                                     const PersonRegion& person, std::span<const cv::Rect> exclude,
                                     const StereoCamera& camera, DepthProvider* depth,
                                     std::span<const cv::Rect> exclude_ellipses = {});

  /// The region searched by Detect for a person (the widened box), full-resolution pixels.
  cv::Rect SearchRegion(const PersonRegion& person, const StereoCamera& camera) const;

  /// The binary skin mask (255 = skin, after opening) of the last call and its rectangle.
  const cv::Mat& skin_mask() const { return mask_; }
  const cv::Rect& skin_rect() const { return mask_rect_; }

 private:
  HandDetectorOptions options_;
  /// Marks in allowed_ the hand-sized skin components outside it that lie front_of_person_m or
  /// more in front of the person (HandDetectorOptions::front_of_person_m).
  void AllowInFront(const StereoCamera& camera, double depth_hint_m, DepthProvider* depth);
  /// AllowInFront for one too-large component of outside_labels_: its part in front of the
  /// person (HandDetectorOptions::split_background_by_depth).
  void AllowFrontOf(int component, const StereoCamera& camera, double depth_hint_m,
                    DepthProvider* depth);
  /// Side of the opening kernel at this camera's width (opening_px at 640x480), pixels.
  int OpeningPx(const StereoCamera& camera) const;
  /// Opens a binary mask in place with a k x k square (k <= 1: unchanged): the union of the k x k
  /// squares inside the mask, for odd and even k alike.
  void Open(int k, cv::Mat* mask);
  /// Pixels of a frontal area at depth_m, pixels^2.
  static double AreaPx(double area_m2, const StereoCamera& camera, double depth_m);
  /// Height above the floor plane of pixel (u, v) placed at depth_m, metres.
  double HeightAboveFloor(const StereoCamera& camera, double u, double v, double depth_m) const;
  /// Median measured depth (the blobs' range around depth_hint_m) of the pixels of `box` (image
  /// pixels) for which keep(row, column) holds, both in mask_rect_ coordinates; nullopt when
  /// fewer than max(5, area_px / 10) are measured.
  template <typename Keep>
  std::optional<float> MedianDepth(const cv::Rect& box, int area_px, double depth_hint_m,
                                   DepthProvider* depth, Keep keep);

  cv::Mat scores_, mask_, labels_, stats_, centroids_, allowed_;
  cv::Mat outside_, outside_labels_, outside_stats_, outside_centroids_;         ///< AllowInFront's
  cv::Mat front_, front_labels_, front_stats_, front_centroids_, close_kernel_;  ///< AllowFrontOf's
  cv::Mat open_kernel_, dilate_kernel_;  ///< structuring elements, rebuilt when their size changes
  cv::Rect mask_rect_;
  std::vector<HandBlob> blobs_;           ///< capacity kMaxBlobs
  std::vector<float> values_;             ///< a blob's depths, capacity the image's pixels
  std::vector<std::uint8_t> probe_skin_;  ///< skin at the floor probe row, per column
};

}  // namespace pointing::detect
