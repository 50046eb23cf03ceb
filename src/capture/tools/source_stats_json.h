// The SourceStats fields that pointing-record and pointing-replay both print in their --json line.
#pragma once

#include <nlohmann/json.hpp>

#include "capture/stereo_source.h"

namespace pointing::capture {

/// Adds pairs, unpaired_left/right, dropped, timeouts, skew_mean_ms, skew_max_ms and source_fps.
inline void AddSourceStats(const SourceStats& s, nlohmann::json* j) {
  (*j)["pairs"] = s.pairs;
  (*j)["unpaired_left"] = s.unpaired_left;
  (*j)["unpaired_right"] = s.unpaired_right;
  (*j)["dropped"] = s.dropped;
  (*j)["timeouts"] = s.timeouts;
  (*j)["skew_mean_ms"] = 1e3 * s.mean_skew_s();
  (*j)["skew_max_ms"] = 1e3 * s.max_skew_s;
  (*j)["source_fps"] = s.source_fps();
}

}  // namespace pointing::capture
