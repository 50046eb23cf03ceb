// OpenSource and the file sources: recording:, rgbd:, video:, and bad input of every scheme.
#include "capture/stereo_source.h"

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "capture/depth.h"
#include "capture/take_writer.h"
#include "common/check.h"
#include "dataset/io.h"
#include "support/scratch_dir.h"
#include "test_util.h"

#include <nlohmann/json.hpp>

namespace pointing::capture {
namespace {

namespace fs = std::filesystem;
using testing::RunCommand;

/// A BGR image whose pixels encode (frame, side) so a test can check what it got.
cv::Mat Pattern(int frame, int side, cv::Size size = {64, 48}) {
  cv::Mat m(size, CV_8UC3);
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x) {
      m.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uchar>(frame * 7 + x), static_cast<uchar>(y * 3),
                    static_cast<uchar>(side * 100 + frame));
    }
  }
  return m;
}

bool SameImage(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

std::string MessageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(ParseSourceUri, SplitsSchemePathsAndQuery) {
  const SourceUri uri = ParseSourceUri("v4l2:/dev/video0,/dev/video1?width=640&fps=30");
  EXPECT_EQ(uri.scheme, "v4l2");
  ASSERT_EQ(uri.paths.size(), 2u);
  EXPECT_EQ(uri.paths[0], "/dev/video0");
  EXPECT_EQ(uri.paths[1], "/dev/video1");
  EXPECT_EQ(uri.query.at("width"), "640");
  EXPECT_EQ(uri.query.at("fps"), "30");
  EXPECT_THROW(ParseSourceUri("no-scheme"), SourceError);
  EXPECT_THROW(ParseSourceUri("video:a.mp4?layout"), SourceError);
  EXPECT_THROW(ParseSourceUri("video:a.mp4,,b.mp4"), SourceError);
}

TEST(OpenSource, UnknownSchemeListsTheKnownOnes) {
  const std::string m = MessageOf([] { OpenSource("usb:/dev/video0"); });
  EXPECT_NE(m.find("unknown source scheme 'usb'"), std::string::npos) << m;
  for (const auto& scheme : KnownSchemes()) EXPECT_NE(m.find(scheme), std::string::npos) << m;
}

TEST(OpenSource, UnknownQueryKeyIsAnError) {
  const pointing::testing::ScratchDir dir_scratch("take");
  const fs::path dir = dir_scratch.path();
  const std::string m = MessageOf([&] { OpenSource("recording:" + dir.string() + "?speed=2"); });
  EXPECT_NE(m.find("unknown source option 'speed'"), std::string::npos) << m;
  EXPECT_NE(m.find("realtime"), std::string::npos) << m;
}

TEST(OpenSource, MissingV4l2DeviceNamesTheDevice) {
  const std::string m =
      MessageOf([] { OpenSource("v4l2:/dev/pointing-no-such-video9,/dev/video1"); });
  EXPECT_NE(m.find("/dev/pointing-no-such-video9"), std::string::npos) << m;
  EXPECT_NE(m.find("no such device"), std::string::npos) << m;
}

TEST(OpenSource, NonVideoDeviceSaysWhatWasTried) {
  // /dev/null is a character device that answers no V4L2 ioctl.
  const std::string m = MessageOf([] { OpenSource("v4l2:/dev/null?layout=side-by-side"); });
  EXPECT_NE(m.find("/dev/null"), std::string::npos) << m;
  EXPECT_NE(m.find("not a video device"), std::string::npos) << m;
  EXPECT_NE(m.find("VIDIOC_QUERYCAP"), std::string::npos) << m;
  const std::string f = MessageOf([] { OpenSource("v4l2:/etc/hostname?layout=side-by-side"); });
  EXPECT_NE(f.find("not a character device"), std::string::npos) << f;
}

TEST(OpenSource, MissingTakeIsAnError) {
  EXPECT_THROW(OpenSource("recording:/nonexistent/pointing/take"), SourceError);
  const pointing::testing::ScratchDir dir_scratch("empty");
  const fs::path dir = dir_scratch.path();
  const std::string m = MessageOf([&] { OpenSource("recording:" + dir.string()); });
  EXPECT_NE(m.find("frames.csv"), std::string::npos) << m;
  // A dataset root instead of a take: the message points at a take with images.
  const pointing::testing::ScratchDir dataset_scratch("dataset");
  const fs::path dataset = dataset_scratch.path();
  std::ofstream(dataset / "scene.yml") << "format_version: 1\n";
  fs::create_directories(dataset / "s01" / "take01");
  dataset::WriteFrames(dataset / "s01" / "take01" / "frames.csv", dataset::FrameIndex{});
  const std::string d = MessageOf([&] { OpenSource("recording:" + dataset.string()); });
  EXPECT_NE(d.find("give one take, e.g. recording:" + (dataset / "s01" / "take01").string()),
            std::string::npos)
      << d;
}

/// Writes a stereo take of `n` pattern frames at `fps` through TakeWriter.
std::vector<StereoFrame> WriteStereoTake(const fs::path& dir, int n, double fps) {
  TakeWriter writer(dir);
  std::vector<StereoFrame> frames;
  for (int i = 0; i < n; ++i) {
    StereoFrame f;
    f.left = Pattern(i, 0);
    f.right = Pattern(i, 1);
    f.left_time_s = f.right_time_s = 100.0 + i / fps;
    EXPECT_TRUE(writer.Write(f));
    frames.push_back(f);
  }
  writer.Finish(std::nullopt, {{"note", "test"}});
  return frames;
}

TEST(RecordingSource, ReplaysATakeFrameExact) {
  const pointing::testing::ScratchDir dir_scratch("take");
  const fs::path dir = dir_scratch.path();
  const auto written = WriteStereoTake(dir, 12, 30.0);
  auto source = OpenSource("recording:" + dir.string() + "?realtime=0");
  StereoFrame f;
  for (int i = 0; i < 12; ++i) {
    ASSERT_EQ(source->Next(&f), SourceStatus::kFrame) << source->error();
    EXPECT_EQ(f.sequence, i);
    EXPECT_TRUE(SameImage(f.left, written[i].left)) << "frame " << i;
    EXPECT_TRUE(SameImage(f.right, written[i].right)) << "frame " << i;
    // Times are stored relative to the first frame, exactly (shortest round-trip decimal).
    EXPECT_EQ(f.left_time_s, written[i].time_s() - written[0].time_s());
    EXPECT_FALSE(f.rgbd());
  }
  EXPECT_EQ(source->Next(&f), SourceStatus::kEndOfStream);
  EXPECT_EQ(source->Next(&f), SourceStatus::kEndOfStream);
  EXPECT_EQ(source->stats().pairs, 12);
  EXPECT_FALSE(source->calibration().has_value());
  // The take is a valid take of the recording format (tracks.csv with nothing observed).
  const dataset::Take take = dataset::ReadTake(dir);
  ASSERT_EQ(take.tracks.size(), 12u);
  EXPECT_FALSE(take.tracks[3].head.has_value());
  ASSERT_TRUE(take.frames.has_value());
  EXPECT_EQ(take.frames->rows.size(), 12u);
}

TEST(RecordingSource, LoopReplaysTheTakeWithContinuingFramesAndTimes) {
  const pointing::testing::ScratchDir dir_scratch("take_loop");
  const fs::path dir = dir_scratch.path();
  const auto written = WriteStereoTake(dir, 4, 10.0);
  auto source = OpenSource("recording:" + dir.string() + "?realtime=0&loop=3");
  StereoFrame f;
  for (int i = 0; i < 12; ++i) {
    ASSERT_EQ(source->Next(&f), SourceStatus::kFrame) << source->error();
    EXPECT_EQ(f.sequence, i);
    EXPECT_NEAR(f.left_time_s, 0.1 * i, 1e-9);  // 4 frames at 10 fps, then the next lap
    EXPECT_TRUE(SameImage(f.left, written[i % 4].left)) << "frame " << i;
  }
  EXPECT_EQ(source->Next(&f), SourceStatus::kEndOfStream);
  EXPECT_EQ(source->stats().pairs, 12);
  EXPECT_THROW(OpenSource("recording:" + dir.string() + "?loop=0"), SourceError);
}

TEST(RecordingSource, RealtimeReplayFollowsTheTimestamps) {
  const pointing::testing::ScratchDir dir_scratch("take");
  const fs::path dir = dir_scratch.path();
  WriteStereoTake(dir, 6, 20.0);  // 5 intervals of 50 ms
  auto source = OpenSource("recording:" + dir.string());
  StereoFrame f;
  const auto start = std::chrono::steady_clock::now();
  int n = 0;
  while (source->Next(&f) == SourceStatus::kFrame) ++n;
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(n, 6);
  EXPECT_GE(elapsed, 0.25 - 1e-3);  // never faster than recorded
}

TEST(RecordingSource, CarriesTheTakesCalibration) {
  const pointing::testing::ScratchDir dir_scratch("take");
  const fs::path dir = dir_scratch.path();
  TakeWriter writer(dir);
  StereoFrame f;
  f.left = Pattern(0, 0);
  f.right = Pattern(0, 1);
  ASSERT_TRUE(writer.Write(f));
  StereoCalibration c;
  c.image_width = 64;
  c.image_height = 48;
  c.K1 = c.K2 = cv::Matx33d(50, 0, 32, 0, 50, 24, 0, 0, 1);
  c.T = cv::Vec3d(-0.1, 0, 0);
  c.rectified = true;
  writer.Finish(c);
  auto source = OpenSource("recording:" + dir.string() + "?realtime=0");
  ASSERT_TRUE(source->calibration().has_value());
  EXPECT_NEAR(source->calibration()->baseline_m(), 0.1, 1e-12);
  EXPECT_TRUE(source->calibration()->rectified);
}

TEST(RecordingSource, LeftRightSizeMismatchSkipsTheFrameNamingIt) {
  const pointing::testing::ScratchDir dir_scratch("take");
  const fs::path dir = dir_scratch.path();
  fs::create_directories(dir / "left");
  fs::create_directories(dir / "right");
  cv::imwrite((dir / "left/0.png").string(), Pattern(0, 0, {64, 48}));
  cv::imwrite((dir / "right/0.png").string(), Pattern(0, 1, {32, 48}));
  dataset::FrameIndex index;
  index.rows.push_back({0, 0.0, "left/0.png", "right/0.png"});
  dataset::WriteFrames(dir / "frames.csv", index);
  auto source = OpenSource("recording:" + dir.string() + "?realtime=0");
  StereoFrame f;
  EXPECT_EQ(source->Next(&f), SourceStatus::kEndOfStream);  // its only frame skipped
  EXPECT_EQ(source->stats().skipped_frames, 1);
  EXPECT_NE(source->error().find("right/0.png"), std::string::npos) << source->error();
  EXPECT_NE(source->error().find("32x48"), std::string::npos) << source->error();
}

TEST(RecordingSource, MissingOrCorruptFramesAreSkippedAndCounted) {
  // Issue 9: a recording with missing or corrupt frames is replayed without them, each skip
  // counted and its reason (naming the file) in error().
  const pointing::testing::ScratchDir dir_scratch("take_skips");
  const fs::path dir = dir_scratch.path();
  fs::create_directories(dir / "left");
  fs::create_directories(dir / "right");
  const cv::Mat image(48, 64, CV_8UC3, cv::Scalar(10, 20, 30));
  dataset::FrameIndex index;
  for (int k = 0; k < 5; ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "%06d.png", k);
    index.rows.push_back({k, 0.1 * k, std::string("left/") + name, std::string("right/") + name});
    if (k == 1) continue;  // frame 1: no images at all
    ASSERT_TRUE(cv::imwrite((dir / "left" / name).string(), image));
    if (k == 3) {  // frame 3: a truncated PNG on the right
      std::ofstream(dir / "right" / name, std::ios::binary) << "\x89PNG\r\n";
    } else {
      ASSERT_TRUE(cv::imwrite((dir / "right" / name).string(), image));
    }
  }
  dataset::WriteFrames(dir / "frames.csv", index);
  auto source = OpenSource("recording:" + dir.string() + "?realtime=0");
  StereoFrame f;
  std::vector<std::int64_t> delivered;
  std::vector<std::string> reasons;
  SourceStatus status;
  while ((status = source->Next(&f)) == SourceStatus::kFrame) {
    delivered.push_back(f.sequence);
    reasons.push_back(source->error());
  }
  EXPECT_EQ(status, SourceStatus::kEndOfStream);
  EXPECT_EQ(delivered, (std::vector<std::int64_t>{0, 2, 4}));
  EXPECT_EQ(source->stats().skipped_frames, 2);
  EXPECT_EQ(source->stats().pairs, 3);
  EXPECT_NE(reasons[1].find("left/000001.png"), std::string::npos) << reasons[1];
  EXPECT_NE(reasons[2].find("right/000003.png"), std::string::npos) << reasons[2];
  EXPECT_NE(source->stats().BriefReport().find("skipped=2"), std::string::npos);
}

TEST(RgbdSource, ReplaysColourAndDepth) {
  const pointing::testing::ScratchDir dir_scratch("take");
  const fs::path dir = dir_scratch.path();
  TakeWriter writer(dir);
  std::vector<cv::Mat> depths;
  for (int i = 0; i < 4; ++i) {
    StereoFrame f;
    f.left = Pattern(i, 0);
    f.depth_mm = cv::Mat(48, 64, CV_16UC1, cv::Scalar(1000 + 250 * i));
    f.depth_mm.at<std::uint16_t>(5, 7) = 0;  // a hole
    f.left_time_s = f.right_time_s = i / 15.0;
    ASSERT_TRUE(writer.Write(f));
    depths.push_back(f.depth_mm.clone());
  }
  writer.Finish(std::nullopt);
  EXPECT_TRUE(dataset::ReadFrames(dir / "frames.csv").rgbd);

  auto source = OpenSource("rgbd:" + dir.string() + "?realtime=0");
  StereoFrame f;
  cv::Mat depth_m;
  for (int i = 0; i < 4; ++i) {
    ASSERT_EQ(source->Next(&f), SourceStatus::kFrame) << source->error();
    ASSERT_TRUE(f.rgbd());
    EXPECT_TRUE(f.right.empty());
    EXPECT_TRUE(SameImage(f.left, Pattern(i, 0)));
    EXPECT_TRUE(SameImage(f.depth_mm, depths[i]));
    DepthMmToMetres(f.depth_mm, &depth_m);
    EXPECT_FLOAT_EQ(depth_m.at<float>(0, 0), 1.0f + 0.25f * i);
    EXPECT_TRUE(std::isnan(depth_m.at<float>(5, 7)));
    EXPECT_NEAR(FiniteDensity(depth_m), 1.0 - 1.0 / (64 * 48), 1e-12);
  }
  EXPECT_EQ(source->Next(&f), SourceStatus::kEndOfStream);
  // The wrong scheme for the take says which one to use.
  const std::string m = [&] {
    try {
      OpenSource("recording:" + dir.string());
    } catch (const SourceError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(m.find("use rgbd:"), std::string::npos) << m;
}

/// Grey level of frame i in the video tests (far apart, so MJPEG loss cannot blur the ids).
int Level(int i, int side) { return side == 0 ? 20 + 10 * i : 230 - 10 * i; }

void WriteVideo(const fs::path& file, cv::Size size, int frames,
                const std::function<cv::Mat(int)>& make) {
  cv::VideoWriter writer(file.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0, size);
  ASSERT_TRUE(writer.isOpened()) << file;
  for (int i = 0; i < frames; ++i) writer.write(make(i));
}

TEST(VideoSource, PairsTwoVideosFrameByFrame) {
  const pointing::testing::ScratchDir dir_scratch("video");
  const fs::path dir = dir_scratch.path();
  const cv::Size size(96, 64);
  WriteVideo(dir / "left.avi", size, 15,
             [&](int i) { return cv::Mat(size, CV_8UC3, cv::Scalar::all(Level(i, 0))); });
  WriteVideo(dir / "right.avi", size, 15,
             [&](int i) { return cv::Mat(size, CV_8UC3, cv::Scalar::all(Level(i, 1))); });
  auto source = OpenSource("video:" + (dir / "left.avi").string() + "," +
                           (dir / "right.avi").string() + "?realtime=0");
  StereoFrame f;
  for (int i = 0; i < 15; ++i) {
    ASSERT_EQ(source->Next(&f), SourceStatus::kFrame) << source->error();
    ASSERT_EQ(f.left.size(), size);
    EXPECT_NEAR(cv::mean(f.left)[0], Level(i, 0), 3.0) << "frame " << i;
    EXPECT_NEAR(cv::mean(f.right)[0], Level(i, 1), 3.0) << "frame " << i;
    EXPECT_NEAR(f.left_time_s, i / 25.0, 1e-9);
    EXPECT_EQ(f.left_time_s, f.right_time_s);
    EXPECT_EQ(f.sequence, i);
  }
  EXPECT_EQ(source->Next(&f), SourceStatus::kEndOfStream);
  EXPECT_EQ(source->stats().pairs, 15);
  EXPECT_EQ(source->stats().unpaired_left + source->stats().unpaired_right, 0);
}

TEST(VideoSource, CountsFramesOfTheLongerVideoAsUnpaired) {
  const pointing::testing::ScratchDir dir_scratch("video");
  const fs::path dir = dir_scratch.path();
  const cv::Size size(96, 64);
  WriteVideo(dir / "left.avi", size, 12,
             [&](int i) { return cv::Mat(size, CV_8UC3, cv::Scalar::all(Level(i, 0))); });
  WriteVideo(dir / "right.avi", size, 9,
             [&](int i) { return cv::Mat(size, CV_8UC3, cv::Scalar::all(Level(i, 1))); });
  auto source = OpenSource("video:" + (dir / "left.avi").string() + "," +
                           (dir / "right.avi").string() + "?realtime=0");
  StereoFrame f;
  int n = 0;
  while (source->Next(&f) == SourceStatus::kFrame) ++n;
  EXPECT_EQ(n, 9);
  EXPECT_EQ(source->stats().pairs, 9);
  EXPECT_GE(source->stats().unpaired_left, 1);  // at least the image read when right ended
}

TEST(VideoSource, SplitsASideBySideVideo) {
  const pointing::testing::ScratchDir dir_scratch("video");
  const fs::path dir = dir_scratch.path();
  const cv::Size size(2 * 80, 60);
  WriteVideo(dir / "sbs.avi", size, 8, [&](int i) {
    cv::Mat m(size, CV_8UC3);
    m(cv::Rect(0, 0, 80, 60)).setTo(cv::Scalar::all(Level(i, 0)));
    m(cv::Rect(80, 0, 80, 60)).setTo(cv::Scalar::all(Level(i, 1)));
    return m;
  });
  auto source =
      OpenSource("video:" + (dir / "sbs.avi").string() + "?layout=side-by-side&realtime=0");
  StereoFrame f;
  for (int i = 0; i < 8; ++i) {
    ASSERT_EQ(source->Next(&f), SourceStatus::kFrame) << source->error();
    EXPECT_EQ(f.left.size(), cv::Size(80, 60));
    EXPECT_EQ(f.right.size(), cv::Size(80, 60));
    // Centre regions, away from the JPEG blocks that straddle the seam.
    EXPECT_NEAR(cv::mean(f.left(cv::Rect(8, 8, 56, 44)))[0], Level(i, 0), 3.0);
    EXPECT_NEAR(cv::mean(f.right(cv::Rect(16, 8, 56, 44)))[0], Level(i, 1), 3.0);
  }
  EXPECT_EQ(source->Next(&f), SourceStatus::kEndOfStream);
}

TEST(VideoSource, DifferentSizesAreAnError) {
  const pointing::testing::ScratchDir dir_scratch("video");
  const fs::path dir = dir_scratch.path();
  WriteVideo(dir / "left.avi", {96, 64}, 3,
             [](int) { return cv::Mat(64, 96, CV_8UC3, cv::Scalar::all(9)); });
  WriteVideo(dir / "right.avi", {48, 32}, 3,
             [](int) { return cv::Mat(32, 48, CV_8UC3, cv::Scalar::all(9)); });
  const std::string m = MessageOf([&] {
    OpenSource("video:" + (dir / "left.avi").string() + "," + (dir / "right.avi").string());
  });
  EXPECT_NE(m.find("96x64"), std::string::npos) << m;
  EXPECT_NE(m.find("48x32"), std::string::npos) << m;
  EXPECT_THROW(
      OpenSource("video:" + (dir / "missing.avi").string() + "," + (dir / "right.avi").string()),
      SourceError);
}

TEST(Tools, BadInputExitsTwoWithOneLine) {
  const pointing::testing::ScratchDir dir_scratch("cli");
  const fs::path dir = dir_scratch.path();
  const auto unknown =
      RunCommand(std::string(POINTING_REPLAY_EXE) + " --source usb:/dev/video0", dir);
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("known: recording, video, v4l2, aravis, rgbd"), std::string::npos)
      << unknown.err;
  EXPECT_EQ(std::count(unknown.err.begin(), unknown.err.end(), '\n'), 1) << unknown.err;
  EXPECT_TRUE(unknown.out.empty());

  const auto device = RunCommand(std::string(POINTING_RECORD_EXE) +
                                     " --source v4l2:/dev/pointing-none,/dev/video1 --out " +
                                     (dir / "take").string() + " --frames 3",
                                 dir);
  EXPECT_EQ(device.exit_code, 2);
  EXPECT_NE(device.err.find("/dev/pointing-none"), std::string::npos) << device.err;

  std::ofstream(dir / "bad.yml") << "%YAML:1.0\n---\nimage_width: 640\n";
  const auto calib =
      RunCommand(std::string(POINTING_REPLAY_EXE) + " --source recording:" + dir.string() +
                     " --calibration " + (dir / "bad.yml").string(),
                 dir);
  EXPECT_EQ(calib.exit_code, 2);
  EXPECT_NE(calib.err.find("bad.yml"), std::string::npos) << calib.err;

  // Before 2026-12-21 a negative --frames replayed the whole source.
  const auto frames = RunCommand(std::string(POINTING_REPLAY_EXE) + " --frames -2", dir);
  EXPECT_EQ(frames.exit_code, 2);
  EXPECT_NE(frames.err.find("--frames must be >= 0"), std::string::npos) << frames.err;
  EXPECT_TRUE(frames.out.empty());
}

TEST(Tools, ReplayPrintsStatisticsOfATake) {
  const pointing::testing::ScratchDir dir_scratch("cli");
  const fs::path dir = dir_scratch.path();
  const fs::path take = dir / "take";
  WriteStereoTake(take, 10, 30.0);
  const auto r = RunCommand(std::string(POINTING_REPLAY_EXE) +
                                " --json --depth bm --source recording:" + take.string() +
                                "?realtime=0 --calibration " + (dir / "calib.yml").string(),
                            dir);
  // No calibration file yet: exit 2 naming it. Then with one.
  EXPECT_EQ(r.exit_code, 2);
  StereoCalibration c;
  c.image_width = 64;
  c.image_height = 48;
  c.K1 = c.K2 = cv::Matx33d(50, 0, 32, 0, 50, 24, 0, 0, 1);
  c.T = cv::Vec3d(-0.1, 0, 0);
  c.rectified = true;
  SaveCalibration(dir / "calib.yml", c);
  const auto ok =
      RunCommand(std::string(POINTING_REPLAY_EXE) +
                     " --json --depth bm --num-disparities 16 --source recording:" + take.string() +
                     "?realtime=0 --calibration " + (dir / "calib.yml").string(),
                 dir);
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  const auto j = nlohmann::json::parse(ok.out);
  EXPECT_EQ(j["frames"], 10);
  EXPECT_EQ(j["pairs"], 10);
  EXPECT_EQ(j["dropped"], 0);
  EXPECT_EQ(j["depth_frames"], 10);
  EXPECT_NEAR(j["source_fps"].get<double>(), 30.0, 1e-6);
  EXPECT_TRUE(j["depth_density"].is_number());
}

}  // namespace
}  // namespace pointing::capture
