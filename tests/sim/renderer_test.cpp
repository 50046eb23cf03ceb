// Renderer: the truth projects onto the rendered parts, Haar finds the rendered face at 640x480,
// stereo geometry is exact, and rendered takes pass the format reader.
#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "capture/calibration.h"
#include "dataset/io.h"
#include "sim/renderer.h"
#include "sim/simulator.h"
#include "support/scratch_dir.h"

namespace pointing::sim {
namespace {

namespace fs = std::filesystem;

// Fraction of pixels within radius_px of uv that carry `value` in the mask.
double MaskHitRatio(const cv::Mat& mask, const Eigen::Vector2d& uv, int radius_px,
                    std::uint8_t value) {
  int hits = 0, total = 0;
  for (int dv = -radius_px; dv <= radius_px; ++dv) {
    for (int du = -radius_px; du <= radius_px; ++du) {
      const int u = static_cast<int>(std::lround(uv.x())) + du,
                v = static_cast<int>(std::lround(uv.y())) + dv;
      if (u < 0 || v < 0 || u >= mask.cols || v >= mask.rows) continue;
      ++total;
      hits += mask.at<std::uint8_t>(v, u) == value;
    }
  }
  return total == 0 ? 0.0 : static_cast<double>(hits) / total;
}

TEST(Renderer, TruthProjectsOntoTheRenderedHeadAndHands) {
  const World world = MakeDefaultWorld();
  const StereoCameraModel camera = StereoCameraModel::ForResolution(320, 240);
  const auto subjects = MakeSubjects(2, 2);  // small: the sanitizer build runs it too
  int face_checked = 0, hand_checked = 0;
  for (const Subject& subject : subjects) {
    const TakeScript script = MakeCascadeTake(world, subject, "t", 4, 100 + subject.index);
    Renderer renderer(world, camera, RenderOptions{}, 3);
    renderer.SetSubject(subject);
    RenderedFrame frame;
    for (double t = 0; t < script.duration_s; t += 1.0) {
      const BodyPose pose = EvaluatePose(script, t);
      renderer.Render(pose, &frame);
      ASSERT_EQ(frame.left.size(), cv::Size(320, 240));
      ASSERT_EQ(frame.left.type(), CV_8UC3);
      // The face point (on the face surface) lands on face pixels unless a hand covers it.
      const Eigen::Vector2d face_uv = camera.Project(pose.face);
      if (camera.InImage(face_uv, 3)) {
        const double face_ratio = MaskHitRatio(frame.mask, face_uv, 0, kMaskFace);
        const double hand_ratio = MaskHitRatio(frame.mask, face_uv, 0, kMaskLeftHand) +
                                  MaskHitRatio(frame.mask, face_uv, 0, kMaskRightHand);
        EXPECT_EQ(face_ratio + hand_ratio, 1.0) << subject.id << " t=" << t;
        ++face_checked;
      }
      // Each hand centroid clearly in front of the body lands on hand pixels (either hand's:
      // clasped hands cover each other).
      for (const auto& [arm, value] :
           {std::pair{&pose.left, kMaskLeftHand}, std::pair{&pose.right, kMaskRightHand}}) {
        const Eigen::Vector2d uv = camera.Project(arm->hand);
        if (!camera.InImage(uv, 3)) continue;
        const bool in_front =
            arm->hand.z() < pose.chest.z() - 0.15;  // clearly in front of the torso
        if (!in_front) continue;
        const double ratio = MaskHitRatio(frame.mask, uv, 1, value) +
                             MaskHitRatio(frame.mask, uv, 1,
                                          value == kMaskLeftHand ? kMaskRightHand : kMaskLeftHand);
        EXPECT_GT(ratio, 0.5) << subject.id << " t=" << t << " uv " << uv.transpose();
        if (ratio <= 0.5) {
          cv::imwrite((fs::temp_directory_path() /
                       ("mask_miss_" + subject.id + "_" + std::to_string(t) + ".png"))
                          .string(),
                      frame.mask * 50);
          cv::imwrite((fs::temp_directory_path() /
                       ("img_miss_" + subject.id + "_" + std::to_string(t) + ".png"))
                          .string(),
                      frame.left);
        }
        ++hand_checked;
      }
    }
  }
  EXPECT_GT(face_checked, 20);
  EXPECT_GT(hand_checked, 4);
}

TEST(Renderer, HaarFindsTheFrontalFaceAt640x480UpTo3m) {
  cv::CascadeClassifier cascade;
  ASSERT_TRUE(cascade.load("/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml"));
  const World world = MakeDefaultWorld();
  const StereoCameraModel camera = StereoCameraModel::ForResolution(640, 480);
  const auto subjects = MakeSubjects(12, 1);
  int found = 0, tried = 0;
  std::unique_ptr<Renderer> renderer;
  for (const Subject& base : subjects) {
    // Two lightings (a renderer per six subjects: 640x480 backgrounds are costly to cast).
    if (base.index % 6 == 0)
      renderer = std::make_unique<Renderer>(world, camera, RenderOptions{}, 17 + base.index);
    for (double z : {2.0, 2.5, 3.0}) {
      Subject s = base;
      s.home_xz = Eigen::Vector2d(0.0, z);
      s.home_yaw_deg = 0.0;
      MotionOptions still;
      still.idle_action_probability = 0;
      TakeScript script = MakeCascadeTake(world, s, "frontal", 0, 1, still);
      const BodyPose pose = EvaluatePose(script, 0.5);
      renderer->SetSubject(s);
      RenderedFrame frame;
      renderer->Render(pose, &frame);
      cv::Mat gray;
      cv::cvtColor(frame.left, gray, cv::COLOR_BGR2GRAY);
      std::vector<cv::Rect> faces;
      cascade.detectMultiScale(gray, faces, 1.1, 3, 0, cv::Size(24, 24));
      const Eigen::Vector2d uv = camera.Project(pose.face);
      bool hit = false;
      for (const cv::Rect& r : faces)
        hit |= r.contains(cv::Point(static_cast<int>(uv.x()), static_cast<int>(uv.y())));
      ++tried;
      found += hit;
      if (!hit) {
        cv::imwrite(
            (fs::temp_directory_path() / ("haar_miss_" + s.id + "_" + std::to_string(z) + ".png"))
                .string(),
            frame.left);
      }
    }
  }
  // Every subject (all skin tones), frontal, at 2-3 m.
  EXPECT_EQ(found, tried);
}

TEST(Renderer, StereoPairIsRectifiedWithTheTrueDisparity) {
  const World world = MakeDefaultWorld();
  const StereoCameraModel camera = StereoCameraModel::ForResolution(320, 240);
  const auto subjects = MakeSubjects(1, 4);
  const TakeScript script = MakeCascadeTake(world, subjects[0], "t", 0, 1);
  const BodyPose pose = EvaluatePose(script, 0.2);
  RenderOptions o;
  o.sensor_noise_sigma = 0;
  o.blur_sigma_px = 0;
  Renderer renderer(world, camera, o, 5);
  renderer.SetSubject(subjects[0]);
  RenderedFrame frame;
  renderer.Render(pose, &frame);
  // Match a patch around the face along the same row: the best shift is the true disparity.
  const Eigen::Vector2d uv = camera.Project(pose.face);
  const double d_true = camera.Disparity(pose.face.z());
  const cv::Rect patch(static_cast<int>(uv.x()) - 6, static_cast<int>(uv.y()) - 6, 13, 13);
  double best = 1e18;
  int best_d = -1;
  for (int d = 0; d < 40; ++d) {
    if (patch.x - d < 0) break;
    cv::Mat diff;
    cv::absdiff(frame.left(patch), frame.right(patch - cv::Point(d, 0)), diff);
    const double sad = cv::sum(diff)[0] + cv::sum(diff)[1] + cv::sum(diff)[2];
    if (sad < best) best = sad, best_d = d;
  }
  EXPECT_NEAR(best_d, d_true, 1.0);
}

// An independent stereo matcher (OpenCV's StereoSGBM) on the rendered pair recovers the true
// depth of the person: the images are rectified and textured enough to match.
TEST(Renderer, StereoMatcherRecoversTheTrueDepthOfThePerson) {
  const World world = MakeDefaultWorld();
  const StereoCameraModel camera = StereoCameraModel::ForResolution(320, 240);
  const auto subjects = MakeSubjects(3, 6);
  cv::Ptr<cv::StereoSGBM> sgbm = cv::StereoSGBM::create(0, 64, 5, 8 * 3 * 25, 32 * 3 * 25, 1, 0, 10,
                                                        100, 2, cv::StereoSGBM::MODE_SGBM_3WAY);
  for (const Subject& subject : subjects) {
    const TakeScript script = MakeCascadeTake(world, subject, "t", 2, 40 + subject.index);
    Renderer renderer(world, camera, RenderOptions{}, 8 + subject.index);
    renderer.SetSubject(subject);
    RenderedFrame frame;
    renderer.Render(EvaluatePose(script, 1.0), &frame);
    cv::Mat disparity;
    sgbm->compute(frame.left, frame.right, disparity);  // CV_16S, 1/16 px
    int person = 0, matched = 0, good = 0;
    for (int v = 0; v < camera.height_px; ++v) {
      for (int u = 64; u < camera.width_px; ++u) {
        if (frame.mask.at<std::uint8_t>(v, u) == kMaskBackground) continue;
        ++person;
        const short d16 = disparity.at<short>(v, u);
        if (d16 <= 0) continue;
        ++matched;
        const double d_true = camera.Disparity(frame.depth_m.at<float>(v, u));
        good += std::abs(d16 / 16.0 - d_true) <= 1.0;
      }
    }
    ASSERT_GT(person, 1000);
    EXPECT_GT(static_cast<double>(matched) / person, 0.9) << subject.id;
    EXPECT_GT(static_cast<double>(good) / matched, 0.95) << subject.id << " matched " << matched;
  }
}

TEST(Renderer, RenderedTakePassesTheFormatReader) {
  const pointing::testing::ScratchDir scratch;
  const fs::path root = scratch.path();
  SimulatorOptions o;
  o.subjects = 1;
  o.markers = false;
  o.cascade_takes = 1;
  o.gestures_per_take = 1;
  o.render = true;
  o.image_format = "jpg";
  Simulator(o).Write(root);
  dataset::ReadOptions read;
  read.require_labels = true;
  const dataset::Dataset d = dataset::ReadDataset(root, read);
  ASSERT_EQ(d.takes.size(), 1u);
  const dataset::Take& take = d.takes[0];
  ASSERT_TRUE(take.frames);
  EXPECT_TRUE(take.has_calibration);
  EXPECT_EQ(take.frames->rows.size(), take.tracks.size());
  const capture::StereoCalibration c = capture::LoadCalibration(take.dir / "calibration.yml");
  EXPECT_TRUE(c.rectified);
  for (const auto& row : take.frames->rows) {
    ASSERT_TRUE(fs::exists(take.dir / row.first)) << row.first;
    ASSERT_TRUE(fs::exists(take.dir / row.second)) << row.second;
  }
  const cv::Mat mask = cv::imread((take.dir / "masks/000000.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(mask.type(), CV_8U);
  double max_value = 0;
  cv::minMaxLoc(mask, nullptr, &max_value);
  EXPECT_LE(max_value, 5.0);
  EXPECT_GT(cv::countNonZero(mask == kMaskFace), 30);
}

}  // namespace
}  // namespace pointing::sim
