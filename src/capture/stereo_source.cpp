#include "capture/stereo_source.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <thread>

#include "capture/reconnecting_source.h"
#include "capture/source_internal.h"

namespace pointing::capture {
namespace {

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) {
    if (!out.empty()) out += ", ";
    out += item;
  }
  return out;
}

const std::vector<std::string>& KnownQueryKeys() {
  static const std::vector<std::string> keys = {
      "max_skew_s",     "timeout_s", "realtime",    "layout",    "width",
      "height",         "fps",       "exposure_us", "gain_db",   "trigger",
      "trigger_line",   "buffers",   "grey",        "reconnect", "reconnect_initial_s",
      "reconnect_max_s"};
  return keys;
}

double ParseDouble(const std::string& uri_key, const std::string& value) {
  try {
    std::size_t used = 0;
    const double v = std::stod(value, &used);
    if (used == value.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw SourceError("source option '" + uri_key + "=" + value + "': expected a number");
}

int ParseInt(const std::string& uri_key, const std::string& value) {
  int v = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || end != value.data() + value.size()) {
    throw SourceError("source option '" + uri_key + "=" + value + "': expected an integer");
  }
  return v;
}

bool ParseBool(const std::string& uri_key, const std::string& value) {
  if (value == "1" || value == "true" || value == "yes") return true;
  if (value == "0" || value == "false" || value == "no") return false;
  throw SourceError("source option '" + uri_key + "=" + value + "': expected 0 or 1");
}

SourceOptions ApplyQuery(const SourceUri& uri, SourceOptions options) {
  for (const auto& [key, value] : uri.query) {
    if (key == "max_skew_s") {
      options.max_skew_s = ParseDouble(key, value);
    } else if (key == "timeout_s") {
      options.timeout_s = ParseDouble(key, value);
    } else if (key == "realtime") {
      options.realtime = ParseBool(key, value);
    } else if (key == "layout") {
      if (value == "side-by-side") {
        options.layout = Layout::kSideBySide;
      } else if (value == "two-streams") {
        options.layout = Layout::kTwoStreams;
      } else {
        throw SourceError("source option 'layout=" + value +
                          "': expected side-by-side or two-streams");
      }
    } else if (key == "width") {
      options.width = ParseInt(key, value);
    } else if (key == "height") {
      options.height = ParseInt(key, value);
    } else if (key == "fps") {
      options.fps = ParseDouble(key, value);
    } else if (key == "exposure_us") {
      options.exposure_us = ParseDouble(key, value);
    } else if (key == "gain_db") {
      options.gain_db = ParseDouble(key, value);
    } else if (key == "trigger") {
      if (value == "free") {
        options.trigger = Trigger::kFreeRun;
      } else if (value == "software") {
        options.trigger = Trigger::kSoftware;
      } else if (value == "hardware") {
        options.trigger = Trigger::kHardware;
      } else {
        throw SourceError("source option 'trigger=" + value +
                          "': expected free, software or hardware");
      }
    } else if (key == "trigger_line") {
      options.trigger_line = value;
    } else if (key == "buffers") {
      options.buffers = ParseInt(key, value);
    } else if (key == "grey") {
      options.grey = ParseBool(key, value);
    } else if (key == "loop") {
      options.loop = ParseInt(key, value);
    } else if (key == "reconnect") {
      options.reconnect = ParseBool(key, value);
    } else if (key == "reconnect_initial_s") {
      options.reconnect_initial_s = ParseDouble(key, value);
    } else if (key == "reconnect_max_s") {
      options.reconnect_max_s = ParseDouble(key, value);
    } else {
      throw SourceError("unknown source option '" + key + "' (known: " + Join(KnownQueryKeys()) +
                        ")");
    }
  }
  if (options.max_skew_s < 0) throw SourceError("source option max_skew_s must be >= 0");
  if (options.timeout_s <= 0) throw SourceError("source option timeout_s must be > 0");
  if (options.width < 0 || options.height < 0 || options.fps < 0) {
    throw SourceError("source options width, height and fps must be >= 0");
  }
  if (options.buffers < 2) throw SourceError("source option buffers must be >= 2");
  if (options.loop < 1) throw SourceError("source option loop must be >= 1");
  if (!(options.reconnect_initial_s > 0) || options.reconnect_max_s < options.reconnect_initial_s)
    throw SourceError("source options: 0 < reconnect_initial_s <= reconnect_max_s");
  return options;
}

}  // namespace

std::string_view ToString(SourceStatus status) {
  switch (status) {
    case SourceStatus::kFrame:
      return "frame";
    case SourceStatus::kEndOfStream:
      return "end_of_stream";
    case SourceStatus::kTimeout:
      return "timeout";
    case SourceStatus::kError:
      return "error";
  }
  return "?";
}

const std::vector<std::string>& KnownSchemes() {
  static const std::vector<std::string> schemes = {"recording", "video", "v4l2", "aravis", "rgbd"};
  return schemes;
}

SourceUri ParseSourceUri(std::string_view text) {
  const std::size_t colon = text.find(':');
  if (colon == std::string_view::npos || colon == 0) {
    throw SourceError("source '" + std::string(text) +
                      "': expected SCHEME:PATH (schemes: " + Join(KnownSchemes()) + ")");
  }
  SourceUri uri;
  uri.scheme = std::string(text.substr(0, colon));
  std::string_view rest = text.substr(colon + 1);
  std::string_view query;
  if (const std::size_t q = rest.find('?'); q != std::string_view::npos) {
    query = rest.substr(q + 1);
    rest = rest.substr(0, q);
  }
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    if (item.empty()) throw SourceError("source '" + std::string(text) + "': empty path");
    uri.paths.emplace_back(item);
    if (comma == std::string_view::npos) break;
    rest = rest.substr(comma + 1);
    if (rest.empty()) throw SourceError("source '" + std::string(text) + "': empty path");
  }
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view item = query.substr(0, amp);
    const std::size_t eq = item.find('=');
    if (eq == std::string_view::npos || eq == 0) {
      throw SourceError("source '" + std::string(text) + "': query item '" + std::string(item) +
                        "' is not key=value");
    }
    uri.query[std::string(item.substr(0, eq))] = std::string(item.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    query = query.substr(amp + 1);
  }
  return uri;
}

std::unique_ptr<StereoSource> OpenSource(std::string_view text, const SourceOptions& defaults) {
  const SourceUri uri = ParseSourceUri(text);
  const auto& known = KnownSchemes();
  if (std::find(known.begin(), known.end(), uri.scheme) == known.end()) {
    throw SourceError("unknown source scheme '" + uri.scheme + "' in '" + std::string(text) +
                      "' (known: " + Join(known) + ")");
  }
  if (uri.paths.empty()) {
    throw SourceError("source '" + std::string(text) + "': no path or device after '" + uri.scheme +
                      ":'");
  }
  const SourceOptions options = ApplyQuery(uri, defaults);
  if (uri.scheme == "recording") return internal::OpenRecordingSource(uri, options);
  if (uri.scheme == "rgbd") return internal::OpenRgbdSource(uri, options);
  if (uri.scheme == "video") return internal::OpenVideoSource(uri, options);
  ReconnectingSource::Opener open = [uri, options] {
    return uri.scheme == "v4l2" ? internal::OpenV4l2Source(uri, options)
                                : internal::OpenAravisSource(uri, options);
  };
  // Cameras: the first opening throws as it is (a missing device is a clear error at start);
  // after that the cameras may come and go.
  std::unique_ptr<StereoSource> first = open();
  if (!options.reconnect) return first;
  ReconnectOptions reconnect;
  reconnect.initial_backoff_s = options.reconnect_initial_s;
  reconnect.max_backoff_s = options.reconnect_max_s;
  reconnect.max_wait_s = options.timeout_s;
  return std::make_unique<ReconnectingSource>(std::move(open), std::move(first), reconnect);
}

namespace internal {

void SourceBase::CountPair(const StereoFrame& frame) {
  const double skew = std::abs(frame.left_time_s - frame.right_time_s);
  const double t = frame.time_s();
  if (stats_.pairs == 0) stats_.first_time_s = t;
  stats_.last_time_s = t;
  ++stats_.pairs;
  ++stats_.left_images;
  ++stats_.right_images;
  stats_.sum_skew_s += skew;
  if (skew > stats_.max_skew_s) stats_.max_skew_s = skew;
}

void ReplayClock::WaitFor(double time_s) {
  const auto now = std::chrono::steady_clock::now();
  if (!started_) {
    started_ = true;
    first_time_s_ = time_s;
    start_ = now;
    return;
  }
  const auto due = start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                std::chrono::duration<double>(time_s - first_time_s_));
  if (due > now) std::this_thread::sleep_until(due);
}

bool SplitSideBySide(const cv::Mat& image, cv::Mat* left, cv::Mat* right) {
  if (image.cols % 2 != 0 || image.empty()) return false;
  const int half = image.cols / 2;
  image(cv::Rect(0, 0, half, image.rows)).copyTo(*left);
  image(cv::Rect(half, 0, half, image.rows)).copyTo(*right);
  return true;
}

}  // namespace internal
}  // namespace pointing::capture
