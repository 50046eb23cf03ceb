// aravis: with two of Aravis's own fake cameras: the in-process Fake_1 and the GigE Vision fake
// (arv-fake-gv-camera-0.8, real GVCP/GVSP over loopback), started and stopped by the test.
#include <arv.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "capture/stereo_source.h"
#include "capture/take_writer.h"
#include "dataset/io.h"
#include "support/scratch_dir.h"
#include "test_util.h"

namespace pointing::capture {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;

/// Runs arv-fake-gv-camera-0.8 on 127.0.0.1 for the lifetime of the object. Only one fake GigE
/// camera can listen on 127.0.0.1, so an flock serialises the tests of every build directory.
class FakeGvCamera {
 public:
  FakeGvCamera() {
    // O_CLOEXEC: the camera process must not inherit the lock, or a crashed test would leave
    // an orphan holding it and every later test would wait on it.
    lock_fd_ = ::open("/tmp/pointing-fake-gv-camera.lock", O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (lock_fd_ >= 0) ::flock(lock_fd_, LOCK_EX);
    serial_ = "PT" + std::to_string(::getpid());
    Spawn();
  }
  ~FakeGvCamera() {
    Kill();
    if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the flock
  }

  /// Ends the camera process (a camera unplugged), or starts it again (plugged back in, same
  /// serial number).
  void Kill() {
    if (pid_ > 0) {
      ::kill(pid_, SIGCONT);
      ::kill(pid_, SIGTERM);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
    pid_ = -1;
  }
  void Spawn() {
    std::string exe = ARV_FAKE_GV_CAMERA_EXE;
    std::vector<std::string> args = {exe, "-i", "127.0.0.1", "-s", serial_};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
      // The camera dies with the test process, even when the test crashes.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);
      const int null_fd = ::open("/dev/null", O_WRONLY);
      ::dup2(null_fd, 1);
      ::dup2(null_fd, 2);
      ::execv(exe.c_str(), argv.data());
      ::_exit(127);
    }
  }

  /// Device id as Aravis lists it.
  std::string id() const { return "Aravis-Fake-" + serial_; }
  pid_t pid() const { return pid_; }

  /// Waits until Aravis discovers the camera (true) or the process died / 10 s passed.
  bool WaitDiscovered() const {
    if (pid_ <= 0) return false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (::waitpid(pid_, &status, WNOHANG) == pid_) return false;  // exited: bind failed
      arv_update_device_list();
      for (unsigned i = 0; i < arv_get_n_devices(); ++i) {
        if (id() == arv_get_device_id(i)) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

 private:
  int lock_fd_ = -1;
  pid_t pid_ = -1;
  std::string serial_;
};

bool SameImage(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(AravisSource, AcquiresThirtyStereoFramesFromTwoFakeCameras) {
  FakeGvCamera gv;
  ASSERT_TRUE(gv.WaitDiscovered()) << "arv-fake-gv-camera-0.8 did not come up as " << gv.id();
  std::vector<StereoFrame> frames;
  SourceStats stats;
  {
    SourceOptions options;
    options.timeout_s = 3.0;
    auto source = OpenSource("aravis:Fake_1," + gv.id(), options);
    StereoFrame f;
    for (int i = 0; i < 30; ++i) {
      ASSERT_EQ(source->Next(&f), SourceStatus::kFrame) << source->error();
      ASSERT_EQ(f.left.size(), cv::Size(512, 512));  // Aravis fake cameras are 512x512
      ASSERT_EQ(f.right.size(), f.left.size());
      ASSERT_EQ(f.left.type(), CV_8UC3);
      EXPECT_LE(std::abs(f.left_time_s - f.right_time_s), options.max_skew_s);
      EXPECT_EQ(f.sequence, i);
      if (!frames.empty()) {
        EXPECT_GT(f.time_s(), frames.back().time_s());
      }
      StereoFrame copy = f;
      copy.left = f.left.clone();
      copy.right = f.right.clone();
      frames.push_back(copy);
    }
    stats = source->stats();
  }  // stops both cameras
  EXPECT_EQ(stats.pairs, 30);
  EXPECT_LE(stats.max_skew_s, 0.010);
  // The fakes draw a moving ramp: consecutive frames differ and images are not flat.
  double minv, maxv;
  cv::minMaxLoc(frames[0].left.reshape(1), &minv, &maxv);
  EXPECT_GT(maxv - minv, 100);
  EXPECT_FALSE(SameImage(frames[0].right, frames[1].right));

  // Recorded as a take, recording: gives back exactly these frames.
  const pointing::testing::ScratchDir dir_scratch("take");
  const fs::path dir = dir_scratch.path();
  TakeWriter writer(dir);
  for (const auto& f : frames) ASSERT_TRUE(writer.Write(f));
  writer.Finish(std::nullopt, {{"source", "aravis:Fake_1," + gv.id()}});
  auto replay = OpenSource("recording:" + dir.string() + "?realtime=0");
  StereoFrame r;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    ASSERT_EQ(replay->Next(&r), SourceStatus::kFrame) << replay->error();
    EXPECT_EQ(r.sequence, static_cast<std::int64_t>(i));
    EXPECT_TRUE(SameImage(r.left, frames[i].left)) << "left " << i;
    EXPECT_TRUE(SameImage(r.right, frames[i].right)) << "right " << i;
    EXPECT_EQ(r.time_s(), frames[i].time_s() - frames[0].time_s());
  }
  EXPECT_EQ(replay->Next(&r), SourceStatus::kEndOfStream);
}

TEST(PointingRecord, RecordsTheFakeCamerasIntoATakeThatReplaysFrameExact) {
  FakeGvCamera gv;
  ASSERT_TRUE(gv.WaitDiscovered()) << gv.id();
  const pointing::testing::ScratchDir dir_scratch("record");
  const fs::path dir = dir_scratch.path();
  const fs::path take = dir / "take";
  const auto r =
      RunCommand(std::string(POINTING_RECORD_EXE) + " --json --frames 30 --source aravis:Fake_1," +
                     gv.id() + " --out " + take.string(),
                 dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["frames"], 30);
  EXPECT_EQ(j["pairs"], 30);
  EXPECT_NE(r.err.find("recorded 30 frames"), std::string::npos) << r.err;  // progress line

  const dataset::FrameIndex index = dataset::ReadFrames(take / "frames.csv");
  ASSERT_EQ(index.rows.size(), 30u);
  auto replay = OpenSource("recording:" + take.string() + "?realtime=0");
  StereoFrame f;
  for (const auto& row : index.rows) {
    ASSERT_EQ(replay->Next(&f), SourceStatus::kFrame) << replay->error();
    EXPECT_EQ(f.sequence, row.frame);
    EXPECT_EQ(f.time_s(), row.time_s);
    EXPECT_TRUE(SameImage(f.left, cv::imread((take / row.first).string(), cv::IMREAD_UNCHANGED)));
    EXPECT_TRUE(SameImage(f.right, cv::imread((take / row.second).string(), cv::IMREAD_UNCHANGED)));
    EXPECT_EQ(f.left.size(), cv::Size(512, 512));
  }
  EXPECT_EQ(replay->Next(&f), SourceStatus::kEndOfStream);
  EXPECT_EQ(dataset::ReadTake(take).tracks.size(), 30u);
}

TEST(AravisSource, ACameraThatStopsIsATimeoutNotAHang) {
  FakeGvCamera gv;
  ASSERT_TRUE(gv.WaitDiscovered()) << gv.id();
  SourceOptions options;
  options.timeout_s = 0.5;
  options.reconnect = false;  // the bare source (reconnection: the next test)
  auto source = OpenSource("aravis:Fake_1," + gv.id(), options);
  StereoFrame f;
  ASSERT_EQ(source->Next(&f), SourceStatus::kFrame) << source->error();
  ASSERT_EQ(::kill(gv.pid(), SIGSTOP), 0);                      // the GigE camera stops delivering
  std::this_thread::sleep_for(std::chrono::milliseconds(200));  // let in-flight frames land
  SourceStatus status = SourceStatus::kFrame;
  auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 20 && status == SourceStatus::kFrame; ++i) {
    start = std::chrono::steady_clock::now();
    status = source->Next(&f);
  }
  const double waited =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(status, SourceStatus::kTimeout);
  EXPECT_GE(waited, 0.5 - 1e-3);
  EXPECT_LT(waited, 1.5);
  EXPECT_NE(source->error().find("no complete frame within"), std::string::npos);
  // The stall of one camera is seen in the pairing: Fake_1 keeps delivering, the GigE fake not.
  EXPECT_NE(source->error().find("right camera " + gv.id() + " stalled"), std::string::npos)
      << source->error();
  EXPECT_GE(source->stats().timeouts, 1);
  EXPECT_GT(source->stats().unpaired_left, 0);
  ::kill(gv.pid(), SIGCONT);
}

TEST(AravisSource, ACameraUnpluggedAndPluggedBackIsReopenedWithBackoff) {
  FakeGvCamera gv;
  ASSERT_TRUE(gv.WaitDiscovered()) << gv.id();
  SourceOptions options;
  options.timeout_s = 0.5;
  options.reconnect_initial_s = 0.2;
  options.reconnect_max_s = 1.0;
  auto source = OpenSource("aravis:Fake_1," + gv.id(), options);  // reconnect is the default
  StereoFrame f;
  for (int i = 0; i < 3; ++i) ASSERT_EQ(source->Next(&f), SourceStatus::kFrame) << source->error();
  const std::int64_t last_sequence = f.sequence;
  gv.Kill();  // unplugged
  // While it is away every call returns (no hang) with a timeout saying so.
  int timeouts = 0;
  bool said_lost = false, said_retry = false;
  double longest_call_s = 0;
  const auto away = std::chrono::steady_clock::now();
  // Closing a vanished GigE camera takes Aravis several seconds (GVCP retries); the attempts
  // follow it.
  while (!said_retry && std::chrono::steady_clock::now() - away < std::chrono::seconds(30)) {
    const auto t0 = std::chrono::steady_clock::now();
    const SourceStatus status = source->Next(&f);
    longest_call_s =
        std::max(longest_call_s,
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    if (status == SourceStatus::kFrame) continue;  // frames still in flight
    EXPECT_EQ(status, SourceStatus::kTimeout) << source->error();
    ++timeouts;
    said_lost |= source->error().find("camera lost") != std::string::npos;
    said_retry |= source->error().find("reopening failed") != std::string::npos;
  }
  EXPECT_GE(timeouts, 2);
  EXPECT_TRUE(said_lost);
  EXPECT_TRUE(said_retry);
  // Each call returns within timeout_s (the inner source's wait, then the reconnecting wait).
  EXPECT_LT(longest_call_s, 2 * options.timeout_s + 0.5)
      << "a Next() call while the camera is away";
  gv.Spawn();  // plugged back in
  ASSERT_TRUE(gv.WaitDiscovered()) << gv.id();
  SourceStatus status = SourceStatus::kTimeout;
  const auto back = std::chrono::steady_clock::now();
  while (status != SourceStatus::kFrame &&
         std::chrono::steady_clock::now() - back < std::chrono::seconds(20)) {
    status = source->Next(&f);
  }
  ASSERT_EQ(status, SourceStatus::kFrame) << source->error();
  EXPECT_GT(f.sequence, last_sequence);  // numbering continues
  for (int i = 0; i < 5; ++i) ASSERT_EQ(source->Next(&f), SourceStatus::kFrame) << source->error();
  EXPECT_EQ(source->stats().reconnects, 1);
  EXPECT_GE(source->stats().timeouts, 2);
}

TEST(AravisSource, SoftwareTriggerPacesTheGigECamera) {
  // The GigE fake honours TriggerSource=Software (one frame per TriggerSoftware); Fake_1 keeps
  // free-running at ~25 Hz. Paired at the trigger rate, not at the free-running rate.
  FakeGvCamera gv;
  ASSERT_TRUE(gv.WaitDiscovered()) << gv.id();
  SourceOptions options;
  options.timeout_s = 5.0;
  auto source =
      OpenSource("aravis:Fake_1," + gv.id() + "?trigger=software&fps=10&max_skew_s=0.02", options);
  StereoFrame f;
  for (int i = 0; i < 10; ++i) {
    ASSERT_EQ(source->Next(&f), SourceStatus::kFrame) << source->error();
    EXPECT_LE(std::abs(f.left_time_s - f.right_time_s), 0.02);
  }
  const SourceStats& s = source->stats();
  EXPECT_EQ(s.pairs, 10);
  EXPECT_LE(s.source_fps(), 10.0 * 1.15);
}

TEST(AravisSource, UnknownCameraNamesItAndListsTheDevicesFound) {
  const std::string m = [] {
    try {
      OpenSource("aravis:Fake_1,pointing-no-such-camera");
    } catch (const SourceError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(m.find("pointing-no-such-camera"), std::string::npos) << m;
  EXPECT_NE(m.find("devices found"), std::string::npos) << m;
  EXPECT_THROW(OpenSource("aravis:Fake_1"), SourceError);  // one camera is not a pair
}

}  // namespace
}  // namespace pointing::capture
