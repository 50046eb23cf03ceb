// A camera source that survives its cameras going away: after a timeout or an error it closes
// the cameras, reports it, and reopens them with exponential backoff until they are back.
// OpenSource returns one for aravis: and v4l2: unless reconnect=0 (docs/capture.md).
#pragma once

#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "capture/stereo_source.h"

namespace pointing::capture {

struct ReconnectOptions {
  /// Wait before the first reopening attempt, seconds; doubled after each failed attempt ...
  double initial_backoff_s = 0.5;
  /// ... up to this, seconds.
  double max_backoff_s = 8.0;
  /// Longest a Next() call waits while the cameras are away before returning kTimeout,
  /// seconds (the source's timeout_s, so a caller's loop keeps turning).
  double max_wait_s = 2.0;
};

/// Decorates a camera source. Closing the lost cameras and the reopening attempts run on a
/// worker thread (a camera API call on a vanished GigE camera can block for seconds), so
/// Next() never throws and, while the cameras are away, returns kTimeout within max_wait_s
/// with error() saying what was lost and how the attempts go. Sequence numbers continue across
/// reopenings; stats() add up over all openings (reconnects counts the successful reopenings).
class ReconnectingSource final : public StereoSource {
 public:
  using Opener = std::function<std::unique_ptr<StereoSource>()>;
  /// `open` makes a new inner source (throws when the cameras are not there); `first` is the
  /// one already open.
  ReconnectingSource(Opener open, std::unique_ptr<StereoSource> first,
                     const ReconnectOptions& options);
  /// Stops the attempts; waits for an attempt in progress to return.
  ~ReconnectingSource() override;
  ReconnectingSource(const ReconnectingSource&) = delete;
  ReconnectingSource& operator=(const ReconnectingSource&) = delete;

  SourceStatus Next(StereoFrame* frame) override;
  const SourceStats& stats() const override;
  const std::string& error() const override { return error_; }
  std::string Describe() const override;
  std::optional<StereoCalibration> calibration() const override { return calibration_; }

  bool connected() const { return inner_ != nullptr; }

 private:
  void Lose(const std::string& why);
  void Reopen(std::unique_ptr<StereoSource> lost);  // the worker

  Opener open_;
  std::unique_ptr<StereoSource> inner_;
  ReconnectOptions options_;
  std::string description_;
  std::optional<StereoCalibration> calibration_;
  SourceStats closed_;  // sums over the inner sources already closed
  mutable SourceStats stats_;
  std::string error_;
  std::int64_t delivered_ = 0;
  std::int64_t timeouts_ = 0;

  // Shared with the worker.
  std::mutex mutex_;
  std::condition_variable changed_;
  std::unique_ptr<StereoSource> reopened_;
  std::string progress_;  // what the worker is doing ("reopening failed (attempt 2): ...")
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace pointing::capture
