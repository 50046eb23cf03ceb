// File sources: recording: and rgbd: (a take's frames.csv), video: (OpenCV VideoCapture).
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <spdlog/spdlog.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "capture/pairing.h"
#include "capture/source_internal.h"
#include "dataset/io.h"

namespace pointing::capture::internal {
namespace {

namespace fs = std::filesystem;

/// recording:TAKE_DIR and rgbd:TAKE_DIR: replays frames.csv at its timestamps.
class TakeSource final : public SourceBase {
 public:
  TakeSource(const fs::path& dir, bool rgbd, const SourceOptions& options)
      : dir_(dir), rgbd_(rgbd), realtime_(options.realtime), loops_(options.loop) {
    const std::string scheme = rgbd ? "rgbd" : "recording";
    if (!fs::is_directory(dir)) {
      throw SourceError(scheme + ":" + dir.string() + ": not a take folder (no such directory)");
    }
    const fs::path csv = dir / "frames.csv";
    if (!fs::exists(csv)) {
      // A dataset root (scene.yml + <subject>/<take>/): point at a take that has images.
      std::string hint;
      if (fs::exists(dir / "scene.yml")) {
        std::error_code ec;
        for (const auto& subject : fs::directory_iterator(dir, ec)) {
          if (!subject.is_directory()) continue;
          for (const auto& take : fs::directory_iterator(subject.path(), ec)) {
            if (fs::exists(take.path() / "frames.csv")) {
              hint =
                  "; this is a dataset, give one take, e.g. " + scheme + ":" + take.path().string();
              break;
            }
          }
          if (!hint.empty()) break;
        }
      }
      throw SourceError(scheme + ":" + dir.string() +
                        ": no frames.csv (a take without images cannot be replayed as a source)" +
                        hint);
    }
    index_ = dataset::ReadFrames(csv);
    if (index_.rgbd != rgbd) {
      throw SourceError(scheme + ":" + dir.string() + ": frames.csv has columns " +
                        (index_.rgbd ? "color,depth (use rgbd:)" : "left,right (use recording:)"));
    }
    if (fs::exists(dir / "calibration.yml"))
      calibration_ = LoadCalibration(dir / "calibration.yml");
  }

  // A frame whose images are missing, unreadable or inconsistent is skipped: counted in
  // stats().skipped_frames, its reason in error() and in a warning (the first 10, then every
  // 100th), and the next frame is delivered.
  SourceStatus Next(StereoFrame* frame) override {
    while (true) {
      if (next_ >= index_.rows.size()) {
        // loop=N: the take again, frames and times continuing after its end.
        if (index_.rows.empty() || ++loop_ >= loops_) break;
        const auto& first = index_.rows.front();
        const auto& last = index_.rows.back();
        const double period_s =
            index_.rows.size() > 1 ? (last.time_s - first.time_s) / (index_.rows.size() - 1) : 0.1;
        time_offset_s_ += last.time_s - first.time_s + period_s;
        frame_offset_ += last.frame - first.frame + 1;
        next_ = 0;
      }
      const dataset::FrameRow& row = index_.rows[next_++];
      std::string why = Load(row, frame);
      if (why.empty()) {
        frame->left_time_s = frame->right_time_s = row.time_s + time_offset_s_;
        frame->sequence = row.frame + frame_offset_;
        if (realtime_) clock_.WaitFor(frame->left_time_s);
        CountPair(*frame);
        return SourceStatus::kFrame;
      }
      error_ = why + " (frame " + std::to_string(row.frame + frame_offset_) + " skipped)";
      ++stats_.skipped_frames;
      if (stats_.skipped_frames <= 10 || stats_.skipped_frames % 100 == 0) {
        spdlog::warn("{} [{} skipped so far]", error_, stats_.skipped_frames);
      }
    }
    return SourceStatus::kEndOfStream;
  }

  // Reads one row's images into `frame`; "" or why not.
  std::string Load(const dataset::FrameRow& row, StereoFrame* frame) {
    const fs::path first = dir_ / row.first;
    const fs::path second = dir_ / row.second;
    cv::Mat& other = rgbd_ ? frame->depth_mm : frame->right;
    if (!ReadImage(first, &frame->left)) return first.string() + ": cannot read image";
    if (!ReadImage(second, &other)) return second.string() + ": cannot read image";
    if (other.size() != frame->left.size()) {
      return second.string() + ": size " + std::to_string(other.cols) + "x" +
             std::to_string(other.rows) + " differs from " + first.string() + " (" +
             std::to_string(frame->left.cols) + "x" + std::to_string(frame->left.rows) + ")";
    }
    if (rgbd_) {
      if (other.type() != CV_16UC1)
        return second.string() + ": depth must be a 16-bit single-channel PNG (millimetres)";
      frame->right.release();
    } else {
      if (other.type() != frame->left.type())
        return second.string() + ": pixel type differs from " + first.string();
      frame->depth_mm.release();
    }
    return "";
  }

  /// Decodes into `image` (reusing the file buffer); false when unreadable.
  bool ReadImage(const fs::path& path, cv::Mat* image) {
    FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) return false;
    std::fseek(f, 0, SEEK_END);
    const long size = std::ftell(f);
    std::fseek(f, 0, SEEK_SET);
    bytes_.resize(size > 0 ? static_cast<std::size_t>(size) : 0);
    const bool ok = size > 0 && std::fread(bytes_.data(), 1, bytes_.size(), f) == bytes_.size();
    std::fclose(f);
    if (!ok) return false;
    // imdecode leaves `image` as it was when the data is not an image it can read (a truncated
    // or corrupt file), so the previous frame's pixels would pass as this frame's: decode into
    // a released Mat (one allocation per image, the price of never delivering a stale image).
    image->release();
    cv::imdecode(bytes_, cv::IMREAD_UNCHANGED, image);
    return !image->empty();
  }

  std::string Describe() const override {
    return std::string(rgbd_ ? "rgbd:" : "recording:") + dir_.string() + " (" +
           std::to_string(index_.rows.size()) + " frames" +
           (loops_ > 1 ? " x " + std::to_string(loops_) : "") + (realtime_ ? ", realtime" : "") +
           ")";
  }
  std::optional<StereoCalibration> calibration() const override { return calibration_; }

 private:
  fs::path dir_;
  bool rgbd_;
  bool realtime_;
  dataset::FrameIndex index_;
  std::size_t next_ = 0;
  int loops_ = 1;  // replays of the take (SourceOptions::loop)
  int loop_ = 0;
  double time_offset_s_ = 0;
  std::int64_t frame_offset_ = 0;
  std::optional<StereoCalibration> calibration_;
  ReplayClock clock_;
  std::vector<uchar> bytes_;
};

/// One video file read by OpenCV; timestamps are frame / fps.
struct VideoStream {
  std::string path;
  cv::VideoCapture capture;
  double fps = 0.0;
  std::int64_t index = 0;

  explicit VideoStream(const std::string& file) : path(file) {
    if (!fs::exists(file)) throw SourceError("video:" + file + ": no such file");
    if (!capture.open(file, cv::CAP_ANY)) {
      throw SourceError("video:" + file + ": OpenCV VideoCapture cannot open it (tried " +
                        "every backend of this OpenCV build)");
    }
    fps = capture.get(cv::CAP_PROP_FPS);
  }
  cv::Size size() const {
    return {static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH)),
            static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT))};
  }
  /// Reads the next frame into `image`; std::nullopt at end of file.
  std::optional<double> Read(cv::Mat* image) {
    if (!capture.read(*image) || image->empty()) return std::nullopt;
    const double t =
        fps > 0 ? static_cast<double>(index) / fps : 1e-3 * capture.get(cv::CAP_PROP_POS_MSEC);
    ++index;
    return t;
  }
};

class VideoSource final : public SourceBase {
 public:
  VideoSource(const SourceUri& uri, const SourceOptions& options)
      : side_by_side_(options.layout == Layout::kSideBySide),
        realtime_(options.realtime),
        pairer_(options.max_skew_s) {
    if (side_by_side_ && uri.paths.size() != 1) {
      throw SourceError("video: layout=side-by-side takes one file, got " +
                        std::to_string(uri.paths.size()));
    }
    if (!side_by_side_ && uri.paths.size() != 2) {
      throw SourceError("video: expected LEFT,RIGHT (two files) or one file with " +
                        std::string("?layout=side-by-side, got ") +
                        std::to_string(uri.paths.size()) + " path(s)");
    }
    for (const auto& path : uri.paths) streams_.push_back(std::make_unique<VideoStream>(path));
    if (!side_by_side_ && streams_[0]->size() != streams_[1]->size()) {
      const cv::Size a = streams_[0]->size(), b = streams_[1]->size();
      throw SourceError("video: left " + streams_[0]->path + " is " + std::to_string(a.width) +
                        "x" + std::to_string(a.height) + " but right " + streams_[1]->path +
                        " is " + std::to_string(b.width) + "x" + std::to_string(b.height));
    }
    if (side_by_side_ && streams_[0]->size().width % 2 != 0) {
      throw SourceError("video:" + streams_[0]->path + ": side-by-side width " +
                        std::to_string(streams_[0]->size().width) + " is odd");
    }
  }

  SourceStatus Next(StereoFrame* frame) override {
    if (ended_) return SourceStatus::kEndOfStream;
    if (side_by_side_) {
      const auto t = streams_[0]->Read(&buffer_);
      if (!t) return End();
      if (!SplitSideBySide(buffer_, &frame->left, &frame->right)) {
        ++stats_.dropped;
        return Fail("video:" + streams_[0]->path + ": side-by-side frame of odd width");
      }
      frame->left_time_s = frame->right_time_s = *t;
      frame->depth_mm.release();
      frame->sequence = stats_.pairs;
      if (realtime_) clock_.WaitFor(*t);
      CountPair(*frame);
      return SourceStatus::kFrame;
    }
    while (true) {
      if (auto pair = pairer_.PopPair()) {
        if (pair->first.image.size() != pair->second.image.size()) {
          ++stats_.dropped;
          return Fail("video: left and right frames differ in size");
        }
        frame->left = std::move(pair->first.image);
        frame->right = std::move(pair->second.image);
        frame->depth_mm.release();
        frame->left_time_s = pair->first.time_s;
        frame->right_time_s = pair->second.time_s;
        frame->sequence = pairer_.stats().pairs - 1;
        SyncStats();
        if (realtime_) clock_.WaitFor(frame->time_s());
        return SourceStatus::kFrame;
      }
      // Read from the stream that is behind (both when equal).
      const bool read_left = pairer_.queued_left() <= pairer_.queued_right();
      VideoStream& stream = *streams_[read_left ? 0 : 1];
      cv::Mat image;
      const auto t = stream.Read(&image);
      if (!t) {
        pairer_.Flush();
        return End();
      }
      if (read_left) {
        pairer_.PushLeft({std::move(image), *t});
      } else {
        pairer_.PushRight({std::move(image), *t});
      }
    }
  }

  std::string Describe() const override {
    std::string d = "video:";
    for (const auto& s : streams_) d += s->path + " ";
    const cv::Size size = streams_[0]->size();
    return d + "(" + std::to_string(side_by_side_ ? size.width / 2 : size.width) + "x" +
           std::to_string(size.height) + (side_by_side_ ? ", side-by-side" : "") + ")";
  }

 private:
  SourceStatus End() {
    ended_ = true;
    SyncStats();
    return SourceStatus::kEndOfStream;
  }
  void SyncStats() {
    if (side_by_side_) return;
    const auto dropped = stats_.dropped;
    const auto timeouts = stats_.timeouts;
    stats_ = pairer_.stats();
    stats_.dropped = dropped;
    stats_.timeouts = timeouts;
  }

  bool side_by_side_;
  bool realtime_;
  bool ended_ = false;
  std::vector<std::unique_ptr<VideoStream>> streams_;
  StreamPairer pairer_;
  cv::Mat buffer_;
  ReplayClock clock_;
};

}  // namespace

std::unique_ptr<StereoSource> OpenRecordingSource(const SourceUri& uri,
                                                  const SourceOptions& options) {
  if (uri.paths.size() != 1) throw SourceError("recording: takes one take folder");
  return std::make_unique<TakeSource>(uri.paths[0], false, options);
}

std::unique_ptr<StereoSource> OpenRgbdSource(const SourceUri& uri, const SourceOptions& options) {
  if (uri.paths.size() != 1) throw SourceError("rgbd: takes one take folder");
  return std::make_unique<TakeSource>(uri.paths[0], true, options);
}

std::unique_ptr<StereoSource> OpenVideoSource(const SourceUri& uri, const SourceOptions& options) {
  return std::make_unique<VideoSource>(uri, options);
}

}  // namespace pointing::capture::internal
