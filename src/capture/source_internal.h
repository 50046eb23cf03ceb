// Internal to src/capture: the factories behind OpenSource and a small base class. Not for
// callers outside this module (they use stereo_source.h).
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "capture/stereo_source.h"

namespace pointing::capture::internal {

/// Keeps stats and the last error message for the concrete sources.
class SourceBase : public StereoSource {
 public:
  const SourceStats& stats() const override { return stats_; }
  const std::string& error() const override { return error_; }

 protected:
  SourceStatus Fail(std::string message) {
    error_ = std::move(message);
    return SourceStatus::kError;
  }
  SourceStatus TimedOut(std::string message) {
    error_ = std::move(message);
    ++stats_.timeouts;
    return SourceStatus::kTimeout;
  }
  /// Records a delivered pair in stats_ (sources that pair by themselves).
  void CountPair(const StereoFrame& frame);

  SourceStats stats_;
  std::string error_;
};

/// Sleeps so that source time `time_s` is replayed at wall time start + (time_s - first).
class ReplayClock {
 public:
  void WaitFor(double time_s);

 private:
  bool started_ = false;
  double first_time_s_ = 0.0;
  std::chrono::steady_clock::time_point start_;
};

/// Splits a side-by-side image into its halves (copies into reused buffers).
/// Returns false when the width is odd.
bool SplitSideBySide(const cv::Mat& image, cv::Mat* left, cv::Mat* right);

std::unique_ptr<StereoSource> OpenRecordingSource(const SourceUri& uri,
                                                  const SourceOptions& options);
std::unique_ptr<StereoSource> OpenRgbdSource(const SourceUri& uri, const SourceOptions& options);
std::unique_ptr<StereoSource> OpenVideoSource(const SourceUri& uri, const SourceOptions& options);
std::unique_ptr<StereoSource> OpenV4l2Source(const SourceUri& uri, const SourceOptions& options);
std::unique_ptr<StereoSource> OpenAravisSource(const SourceUri& uri, const SourceOptions& options);

}  // namespace pointing::capture::internal
