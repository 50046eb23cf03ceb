// Person candidates from depth (paper section 3.1): connected components over the depth image
// (neighbours join when their depths agree), each tested for being human-sized by its metric
// height, width, width/height ratio and image position. Several people give several candidates.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "detect/camera.h"

namespace pointing::detect {

struct PersonSegmenterOptions {
  /// Neighbouring pixels join a component when their depths differ by less than
  /// join_base_m + join_per_m2 * z^2 (stereo depth noise grows with z^2), metres.
  double join_base_m = 0.06;
  double join_per_m2 = 0.012;
  /// Depths considered, metres: the paper's users stand ~3 m away (2-4 m). Beyond 4.5 m a face
  /// (0.14 m) is under 25 px at 640x480 (f = 800 px), too small for the 24 px cascade, and
  /// furniture at the far wall would be taken for a person.
  double min_depth_m = 0.7;
  double max_depth_m = 4.5;
  /// The floor is removed before labelling (it would join the feet to the whole room): points
  /// less than floor_margin_m above the plane are dropped. Defaults: camera 1.3 m above a level
  /// floor, as in the paper and dataset::Scene. Disable with remove_floor = false.
  bool remove_floor = true;
  Eigen::Vector3d floor_point = Eigen::Vector3d(0.0, 1.3, 0.0);    ///< metres, camera frame
  Eigen::Vector3d floor_normal = Eigen::Vector3d(0.0, -1.0, 0.0);  ///< unit, pointing up
  double floor_margin_m = 0.10;
  /// Person tests on the component's metric extent (visible part), metres.
  double min_height_m = 0.45;
  double max_height_m = 2.4;
  double min_width_m = 0.22;
  double max_width_m = 2.0;  ///< both arms stretched sideways
  /// Height / width of the box at least this (a standing person is taller than wide, unless
  /// an arm is stretched: 1.7 m tall, 1.9 m wide with both arms out).
  double min_height_over_width = 0.7;
  /// Smallest share of the bounding box filled by the component (rejects thin frames, edges).
  double min_fill = 0.15;
  /// The top of the region must be above this fraction of the image height (a head is seen in
  /// the upper part of the image when the camera is at chest height).
  double max_top_fraction = 0.6;
  /// Components with fewer pixels are not even measured (noise), pixels of the depth image.
  int min_pixels = 60;
  /// With keep_cut_by_band, a component cut by a band of unknown depth along the left image
  /// border (stereo cannot match the left image's first columns: at 320x240 and 1.7 m
  /// the first 21 px) may be narrower than min_width_m if its top is at least
  /// min_cut_top_height_m above the floor plane (a standing person's head; a table top is
  /// 0.67-0.8 m). Not at the image border itself: there a person walking out leaves an arm
  /// without the head. Off by default (on for SEPO's set-up, docs/sepo.md: it changes the
  /// 12-subject tracking figures).
  bool keep_cut_by_band = false;
  double min_cut_top_height_m = 1.2;  ///< metres above the floor plane
};

/// A person candidate, in full-resolution pixels of the left image.
struct PersonRegion {
  cv::Rect box;           ///< bounding box, full-resolution pixels
  cv::Mat mask;           ///< CV_8UC1, box.size(), 255 inside the component
  double depth_m = 0.0;   ///< median depth of the component, metres
  double height_m = 0.0;  ///< metric extent of the box at depth_m
  double width_m = 0.0;
  int pixels = 0;  ///< component size in depth-image pixels
  /// Cut by the image border or by the unknown-depth band along it (too close or half out of
  /// view).
  bool touches_border = false;
};

struct PersonSegmentationSummary {
  int components = 0;      ///< components of at least min_pixels
  int rejected_size = 0;   ///< failed the height/width tests
  int accepted_cut = 0;    ///< narrower than min_width_m, kept as cut by the border
  int rejected_shape = 0;  ///< failed the ratio or fill test
  int rejected_position = 0;
  int valid_pixels = 0;  ///< pixels with depth in range after floor removal
  std::string BriefReport() const;
};

/// Labels `depth_m` (CV_32FC1 metres, NaN/0 unknown, any resolution) seen by `camera` (the
/// camera of that resolution) and returns candidates nearest first, boxes and masks scaled to
/// `full_camera`'s resolution. Keeps its buffers between calls: after the first call of a size,
/// a call allocates nothing of its own unless it finds more candidates than ever before.
class PersonSegmenter {
 public:
  /// @throws std::invalid_argument if the images or cameras are invalid (in Segment).
  explicit PersonSegmenter(const PersonSegmenterOptions& options = {});

  /// The candidates live in the segmenter's storage until the next call.
  std::span<const PersonRegion> Segment(const cv::Mat& depth_m, const StereoCamera& camera,
                                        const StereoCamera& full_camera,
                                        PersonSegmentationSummary* summary = nullptr);

  const PersonSegmenterOptions& options() const { return options_; }

 private:
  /// Whether component `label` (box at c0, r0) is cut by an unknown-depth band at the left
  /// border.
  bool CutAtLeft(int label, int c0, int r0, int box_w, int box_h) const;
  /// Height above the floor plane of the component's top pixel at depth_m, metres.
  double TopHeightM(int label, int c0, int r0, int box_w, double depth_m,
                    const StereoCamera& camera) const;

  PersonSegmenterOptions options_;
  cv::Mat z_, labels_, coarse_mask_;
  std::vector<int> stack_;
  /// Per row: the first column with known depth (any range); -1 for none.
  std::vector<int> first_known_;
  std::vector<float> depths_;
  std::vector<PersonRegion> people_;  ///< the first count_ are this call's, the rest spare
  std::size_t count_ = 0;
};

/// PersonSegmenter::Segment with local buffers (one-off calls).
std::vector<PersonRegion> SegmentPersons(const cv::Mat& depth_m, const StereoCamera& camera,
                                         const StereoCamera& full_camera,
                                         const PersonSegmenterOptions& options = {},
                                         PersonSegmentationSummary* summary = nullptr);

}  // namespace pointing::detect
