#include "detect/hands.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace pointing::detect {
namespace {

const cv::Scalar kSkin(120, 150, 205);
StereoCamera Camera640() { return {800.0, 319.5, 239.5, 0.09, 640, 480}; }

struct Scene {
  cv::Mat image;
  cv::Rect face;
  PersonRegion person;
};

// A person at 2.5 m: blue shirt, face at the top, hands as skin discs either side, skin specks.
Scene MakeScene(cv::Point image_left_hand, cv::Point image_right_hand) {
  Scene s;
  s.image = cv::Mat(480, 640, CV_8UC3, cv::Scalar(120, 120, 120));
  s.person.box = cv::Rect(230, 60, 180, 420);
  s.person.depth_m = 2.5;
  s.person.mask = cv::Mat(s.person.box.size(), CV_8UC1, cv::Scalar(255));
  cv::rectangle(s.image, s.person.box, cv::Scalar(170, 90, 40), cv::FILLED);
  s.face = cv::Rect(290, 70, 56, 64);
  cv::rectangle(s.image, s.face, kSkin, cv::FILLED);
  cv::circle(s.image, image_left_hand, 14, kSkin, cv::FILLED);
  cv::circle(s.image, image_right_hand, 14, kSkin, cv::FILLED);
  for (int i = 0; i < 10; ++i)
    s.image.at<cv::Vec3b>(300 + 9 * i, 260 + 11 * i) = cv::Vec3b(120, 150, 205);
  return s;
}

TEST(HandDetector, TwoLargestBlobsLeftAndRightOfTheFace) {
  Scene s = MakeScene({250, 300}, {390, 280});
  const auto model = SkinModel::FromFace(s.image, s.face);
  ASSERT_TRUE(model.has_value());
  HandDetector detector;
  const HandDetection hands =
      detector.Detect(s.image, *model, s.person, s.face, Camera640(), nullptr);
  EXPECT_EQ(hands.blobs, 2);  // specks removed by the opening
  ASSERT_TRUE(hands.left && hands.right);
  // Facing the camera: the person's left hand is on the image's right.
  EXPECT_NEAR(hands.left->centre_px.x, 390, 1.0);
  EXPECT_NEAR(hands.left->centre_px.y, 280, 1.0);
  EXPECT_NEAR(hands.right->centre_px.x, 250, 1.0);
  EXPECT_FALSE(hands.left->depth_measured);
  // Without depth the person's depth places them: x = (390 - 319.5) * 2.5 / 800.
  EXPECT_NEAR(hands.left->p_camera.x(), (390 - 319.5) * 2.5 / 800, 0.005);
  EXPECT_NEAR(hands.left->p_camera.z(), 2.5, 1e-9);
}

TEST(HandDetector, OneHandAssignedByItsSideOfTheFace) {
  Scene s = MakeScene({250, 300}, {250, 300});
  const auto model = SkinModel::FromFace(s.image, s.face);
  ASSERT_TRUE(model.has_value());
  HandDetector detector;
  const HandDetection hands =
      detector.Detect(s.image, *model, s.person, s.face, Camera640(), nullptr);
  EXPECT_EQ(hands.blobs, 1);
  EXPECT_FALSE(hands.left.has_value());
  ASSERT_TRUE(hands.right.has_value());
}

TEST(HandDetector, NoSkinNoHands) {
  Scene s = MakeScene({250, 300}, {390, 280});
  const auto model = SkinModel::FromFace(s.image, s.face);
  ASSERT_TRUE(model.has_value());
  cv::Mat grey(480, 640, CV_8UC3, cv::Scalar(120, 120, 120));
  HandDetector detector;
  const HandDetection hands = detector.Detect(grey, *model, s.person, s.face, Camera640(), nullptr);
  EXPECT_EQ(hands.blobs, 0);
  EXPECT_FALSE(hands.left || hands.right);
}

}  // namespace
}  // namespace pointing::detect
