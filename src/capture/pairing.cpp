#include "capture/pairing.h"

#include <cmath>
#include <cstdio>

#include "common/check.h"

namespace pointing::capture {

StreamPairer::StreamPairer(double max_skew_s, std::size_t max_queue)
    : max_skew_s_(max_skew_s), max_queue_(max_queue) {
  POINTING_CHECK(max_skew_s >= 0.0 && std::isfinite(max_skew_s), "max_skew_s must be >= 0");
  POINTING_CHECK(max_queue >= 1, "max_queue must be >= 1");
}

void StreamPairer::PushLeft(TimedImage image) {
  ++stats_.left_images;
  left_.push_back(std::move(image));
  Match();
}

void StreamPairer::PushRight(TimedImage image) {
  ++stats_.right_images;
  right_.push_back(std::move(image));
  Match();
}

void StreamPairer::Match() {
  while (!left_.empty() && !right_.empty()) {
    const double dt = left_.front().time_s - right_.front().time_s;
    if (std::abs(dt) <= max_skew_s_) {
      // Prefer the closer partner when the next image of the other stream is closer still.
      if (dt < 0 && left_.size() > 1 &&
          std::abs(left_[1].time_s - right_.front().time_s) < std::abs(dt)) {
        left_.pop_front();
        ++stats_.unpaired_left;
        continue;
      }
      if (dt > 0 && right_.size() > 1 &&
          std::abs(right_[1].time_s - left_.front().time_s) < std::abs(dt)) {
        right_.pop_front();
        ++stats_.unpaired_right;
        continue;
      }
      ready_.emplace_back(std::move(left_.front()), std::move(right_.front()));
      left_.pop_front();
      right_.pop_front();
    } else if (dt < 0) {
      left_.pop_front();  // the right stream is already past it: no partner will come
      ++stats_.unpaired_left;
    } else {
      right_.pop_front();
      ++stats_.unpaired_right;
    }
  }
  // One stream stalled: keep a bounded backlog of the other.
  while (left_.size() > max_queue_) {
    left_.pop_front();
    ++stats_.unpaired_left;
  }
  while (right_.size() > max_queue_) {
    right_.pop_front();
    ++stats_.unpaired_right;
  }
}

std::optional<std::pair<TimedImage, TimedImage>> StreamPairer::PopPair() {
  if (ready_.empty()) return std::nullopt;
  auto pair = std::move(ready_.front());
  ready_.pop_front();
  const double skew = std::abs(pair.first.time_s - pair.second.time_s);
  const double t = 0.5 * (pair.first.time_s + pair.second.time_s);
  if (stats_.pairs == 0) stats_.first_time_s = t;
  stats_.last_time_s = t;
  ++stats_.pairs;
  stats_.sum_skew_s += skew;
  if (skew > stats_.max_skew_s) stats_.max_skew_s = skew;
  return pair;
}

void StreamPairer::Flush() {
  stats_.unpaired_left += static_cast<std::int64_t>(left_.size());
  stats_.unpaired_right += static_cast<std::int64_t>(right_.size());
  left_.clear();
  right_.clear();
}

double SourceStats::source_fps() const {
  if (pairs < 2 || last_time_s <= first_time_s) return 0.0;
  return static_cast<double>(pairs - 1) / (last_time_s - first_time_s);
}

std::string SourceStats::BriefReport() const {
  char line[256];
  std::snprintf(line, sizeof(line),
                "pairs=%lld unpaired_left=%lld unpaired_right=%lld dropped=%lld timeouts=%lld "
                "skipped=%lld reconnects=%lld skew_mean=%.3fms skew_max=%.3fms source_fps=%.2f",
                static_cast<long long>(pairs), static_cast<long long>(unpaired_left),
                static_cast<long long>(unpaired_right), static_cast<long long>(dropped),
                static_cast<long long>(timeouts), static_cast<long long>(skipped_frames),
                static_cast<long long>(reconnects), 1e3 * mean_skew_s(), 1e3 * max_skew_s,
                source_fps());
  return line;
}

}  // namespace pointing::capture
