// Pairing of two timestamped image streams (two cameras that are not one device).
#pragma once

#include <deque>
#include <optional>

#include <opencv2/core.hpp>

#include "capture/stereo_source.h"

namespace pointing::capture {

/// One image of one stream.
struct TimedImage {
  cv::Mat image;
  double time_s = 0.0;  ///< capture time, seconds, on a clock shared by both streams
};

/// Pairs left and right images by timestamp. Invariant: the two queues never both hold an image
/// that could still pair (every Push pairs or drops until that holds). An image is dropped (and
/// counted as unpaired) when the other stream already holds a newer image further than
/// max_skew_s away, i.e. when it can no longer get a partner.
class StreamPairer {
 public:
  /// @throws std::invalid_argument if max_skew_s < 0 or max_queue < 1.
  explicit StreamPairer(double max_skew_s, std::size_t max_queue = 8);

  void PushLeft(TimedImage image);
  void PushRight(TimedImage image);

  /// The oldest complete pair, if any (updates stats: pairs, skew).
  std::optional<std::pair<TimedImage, TimedImage>> PopPair();

  /// End of input: images left in the queues are counted as unpaired and discarded.
  void Flush();

  /// pairs, left/right_images, unpaired_*, skew fields; the caller owns dropped and timeouts.
  SourceStats& stats() { return stats_; }
  const SourceStats& stats() const { return stats_; }
  std::size_t queued_left() const { return left_.size(); }
  std::size_t queued_right() const { return right_.size(); }

 private:
  void Match();

  double max_skew_s_;
  std::size_t max_queue_;
  std::deque<TimedImage> left_, right_;
  std::deque<std::pair<TimedImage, TimedImage>> ready_;
  SourceStats stats_;
};

}  // namespace pointing::capture
