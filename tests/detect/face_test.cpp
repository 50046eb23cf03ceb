#include "detect/face.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/check.h"

namespace pointing::detect {
namespace {

const char* kAstronaut = POINTING_SOURCE_DIR "/data/faces/astronaut.png";

cv::Mat AstronautGray() {
  cv::Mat image = cv::imread(kAstronaut, cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(image.empty()) << kAstronaut;
  return image;
}

// Known answer: OpenCV's frontal cascade on scikit-image's astronaut photo finds the face at about
// (177, 66), size 95 (checked with OpenCV 4.6's detectMultiScale, recorded in the brief of issue
// 5).
TEST(FaceDetector, FindsTheAstronautFace) {
  FaceDetector detector;
  const cv::Mat gray = AstronautGray();
  const auto faces = detector.DetectIn(gray, cv::Rect(0, 0, gray.cols, gray.rows), 0, 0);
  ASSERT_EQ(faces.size(), 1u);
  EXPECT_NEAR(faces[0].x, 177, 8);
  EXPECT_NEAR(faces[0].y, 66, 8);
  EXPECT_NEAR(faces[0].width, 95, 10);
}

TEST(FaceDetector, MissingCascadeNamesThePath) {
  FaceDetectorOptions options;
  options.cascade_path = "/nonexistent/cascade.xml";
  try {
    FaceDetector detector(options);
    FAIL() << "expected FileError";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/cascade.xml"), std::string::npos);
  }
}

// A person region whose upper part holds the face, the camera chosen so that the expected face
// size matches the photo's face (f * 0.17 m / z = 95 px).
PersonRegion RegionAround(const cv::Rect& box, double depth_m) {
  PersonRegion person;
  person.box = box;
  person.depth_m = depth_m;
  person.mask = cv::Mat(box.size(), CV_8UC1, cv::Scalar(255));
  return person;
}

TEST(FaceDetector, AlgorithmOneSingleFaceInUpperPart) {
  FaceDetector detector;
  const cv::Mat gray = AstronautGray();
  const StereoCamera camera{800.0, 255.5, 255.5, 0.09, 512, 512};
  const double depth = 800.0 * 0.17 / 95.0;
  const auto face = detector.Detect(gray, RegionAround(cv::Rect(100, 30, 250, 480), depth), camera);
  ASSERT_TRUE(face.has_value());
  EXPECT_EQ(face->source, FaceSource::kViolaJones);
  EXPECT_EQ(face->candidates, 1);
  EXPECT_NEAR(face->box.x, 177, 8);
}

TEST(FaceDetector, AlgorithmOneNoFaceTakesUpperMostPart) {
  FaceDetector detector;
  const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(90));
  const StereoCamera camera{800.0, 319.5, 239.5, 0.09, 640, 480};
  // Region mask: a head-sized blob on top of a torso.
  PersonRegion person = RegionAround(cv::Rect(250, 100, 140, 380), 2.5);
  person.mask.setTo(0);
  person.mask(cv::Rect(50, 0, 40, 60)).setTo(255);  // head, columns 300..340
  person.mask(cv::Rect(0, 60, 140, 320)).setTo(255);
  const auto face = detector.Detect(blank, person, camera);
  ASSERT_TRUE(face.has_value());
  EXPECT_EQ(face->source, FaceSource::kUpperMostPart);
  EXPECT_EQ(face->candidates, 0);
  // Centred on the head columns, 0.11 m (35 px at 2.5 m) below the region's top.
  EXPECT_NEAR(face->box.x + face->box.width / 2.0, 320, 3);
  EXPECT_NEAR(face->box.y + face->box.height / 2.0, 100 + 800 * 0.11 / 2.5, 3);
}

// A forearm raised above the head beside it is the region's upper-most part: Algorithm 1 as
// printed puts the face on the hand; searched near the trunk's column the head is found.
TEST(FaceDetector, FallbackNearTheTrunkIsNotARaisedHand) {
  const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(90));
  const StereoCamera camera{800.0, 319.5, 239.5, 0.09, 640, 480};
  // At 2.5 m, 320 px per metre: head columns 300..340 from row 100, shoulders and trunk (columns
  // 250..390) from row 160, a raised forearm (columns 400..425) from row 40 down to the
  // shoulder's height, joined to the trunk there.
  PersonRegion person = RegionAround(cv::Rect(250, 40, 176, 440), 2.5);
  person.mask.setTo(0);
  person.mask(cv::Rect(50, 60, 40, 60)).setTo(255);    // head
  person.mask(cv::Rect(0, 120, 140, 320)).setTo(255);  // trunk
  person.mask(cv::Rect(150, 0, 26, 140)).setTo(255);   // forearm and hand
  person.mask(cv::Rect(140, 120, 10, 20)).setTo(255);  // the arm joining the shoulder

  const auto literal = FaceDetector().Detect(blank, person, camera);
  ASSERT_TRUE(literal.has_value());
  EXPECT_GT(literal->box.x + literal->box.width / 2.0, 390);  // on the raised hand

  FaceDetectorOptions options;
  options.fallback_column_half_width_m = 0.12;
  const auto face = FaceDetector(options).Detect(blank, person, camera);
  ASSERT_TRUE(face.has_value());
  EXPECT_EQ(face->source, FaceSource::kUpperMostPart);
  EXPECT_NEAR(face->box.x + face->box.width / 2.0, 320, 3);
  EXPECT_NEAR(face->box.y + face->box.height / 2.0, 100 + 800 * 0.11 / 2.5, 3);
}

TEST(FaceDetector, AlgorithmOneSeveralFacesTakesUpperMost) {
  FaceDetector detector;
  const cv::Mat gray = AstronautGray();
  const cv::Rect face_rect(150, 40, 150, 150);
  cv::Mat canvas(600, 600, CV_8UC1, cv::Scalar(128));
  gray(face_rect).copyTo(canvas(cv::Rect(60, 250, 150, 150)));  // lower face
  gray(face_rect).copyTo(canvas(cv::Rect(380, 60, 150, 150)));  // upper face
  const StereoCamera camera{800.0, 299.5, 299.5, 0.09, 600, 600};
  PersonRegion person = RegionAround(cv::Rect(20, 20, 560, 570), 800.0 * 0.17 / 95.0);
  FaceDetectorOptions options;
  options.upper_fraction = 1.0;
  FaceDetector all(options);
  const auto face = all.Detect(canvas, person, camera);
  ASSERT_TRUE(face.has_value());
  EXPECT_EQ(face->source, FaceSource::kViolaJones);
  EXPECT_GE(face->candidates, 2);
  EXPECT_GT(face->box.x, 380);
  EXPECT_LT(face->box.y, 150);
}

}  // namespace
}  // namespace pointing::detect
