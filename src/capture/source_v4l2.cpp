// v4l2:/dev/videoA,/dev/videoB and v4l2:/dev/videoA?layout=side-by-side: V4L2 mmap streaming
// through libv4l2, which converts the camera's format (YUYV, MJPEG, ...) to BGR24 or GREY.
#include <fcntl.h>
#include <libv4l2.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

#include <spdlog/spdlog.h>

#include "capture/pairing.h"
#include "capture/source_internal.h"

namespace pointing::capture::internal {
namespace {

std::string Errno() { return std::strerror(errno); }

int Ioctl(int fd, unsigned long request, void* arg) {
  int r;
  do {
    r = v4l2_ioctl(fd, request, arg);
  } while (r == -1 && errno == EINTR);
  return r;
}

std::string FourCc(std::uint32_t f) {
  std::string s(4, ' ');
  for (int i = 0; i < 4; ++i) s[i] = static_cast<char>((f >> (8 * i)) & 0xff);
  return s;
}

/// One V4L2 capture device streaming into mmap buffers.
class V4l2Device {
 public:
  V4l2Device(const std::string& path, const SourceOptions& options) : path_(path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
      throw SourceError("v4l2:" + path + ": no such device (stat: " + Errno() + ")");
    }
    if (!S_ISCHR(st.st_mode)) {
      throw SourceError("v4l2:" + path + ": not a video device (not a character device)");
    }
    const int raw = ::open(path.c_str(), O_RDWR | O_NONBLOCK);
    if (raw < 0) throw SourceError("v4l2:" + path + ": cannot open (open: " + Errno() + ")");
    // Ask the driver itself first: libv4l2 would print its own complaint for non-V4L2 devices.
    v4l2_capability cap{};
    if (::ioctl(raw, VIDIOC_QUERYCAP, &cap) != 0) {
      const std::string why = Errno();
      ::close(raw);
      throw SourceError("v4l2:" + path + ": not a video device (VIDIOC_QUERYCAP: " + why + ")");
    }
    fd_ = v4l2_fd_open(raw, 0);
    if (fd_ < 0) {
      const std::string why = Errno();
      ::close(raw);
      throw SourceError("v4l2:" + path + ": libv4l2 cannot take the device (v4l2_fd_open: " + why +
                        ")");
    }
    try {
      Configure(options);
    } catch (...) {
      Close();
      throw;
    }
  }
  ~V4l2Device() { Close(); }
  V4l2Device(const V4l2Device&) = delete;
  V4l2Device& operator=(const V4l2Device&) = delete;

  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  cv::Size size() const { return {width_, height_}; }

  /// Dequeues one filled buffer into `image`; false when none is ready (EAGAIN) or it was
  /// broken (then `dropped` counts it). Timestamps are the driver's (CLOCK_MONOTONIC).
  bool Dequeue(cv::Mat* image, double* time_s, std::int64_t* dropped) {
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    if (Ioctl(fd_, VIDIOC_DQBUF, &buf) != 0) return false;
    bool ok = (buf.flags & V4L2_BUF_FLAG_ERROR) == 0 && buf.index < buffers_.size();
    if (have_sequence_ && buf.sequence > last_sequence_ + 1) {
      *dropped += buf.sequence - last_sequence_ - 1;  // frames the driver lost
    }
    have_sequence_ = true;
    last_sequence_ = buf.sequence;
    if (ok) {
      const int type = channels_ == 3 ? CV_8UC3 : CV_8UC1;
      const cv::Mat view(height_, width_, type, buffers_[buf.index].start, bytes_per_line_);
      view.copyTo(*image);
      *time_s = static_cast<double>(buf.timestamp.tv_sec) + 1e-6 * buf.timestamp.tv_usec;
    } else {
      ++*dropped;
    }
    if (Ioctl(fd_, VIDIOC_QBUF, &buf) != 0) {
      spdlog::warn("v4l2:{}: VIDIOC_QBUF failed: {}", path_, Errno());
    }
    return ok;
  }

 private:
  struct Buffer {
    void* start = nullptr;
    std::size_t length = 0;
  };

  void Configure(const SourceOptions& options) {
    v4l2_capability cap{};
    if (Ioctl(fd_, VIDIOC_QUERYCAP, &cap) != 0) {
      throw SourceError("v4l2:" + path_ + ": not a video device (VIDIOC_QUERYCAP: " + Errno() +
                        ")");
    }
    const std::uint32_t caps =
        (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
    if (!(caps & V4L2_CAP_VIDEO_CAPTURE)) {
      throw SourceError("v4l2:" + path_ + ": " + reinterpret_cast<const char*>(cap.card) +
                        " is not a video capture device (V4L2_CAP_VIDEO_CAPTURE missing)");
    }
    if (!(caps & V4L2_CAP_STREAMING)) {
      throw SourceError("v4l2:" + path_ + ": no mmap streaming (V4L2_CAP_STREAMING missing)");
    }
    v4l2_format fmt{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (Ioctl(fd_, VIDIOC_G_FMT, &fmt) != 0) {
      throw SourceError("v4l2:" + path_ + ": VIDIOC_G_FMT: " + Errno());
    }
    if (options.width > 0) fmt.fmt.pix.width = options.width;
    if (options.height > 0) fmt.fmt.pix.height = options.height;
    const std::uint32_t wanted = options.grey ? V4L2_PIX_FMT_GREY : V4L2_PIX_FMT_BGR24;
    fmt.fmt.pix.pixelformat = wanted;
    fmt.fmt.pix.field = V4L2_FIELD_ANY;
    if (Ioctl(fd_, VIDIOC_S_FMT, &fmt) != 0) {
      throw SourceError("v4l2:" + path_ + ": VIDIOC_S_FMT " + FourCc(wanted) + ": " + Errno());
    }
    if (fmt.fmt.pix.pixelformat != wanted) {
      throw SourceError("v4l2:" + path_ + ": libv4l2 cannot deliver " + FourCc(wanted) +
                        " (device offers " + FourCc(fmt.fmt.pix.pixelformat) + ")");
    }
    width_ = static_cast<int>(fmt.fmt.pix.width);
    height_ = static_cast<int>(fmt.fmt.pix.height);
    channels_ = options.grey ? 1 : 3;
    bytes_per_line_ = fmt.fmt.pix.bytesperline ? fmt.fmt.pix.bytesperline
                                               : static_cast<std::size_t>(width_) * channels_;
    if ((options.width > 0 && width_ != options.width) ||
        (options.height > 0 && height_ != options.height)) {
      spdlog::warn("v4l2:{}: asked for {}x{}, the driver gives {}x{}", path_, options.width,
                   options.height, width_, height_);
    }
    if (options.fps > 0) {
      v4l2_streamparm parm{};
      parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      parm.parm.capture.timeperframe.numerator = 1000;
      parm.parm.capture.timeperframe.denominator =
          static_cast<std::uint32_t>(std::lround(options.fps * 1000.0));
      if (Ioctl(fd_, VIDIOC_S_PARM, &parm) != 0) {
        spdlog::warn("v4l2:{}: cannot set {} frames/s: {}", path_, options.fps, Errno());
      }
    }
    v4l2_requestbuffers req{};
    req.count = static_cast<std::uint32_t>(options.buffers);
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    if (Ioctl(fd_, VIDIOC_REQBUFS, &req) != 0 || req.count < 2) {
      throw SourceError("v4l2:" + path_ + ": VIDIOC_REQBUFS (mmap): " + Errno());
    }
    buffers_.resize(req.count);
    for (std::uint32_t i = 0; i < req.count; ++i) {
      v4l2_buffer buf{};
      buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      buf.memory = V4L2_MEMORY_MMAP;
      buf.index = i;
      if (Ioctl(fd_, VIDIOC_QUERYBUF, &buf) != 0) {
        throw SourceError("v4l2:" + path_ + ": VIDIOC_QUERYBUF: " + Errno());
      }
      void* start =
          v4l2_mmap(nullptr, buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, buf.m.offset);
      if (start == MAP_FAILED) throw SourceError("v4l2:" + path_ + ": v4l2_mmap: " + Errno());
      buffers_[i] = {start, buf.length};
      if (Ioctl(fd_, VIDIOC_QBUF, &buf) != 0) {
        throw SourceError("v4l2:" + path_ + ": VIDIOC_QBUF: " + Errno());
      }
    }
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (Ioctl(fd_, VIDIOC_STREAMON, &type) != 0) {
      throw SourceError("v4l2:" + path_ + ": VIDIOC_STREAMON: " + Errno());
    }
    streaming_ = true;
    spdlog::info("v4l2:{}: {} streaming {}x{} {}", path_, reinterpret_cast<const char*>(cap.card),
                 width_, height_, FourCc(wanted));
  }

  void Close() {
    if (fd_ < 0) return;
    if (streaming_) {
      v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      Ioctl(fd_, VIDIOC_STREAMOFF, &type);
      streaming_ = false;
    }
    for (auto& b : buffers_) {
      if (b.start) v4l2_munmap(b.start, b.length);
    }
    buffers_.clear();
    v4l2_close(fd_);
    fd_ = -1;
  }

  std::string path_;
  int fd_ = -1;
  int width_ = 0, height_ = 0, channels_ = 3;
  std::size_t bytes_per_line_ = 0;
  std::vector<Buffer> buffers_;
  bool streaming_ = false;
  bool have_sequence_ = false;
  std::uint32_t last_sequence_ = 0;
};

class V4l2Source final : public SourceBase {
 public:
  V4l2Source(const SourceUri& uri, const SourceOptions& options)
      : side_by_side_(options.layout == Layout::kSideBySide),
        timeout_s_(options.timeout_s),
        pairer_(options.max_skew_s) {
    if (side_by_side_ && uri.paths.size() != 1) {
      throw SourceError("v4l2: layout=side-by-side takes one device");
    }
    if (!side_by_side_ && uri.paths.size() != 2) {
      throw SourceError("v4l2: expected /dev/videoA,/dev/videoB or one device with " +
                        std::string("?layout=side-by-side, got ") +
                        std::to_string(uri.paths.size()));
    }
    for (const auto& path : uri.paths)
      devices_.push_back(std::make_unique<V4l2Device>(path, options));
    if (!side_by_side_ && devices_[0]->size() != devices_[1]->size()) {
      throw SourceError("v4l2: " + devices_[0]->path() + " delivers " +
                        std::to_string(devices_[0]->size().width) + "x" +
                        std::to_string(devices_[0]->size().height) + " but " + devices_[1]->path() +
                        " delivers " + std::to_string(devices_[1]->size().width) + "x" +
                        std::to_string(devices_[1]->size().height));
    }
    if (side_by_side_ && devices_[0]->size().width % 2 != 0) {
      throw SourceError("v4l2:" + devices_[0]->path() + ": side-by-side width is odd");
    }
  }

  SourceStatus Next(StereoFrame* frame) override {
    using Clock = std::chrono::steady_clock;
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                             std::chrono::duration<double>(timeout_s_));
    while (true) {
      if (!side_by_side_) {
        if (auto pair = pairer_.PopPair()) {
          frame->left = std::move(pair->first.image);
          frame->right = std::move(pair->second.image);
          frame->left_time_s = pair->first.time_s;
          frame->right_time_s = pair->second.time_s;
          frame->depth_mm.release();
          frame->sequence = pairer_.stats().pairs - 1;
          SyncStats();
          return SourceStatus::kFrame;
        }
      }
      const auto left_ms =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left_ms <= 0) {
        SyncStats();
        return TimedOut("v4l2: no complete frame within " + std::to_string(timeout_s_) +
                        " s from " + Devices());
      }
      pollfd fds[2];
      for (std::size_t i = 0; i < devices_.size(); ++i) fds[i] = {devices_[i]->fd(), POLLIN, 0};
      const int r = ::poll(fds, devices_.size(), static_cast<int>(left_ms));
      if (r < 0 && errno != EINTR) return Fail("v4l2: poll: " + Errno());
      for (std::size_t i = 0; i < devices_.size(); ++i) {
        if (fds[i].revents & (POLLERR | POLLHUP | POLLNVAL)) {
          return Fail("v4l2:" + devices_[i]->path() + ": device error (unplugged?)");
        }
        if (!(fds[i].revents & POLLIN)) continue;
        double t = 0.0;
        if (side_by_side_) {
          if (devices_[0]->Dequeue(&buffer_, &t, &stats_.dropped)) {
            SplitSideBySide(buffer_, &frame->left, &frame->right);
            frame->left_time_s = frame->right_time_s = t;
            frame->depth_mm.release();
            frame->sequence = stats_.pairs;
            CountPair(*frame);
            return SourceStatus::kFrame;
          }
        } else {
          cv::Mat image;
          if (devices_[i]->Dequeue(&image, &t, &dropped_)) {
            if (i == 0) {
              pairer_.PushLeft({std::move(image), t});
            } else {
              pairer_.PushRight({std::move(image), t});
            }
          }
        }
      }
    }
  }

  std::string Describe() const override {
    const cv::Size s = devices_[0]->size();
    return "v4l2:" + Devices() + " (" + std::to_string(side_by_side_ ? s.width / 2 : s.width) +
           "x" + std::to_string(s.height) + (side_by_side_ ? ", side-by-side" : "") + ")";
  }

 private:
  std::string Devices() const {
    std::string d;
    for (const auto& dev : devices_) d += (d.empty() ? "" : ",") + dev->path();
    return d;
  }
  void SyncStats() {
    if (side_by_side_) return;
    const auto timeouts = stats_.timeouts;
    stats_ = pairer_.stats();
    stats_.dropped = dropped_;
    stats_.timeouts = timeouts;
  }

  bool side_by_side_;
  double timeout_s_;
  std::vector<std::unique_ptr<V4l2Device>> devices_;
  StreamPairer pairer_;
  std::int64_t dropped_ = 0;
  cv::Mat buffer_;
};

}  // namespace

std::unique_ptr<StereoSource> OpenV4l2Source(const SourceUri& uri, const SourceOptions& options) {
  return std::make_unique<V4l2Source>(uri, options);
}

}  // namespace pointing::capture::internal
