#include "capture/reconnecting_source.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "common/check.h"

namespace pointing::capture {
namespace {

// a += b for the counters; the time span and the skew extremes combine.
void Add(const SourceStats& b, SourceStats* a) {
  if (b.pairs > 0) {
    if (a->pairs == 0) a->first_time_s = b.first_time_s;
    a->last_time_s = b.last_time_s;
  }
  a->pairs += b.pairs;
  a->left_images += b.left_images;
  a->right_images += b.right_images;
  a->unpaired_left += b.unpaired_left;
  a->unpaired_right += b.unpaired_right;
  a->dropped += b.dropped;
  a->skipped_frames += b.skipped_frames;
  a->sum_skew_s += b.sum_skew_s;
  a->max_skew_s = std::max(a->max_skew_s, b.max_skew_s);
}

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.1f s", s);
  return text;
}

std::chrono::steady_clock::duration Duration(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(s));
}

}  // namespace

ReconnectingSource::ReconnectingSource(Opener open, std::unique_ptr<StereoSource> first,
                                       const ReconnectOptions& options)
    : open_(std::move(open)), inner_(std::move(first)), options_(options) {
  POINTING_CHECK(open_ && inner_, "ReconnectingSource needs an opener and an open source");
  POINTING_CHECK(options.initial_backoff_s > 0 &&
                     options.max_backoff_s >= options.initial_backoff_s && options.max_wait_s > 0,
                 "reconnect backoff: 0 < initial <= max, max_wait > 0");
  description_ = inner_->Describe();
  calibration_ = inner_->calibration();
}

ReconnectingSource::~ReconnectingSource() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  if (worker_.joinable()) worker_.join();
}

std::string ReconnectingSource::Describe() const {
  return description_ + (inner_ ? "" : " [reconnecting]");
}

const SourceStats& ReconnectingSource::stats() const {
  stats_ = closed_;
  if (inner_) Add(inner_->stats(), &stats_);
  stats_.timeouts = timeouts_;
  return stats_;
}

void ReconnectingSource::Lose(const std::string& why) {
  Add(inner_->stats(), &closed_);
  spdlog::warn("{}: {}; closing the cameras, reopening in {}", description_, why,
               Seconds(options_.initial_backoff_s));
  progress_ = "closing the lost cameras";
  worker_ = std::thread(&ReconnectingSource::Reopen, this, std::move(inner_));
}

void ReconnectingSource::Reopen(std::unique_ptr<StereoSource> lost) {
  const auto closing = std::chrono::steady_clock::now();
  lost.reset();  // stop acquisition, free the streams (blocks for seconds on a vanished camera)
  const double closed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - closing).count();
  double backoff_s = options_.initial_backoff_s;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    progress_ = "cameras closed (in " + Seconds(closed_s) + "), reopening in " + Seconds(backoff_s);
  }
  spdlog::info("{}: {}", description_, progress_);
  for (int attempt = 1;; ++attempt) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (changed_.wait_for(lock, Duration(backoff_s), [&] { return stop_; })) return;
    }
    try {
      std::unique_ptr<StereoSource> source = open_();
      std::lock_guard<std::mutex> lock(mutex_);
      reopened_ = std::move(source);
      progress_ = "reopened after " + std::to_string(attempt - 1) + " failed attempt(s)";
      changed_.notify_all();
      return;
    } catch (const std::exception& e) {
      backoff_s = std::min(2 * backoff_s, options_.max_backoff_s);
      std::lock_guard<std::mutex> lock(mutex_);
      progress_ = "reopening failed (attempt " + std::to_string(attempt) + "): " + e.what() +
                  "; next in " + Seconds(backoff_s);
      spdlog::warn("{}: {}", description_, progress_);
    }
  }
}

SourceStatus ReconnectingSource::Next(StereoFrame* frame) {
  if (!inner_) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait_for(lock, Duration(options_.max_wait_s), [&] { return reopened_ != nullptr; });
    if (!reopened_) {
      ++timeouts_;
      error_ = "cameras away: " + progress_;
      return SourceStatus::kTimeout;
    }
    inner_ = std::move(reopened_);
    lock.unlock();
    worker_.join();
    ++closed_.reconnects;
    spdlog::info("{}: cameras back", description_);
  }
  const SourceStatus status = inner_->Next(frame);
  if (status == SourceStatus::kFrame) {
    frame->sequence = delivered_++;
    return status;
  }
  if (status == SourceStatus::kEndOfStream) return status;
  const std::string why = inner_->error();
  Lose(why);
  ++timeouts_;
  error_ = "camera lost (" + why + "); reopening in " + Seconds(options_.initial_backoff_s);
  return SourceStatus::kTimeout;
}

}  // namespace pointing::capture
