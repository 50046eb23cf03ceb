// aravis:ID1,ID2: two GigE Vision / USB3 Vision cameras through libaravis. Ids are what
// arv-tool-0.8 lists (e.g. "Aravis-Fake-GV01"); ids starting with "Fake_" enable Aravis's
// in-process Fake interface (arv_enable_interface("Fake")).
#include <arv.h>

#include <array>
#include <chrono>
#include <cmath>
#include <thread>

#include <spdlog/spdlog.h>
#include <opencv2/imgproc.hpp>

#include "capture/pairing.h"
#include "capture/source_internal.h"

namespace pointing::capture::internal {
namespace {

/// Takes ownership of a GError and returns its message ("" when none).
std::string TakeError(GError** error) {
  if (*error == nullptr) return "";
  std::string message = (*error)->message ? (*error)->message : "unknown error";
  g_clear_error(error);
  return message;
}

std::string ListDevices() {
  arv_update_device_list();
  std::string out;
  for (unsigned i = 0; i < arv_get_n_devices(); ++i) {
    if (!out.empty()) out += ", ";
    out += arv_get_device_id(i);
  }
  return out.empty() ? "none" : out;
}

/// Converts an Aravis image into BGR (or grey) without keeping a reference to the buffer.
bool ConvertImage(ArvBuffer* buffer, bool grey, cv::Mat* out) {
  size_t size = 0;
  const void* data = arv_buffer_get_image_data(buffer, &size);
  const int w = arv_buffer_get_image_width(buffer);
  const int h = arv_buffer_get_image_height(buffer);
  const ArvPixelFormat format = arv_buffer_get_image_pixel_format(buffer);
  if (data == nullptr || w <= 0 || h <= 0) return false;
  auto* bytes = const_cast<void*>(data);
  int code = -1;  // cvtColor code to BGR; -1 = mono
  int type = CV_8UC1;
  switch (format) {
    case ARV_PIXEL_FORMAT_MONO_8:
      break;
    case ARV_PIXEL_FORMAT_BAYER_RG_8:
      code = cv::COLOR_BayerRG2BGR;  // OpenCV names Bayer patterns by the 2nd row
      break;
    case ARV_PIXEL_FORMAT_BAYER_GR_8:
      code = cv::COLOR_BayerGR2BGR;
      break;
    case ARV_PIXEL_FORMAT_BAYER_BG_8:
      code = cv::COLOR_BayerBG2BGR;
      break;
    case ARV_PIXEL_FORMAT_BAYER_GB_8:
      code = cv::COLOR_BayerGB2BGR;
      break;
    case ARV_PIXEL_FORMAT_RGB_8_PACKED:
      type = CV_8UC3;
      code = cv::COLOR_RGB2BGR;
      break;
    case ARV_PIXEL_FORMAT_BGR_8_PACKED:
      type = CV_8UC3;
      break;
    default:
      return false;
  }
  const std::size_t needed = static_cast<std::size_t>(w) * h * CV_ELEM_SIZE(type);
  if (size < needed) return false;
  const cv::Mat view(h, w, type, bytes);
  if (type == CV_8UC3) {
    if (code >= 0) {
      cv::cvtColor(view, *out, code);
    } else {
      view.copyTo(*out);
    }
    if (grey) cv::cvtColor(*out, *out, cv::COLOR_BGR2GRAY);
  } else if (code >= 0) {
    cv::cvtColor(view, *out, grey ? code + (cv::COLOR_BayerBG2GRAY - cv::COLOR_BayerBG2BGR) : code);
  } else if (grey) {
    view.copyTo(*out);
  } else {
    cv::cvtColor(view, *out, cv::COLOR_GRAY2BGR);
  }
  return true;
}

class AravisCamera {
 public:
  AravisCamera(const std::string& id, const SourceOptions& options) : id_(id), grey_(options.grey) {
    GError* error = nullptr;
    camera_ = arv_camera_new(id.c_str(), &error);
    if (camera_ == nullptr) {
      const std::string why = TakeError(&error);
      throw SourceError("aravis:" + id + ": cannot open camera (" + why +
                        "); devices found: " + ListDevices());
    }
    try {
      Configure(options);
    } catch (...) {
      Close();
      throw;
    }
  }
  ~AravisCamera() { Close(); }
  AravisCamera(const AravisCamera&) = delete;
  AravisCamera& operator=(const AravisCamera&) = delete;

  const std::string& id() const { return id_; }
  cv::Size size() const { return {width_, height_}; }

  void Start() {
    GError* error = nullptr;
    arv_camera_start_acquisition(camera_, &error);
    if (const auto why = TakeError(&error); !why.empty()) {
      throw SourceError("aravis:" + id_ + ": start acquisition: " + why);
    }
    acquiring_ = true;
  }

  /// Triggers one frame (software trigger). Returns false with a message on failure.
  bool SoftwareTrigger(std::string* why) {
    GError* error = nullptr;
    arv_camera_software_trigger(camera_, &error);
    *why = TakeError(&error);
    return why->empty();
  }

  /// Pops one buffer within timeout_us. Returns true with an image, false when none or broken
  /// (broken ones are counted in `dropped`). Times are host receive times (one clock for both
  /// cameras), seconds.
  bool Pop(std::uint64_t timeout_us, cv::Mat* image, double* time_s, std::int64_t* dropped) {
    ArvBuffer* buffer = arv_stream_timeout_pop_buffer(stream_, timeout_us);
    if (buffer == nullptr) return false;
    bool ok = arv_buffer_get_status(buffer) == ARV_BUFFER_STATUS_SUCCESS &&
              arv_buffer_get_payload_type(buffer) == ARV_BUFFER_PAYLOAD_TYPE_IMAGE;
    if (ok) {
      const std::uint64_t frame_id = arv_buffer_get_frame_id(buffer);
      if (have_frame_id_ && frame_id > last_frame_id_ + 1) {
        *dropped += static_cast<std::int64_t>(frame_id - last_frame_id_ - 1);
      }
      have_frame_id_ = true;
      last_frame_id_ = frame_id;
      ok = ConvertImage(buffer, grey_, image);
      if (!ok) unsupported_format_ = true;
      *time_s = 1e-9 * static_cast<double>(arv_buffer_get_system_timestamp(buffer));
    }
    if (!ok) ++*dropped;
    arv_stream_push_buffer(stream_, buffer);
    return ok;
  }
  bool unsupported_format() const { return unsupported_format_; }

 private:
  void Check(GError** error, const std::string& what) {
    if (const auto why = TakeError(error); !why.empty()) {
      throw SourceError("aravis:" + id_ + ": " + what + ": " + why);
    }
  }

  void Configure(const SourceOptions& options) {
    GError* error = nullptr;
    if (options.width > 0 || options.height > 0) {
      gint x, y, w, h;
      arv_camera_get_region(camera_, &x, &y, &w, &h, &error);
      Check(&error, "get region");
      arv_camera_set_region(camera_, 0, 0, options.width > 0 ? options.width : w,
                            options.height > 0 ? options.height : h, &error);
      Check(&error, "set region");
    }
    if (options.exposure_us >= 0) {
      arv_camera_set_exposure_time(camera_, options.exposure_us, &error);
      Check(&error, "set exposure " + std::to_string(options.exposure_us) + " us");
    }
    if (options.gain_db >= 0) {
      arv_camera_set_gain(camera_, options.gain_db, &error);
      Check(&error, "set gain " + std::to_string(options.gain_db) + " dB");
    }
    arv_camera_set_acquisition_mode(camera_, ARV_ACQUISITION_MODE_CONTINUOUS, &error);
    Check(&error, "set continuous acquisition");
    switch (options.trigger) {
      case Trigger::kFreeRun:
        arv_camera_clear_triggers(camera_, &error);
        if (const auto why = TakeError(&error); !why.empty()) {
          spdlog::warn("aravis:{}: cannot clear triggers: {}", id_, why);
        }
        if (options.fps > 0) {
          arv_camera_set_frame_rate(camera_, options.fps, &error);
          Check(&error, "set frame rate " + std::to_string(options.fps));
        }
        break;
      case Trigger::kSoftware:
        if (!arv_camera_is_software_trigger_supported(camera_, &error)) {
          TakeError(&error);
          throw SourceError("aravis:" + id_ + ": the camera has no software trigger");
        }
        arv_camera_set_trigger(camera_, "Software", &error);
        Check(&error, "set software trigger");
        break;
      case Trigger::kHardware:
        arv_camera_set_trigger(camera_, options.trigger_line.c_str(), &error);
        Check(&error, "set hardware trigger on " + options.trigger_line);
        break;
    }
    gint x, y;
    arv_camera_get_region(camera_, &x, &y, &width_, &height_, &error);
    Check(&error, "get region");
    const guint payload = arv_camera_get_payload(camera_, &error);
    Check(&error, "get payload size");
    if (arv_camera_is_gv_device(camera_)) {
      // Linux packet sockets see nothing on the loopback interface (fake GigE cameras, tests):
      // use the standard UDP socket there.
      ArvDevice* device = arv_camera_get_device(camera_);
      GSocketAddress* address = arv_gv_device_get_device_address(ARV_GV_DEVICE(device));
      if (address != nullptr && G_IS_INET_SOCKET_ADDRESS(address) &&
          g_inet_address_get_is_loopback(
              g_inet_socket_address_get_address(G_INET_SOCKET_ADDRESS(address)))) {
        arv_camera_gv_set_stream_options(camera_, ARV_GV_STREAM_OPTION_PACKET_SOCKET_DISABLED);
      }
    }
    stream_ = arv_camera_create_stream(camera_, nullptr, nullptr, &error);
    if (stream_ == nullptr) {
      const std::string why = TakeError(&error);
      throw SourceError("aravis:" + id_ + ": cannot create stream (" + why + ")");
    }
    if (ARV_IS_GV_STREAM(stream_)) {
      // A frame arrives as a burst of ~190 packets (512x512 Mono8); the default 208 KiB socket
      // buffer overflows. Size it to the payload and ask for lost packets again.
      g_object_set(stream_, "socket-buffer", ARV_GV_STREAM_SOCKET_BUFFER_AUTO, "packet-resend",
                   ARV_GV_STREAM_PACKET_RESEND_ALWAYS, nullptr);
    }
    for (int i = 0; i < options.buffers; ++i) {
      arv_stream_push_buffer(stream_, arv_buffer_new_allocate(payload));
    }
    const char* model = arv_camera_get_model_name(camera_, &error);
    TakeError(&error);
    spdlog::info("aravis:{}: {} {}x{}", id_, model ? model : "?", width_, height_);
  }

  void Close() {
    GError* error = nullptr;
    if (acquiring_) {
      arv_camera_stop_acquisition(camera_, &error);
      if (const auto why = TakeError(&error); !why.empty()) {
        spdlog::warn("aravis:{}: stop acquisition: {}", id_, why);
      }
      acquiring_ = false;
    }
    if (stream_) g_clear_object(&stream_);
    if (camera_) g_clear_object(&camera_);
  }

  std::string id_;
  bool grey_;
  ArvCamera* camera_ = nullptr;
  ArvStream* stream_ = nullptr;
  gint width_ = 0, height_ = 0;
  bool acquiring_ = false;
  bool have_frame_id_ = false;
  std::uint64_t last_frame_id_ = 0;
  bool unsupported_format_ = false;
};

class AravisSource final : public SourceBase {
 public:
  AravisSource(const SourceUri& uri, const SourceOptions& options)
      : options_(options), pairer_(options.max_skew_s) {
    if (uri.paths.size() != 2) {
      throw SourceError("aravis: expected two camera ids (aravis:ID1,ID2), got " +
                        std::to_string(uri.paths.size()));
    }
    if (options.layout == Layout::kSideBySide) {
      throw SourceError("aravis: layout=side-by-side is not supported (two cameras)");
    }
    for (const auto& id : uri.paths) {
      if (id.rfind("Fake_", 0) == 0) arv_enable_interface("Fake");
    }
    for (const auto& id : uri.paths)
      cameras_.push_back(std::make_unique<AravisCamera>(id, options));
    if (cameras_[0]->size() != cameras_[1]->size()) {
      const cv::Size a = cameras_[0]->size(), b = cameras_[1]->size();
      throw SourceError("aravis: " + cameras_[0]->id() + " is " + std::to_string(a.width) + "x" +
                        std::to_string(a.height) + " but " + cameras_[1]->id() + " is " +
                        std::to_string(b.width) + "x" + std::to_string(b.height));
    }
    for (auto& camera : cameras_) camera->Start();
    trigger_period_s_ = 1.0 / (options.fps > 0 ? options.fps : 30.0);
  }

  SourceStatus Next(StereoFrame* frame) override {
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(options_.timeout_s));
    // Software trigger: fire both cameras back to back at fps, and again every period until a
    // pair is complete (a trigger sent while a camera was busy is lost, not queued).
    const bool software = options_.trigger == Trigger::kSoftware;
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(trigger_period_s_));
    if (software && triggered_) std::this_thread::sleep_until(next_trigger_);
    while (true) {
      if (auto pair = pairer_.PopPair()) {
        frame->left = std::move(pair->first.image);
        frame->right = std::move(pair->second.image);
        frame->left_time_s = pair->first.time_s;
        frame->right_time_s = pair->second.time_s;
        frame->depth_mm.release();
        frame->sequence = pairer_.stats().pairs - 1;
        SyncStats();
        left_images_at_last_pair_ = stats_.left_images;
        right_images_at_last_pair_ = stats_.right_images;
        return SourceStatus::kFrame;
      }
      if (Clock::now() >= deadline) {
        SyncStats();
        // One camera stalled while the other delivers. "Stalled" is judged on the last half of
        // the wait, not on the images since the last pair: an image still buffered when the
        // camera stopped, popped late and left without a partner, must not hide the stall.
        std::string stalled;
        const std::int64_t got_left = stats_.left_images - left_images_at_last_pair_;
        const std::int64_t got_right = stats_.right_images - right_images_at_last_pair_;
        const auto quiet_since =
            Clock::now() - std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(0.5 * options_.timeout_s));
        const bool left_quiet = last_image_at_[0] < quiet_since;
        const bool right_quiet = last_image_at_[1] < quiet_since;
        if (left_quiet && !right_quiet) stalled = "; left camera " + cameras_[0]->id() + " stalled";
        if (right_quiet && !left_quiet)
          stalled = "; right camera " + cameras_[1]->id() + " stalled";
        return TimedOut("aravis: no complete frame within " + std::to_string(options_.timeout_s) +
                        " s from " + cameras_[0]->id() + "," + cameras_[1]->id() + " (left " +
                        std::to_string(got_left) + " and right " + std::to_string(got_right) +
                        " images since the last pair)" + stalled);
      }
      if (software && (!triggered_ || Clock::now() >= next_trigger_)) {
        next_trigger_ = Clock::now() + period;
        triggered_ = true;
        for (auto& camera : cameras_) {
          std::string why;
          if (!camera->SoftwareTrigger(&why)) {
            return Fail("aravis:" + camera->id() + ": software trigger: " + why);
          }
        }
      }
      for (std::size_t i = 0; i < 2; ++i) {
        // Both cameras in turn, a few ms at a time.
        cv::Mat image;
        double t = 0;
        if (cameras_[i]->Pop(2000, &image, &t, &dropped_)) {
          last_image_at_[i] = Clock::now();
          if (i == 0) {
            pairer_.PushLeft({std::move(image), t});
          } else {
            pairer_.PushRight({std::move(image), t});
          }
        } else if (cameras_[i]->unsupported_format()) {
          return Fail("aravis:" + cameras_[i]->id() +
                      ": unsupported pixel format (use Mono8, Bayer*8, RGB8 or BGR8)");
        }
      }
    }
  }

  std::string Describe() const override {
    const cv::Size s = cameras_[0]->size();
    return "aravis:" + cameras_[0]->id() + "," + cameras_[1]->id() + " (" +
           std::to_string(s.width) + "x" + std::to_string(s.height) + ")";
  }

 private:
  void SyncStats() {
    const auto timeouts = stats_.timeouts;
    stats_ = pairer_.stats();
    stats_.dropped = dropped_;
    stats_.timeouts = timeouts;
  }

  SourceOptions options_;
  std::vector<std::unique_ptr<AravisCamera>> cameras_;
  StreamPairer pairer_;
  std::int64_t dropped_ = 0;
  std::int64_t left_images_at_last_pair_ = 0, right_images_at_last_pair_ = 0;
  // When each camera last delivered an image (steady clock; the start counts as one).
  std::array<std::chrono::steady_clock::time_point, 2> last_image_at_{
      std::chrono::steady_clock::now(), std::chrono::steady_clock::now()};
  double trigger_period_s_ = 1.0 / 30.0;
  bool triggered_ = false;
  std::chrono::steady_clock::time_point next_trigger_;
};

}  // namespace

std::unique_ptr<StereoSource> OpenAravisSource(const SourceUri& uri, const SourceOptions& options) {
  return std::make_unique<AravisSource>(uri, options);
}

}  // namespace pointing::capture::internal
