// Stereo sources: one interface for recorded takes, video files, V4L2 cameras, GigE/USB3 Vision
// cameras (Aravis) and RGB-D takes, chosen by one URI string (docs/capture.md lists them).
//
// Device code (V4L2, Aravis) lives in the .cpp files only; callers see this header.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include "capture/calibration.h"

namespace pointing::capture {

/// A source that cannot be opened or configured (unknown scheme, missing device, bad option).
/// CLIs print what() as one line and exit 2.
class SourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One stereo frame. For RGB-D sources `left` is the colour image, `right` is empty and
/// `depth_mm` holds the registered depth (CV_16UC1, millimetres, 0 = unknown).
struct StereoFrame {
  cv::Mat left;               ///< CV_8UC3 (BGR) or CV_8UC1
  cv::Mat right;              ///< same size and type as left (empty for RGB-D)
  cv::Mat depth_mm;           ///< RGB-D only
  double left_time_s = 0.0;   ///< capture time of the left image, seconds (source clock)
  double right_time_s = 0.0;  ///< capture time of the right image (or the depth image)
  std::int64_t sequence = 0;  ///< 0, 1, 2, ... in delivery order (recordings: the take's frame)

  /// Mean capture time of the pair, seconds.
  double time_s() const { return 0.5 * (left_time_s + right_time_s); }
  bool rgbd() const { return !depth_mm.empty(); }
};

/// What Next() produced. Never an exception: a stopped camera is kTimeout, a broken frame kError.
enum class SourceStatus { kFrame, kEndOfStream, kTimeout, kError };
std::string_view ToString(SourceStatus status);

enum class Layout {
  kTwoStreams,  ///< two files / two devices
  kSideBySide,  ///< one double-width image: left half = left camera
};

enum class Trigger {
  kFreeRun,   ///< cameras run on their own clocks at `fps`
  kSoftware,  ///< the source triggers both cameras at `fps` (pairs share one trigger)
  kHardware,  ///< an external line (trigger_line) triggers both cameras
};

/// Options of every source. Query options of the URI (`?key=value&...`) override these fields;
/// the names are the same (docs/capture.md).
struct SourceOptions {
  /// Largest |t_left - t_right| of a pair, seconds. Larger differences are not paired: the older
  /// image is dropped and counted. 10 ms pairs free-running 30 Hz cameras only when they are
  /// within a third of a frame period; triggered cameras are within ~1 ms.
  double max_skew_s = 0.010;
  /// Next() gives up and returns kTimeout after this long without a complete pair, seconds.
  double timeout_s = 2.0;
  /// File sources (recording:, rgbd:, video:): replay at the recorded timestamps (true) or as fast
  /// as possible (false).
  bool realtime = true;
  /// recording: and rgbd: replay the take this many times, frame numbers and times continuing
  /// (soak tests: scripts/soak.sh).
  int loop = 1;
  Layout layout = Layout::kTwoStreams;
  /// Cameras: requested image size in pixels and frame rate in frames/s (0 = device default).
  int width = 0;
  int height = 0;
  double fps = 0.0;
  /// Aravis cameras: exposure in microseconds, gain in dB (negative = leave as is).
  double exposure_us = -1.0;
  double gain_db = -1.0;
  Trigger trigger = Trigger::kFreeRun;
  std::string trigger_line = "Line1";  ///< GenICam TriggerSource for Trigger::kHardware
  /// Camera sources: number of driver buffers per camera.
  int buffers = 4;
  /// Cameras: deliver grey images (CV_8UC1) instead of BGR.
  bool grey = false;
  /// Cameras (aravis:, v4l2:): after a timeout or an error, close the cameras and reopen them
  /// with exponential backoff (capture/reconnecting_source.h) instead of failing.
  bool reconnect = true;
  double reconnect_initial_s = 0.5;  ///< first wait before reopening, seconds (then doubled)
  double reconnect_max_s = 8.0;      ///< longest wait between reopening attempts, seconds
};

/// Counts kept by every source. Unpaired images are never mixed into a pair; they are counted.
struct SourceStats {
  std::int64_t pairs = 0;           ///< frames delivered by Next()
  std::int64_t left_images = 0;     ///< images received from the left stream
  std::int64_t right_images = 0;    ///< images received from the right stream
  std::int64_t unpaired_left = 0;   ///< left images dropped: no right image within max_skew_s
  std::int64_t unpaired_right = 0;  ///< right images dropped
  std::int64_t dropped = 0;         ///< images lost before pairing (driver/transport errors)
  std::int64_t timeouts = 0;        ///< Next() calls that returned kTimeout
  /// Recordings: frames skipped because an image was missing, unreadable or inconsistent.
  std::int64_t skipped_frames = 0;
  std::int64_t reconnects = 0;  ///< reconnecting camera sources: successful reopenings
  double max_skew_s = 0.0;          ///< largest |t_left - t_right| of a delivered pair
  double sum_skew_s = 0.0;          ///< sum of |t_left - t_right| over delivered pairs
  double first_time_s = 0.0;        ///< time_s() of the first delivered pair
  double last_time_s = 0.0;         ///< time_s() of the last delivered pair

  double mean_skew_s() const { return pairs > 0 ? sum_skew_s / static_cast<double>(pairs) : 0.0; }
  /// Pairs per second of source time (0 with fewer than two pairs).
  double source_fps() const;
  /// One line for logs: "pairs=.. unpaired=../.. dropped=.. skew max=..ms".
  std::string BriefReport() const;
};

class StereoSource {
 public:
  virtual ~StereoSource() = default;

  /// Fills `frame` (its image buffers may be reused and overwritten: clone() images you keep
  /// past the next call) and returns kFrame, or says why
  /// not. After kEndOfStream every call returns kEndOfStream. kTimeout: no pair within
  /// `timeout_s`; the source may deliver again later. kError: see error().
  virtual SourceStatus Next(StereoFrame* frame) = 0;

  virtual const SourceStats& stats() const = 0;
  /// The message of the last kError or kTimeout.
  virtual const std::string& error() const = 0;
  /// A human-readable description (scheme, devices, size).
  virtual std::string Describe() const = 0;
  /// Calibration that comes with the source (calibration.yml of a take), if any.
  virtual std::optional<StereoCalibration> calibration() const { return std::nullopt; }
};

/// The URI schemes OpenSource understands, e.g. {"recording", "video", ...}.
const std::vector<std::string>& KnownSchemes();

/// A parsed URI: `scheme:path1,path2?key=value&key=value`.
struct SourceUri {
  std::string scheme;
  std::vector<std::string> paths;
  std::map<std::string, std::string> query;
};
/// @throws SourceError when there is no scheme or the query is malformed.
SourceUri ParseSourceUri(std::string_view uri);

/// Opens a source. Query options of the URI override `options`.
/// @throws SourceError on an unknown scheme (the message lists the known ones), an unknown query
/// key, a missing or non-video device (naming the device and what was tried), or files that
/// cannot be read; pointing::FileError for a malformed frames.csv or calibration.yml.
std::unique_ptr<StereoSource> OpenSource(std::string_view uri, const SourceOptions& options = {});

}  // namespace pointing::capture
