#include "detect/hands.h"

#include "detect/depth.h"

#include <gtest/gtest.h>

#include <numbers>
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

// At 320x240 the opening kernel is 2 x 2 (opening_px 3 at 640x480). OpenCV's MORPH_OPEN with
// an even kernel shifts the mask by one pixel right and down; the hand's pixels must stay put.
TEST(HandDetector, TheOpeningKeepsAHandInPlaceAtHalfResolution) {
  const StereoCamera camera{400.0, 159.5, 119.5, 0.09, 320, 240};
  cv::Mat image(240, 320, CV_8UC3, cv::Scalar(120, 120, 120));
  PersonRegion person;
  person.box = cv::Rect(115, 30, 90, 210);
  person.depth_m = 2.5;
  person.mask = cv::Mat(person.box.size(), CV_8UC1, cv::Scalar(255));
  cv::rectangle(image, person.box, cv::Scalar(170, 90, 40), cv::FILLED);
  const cv::Rect face(145, 35, 28, 32);
  cv::rectangle(image, face, kSkin, cv::FILLED);
  const cv::Rect hand(120, 150, 12, 10);  // pixels 120..131 x 150..159
  cv::rectangle(image, hand, kSkin, cv::FILLED);
  image.at<cv::Vec3b>(200, 190) = cv::Vec3b(120, 150, 205);  // a speck the opening removes
  const auto model = SkinModel::FromFace(image, face);
  ASSERT_TRUE(model.has_value());
  HandDetector detector;
  const HandDetection hands = detector.Detect(image, *model, person, face, camera, nullptr);
  EXPECT_EQ(hands.blobs, 1);
  ASSERT_TRUE(hands.right.has_value());
  EXPECT_EQ(hands.right->box, hand);
  EXPECT_DOUBLE_EQ(hands.right->area_px, hand.area());
  EXPECT_NEAR(hands.right->centre_px.x, 125.5, 1e-9);
  EXPECT_NEAR(hands.right->centre_px.y, 154.5, 1e-9);
}

// The person's depth component covers the torso only (a stretched arm has no coarse depth):
// skin outside it is a hand only where its own depth is front_of_person_m nearer than the person.
TEST(HandDetector, SkinOutsideThePersonMaskCountsOnlyInFrontOfThePerson) {
  Scene s = MakeScene({250, 300}, {390, 280});
  s.person.mask.setTo(0);
  // The torso's component: the box minus its outer 40-px columns, where the hands are.
  s.person.mask(cv::Rect(40, 0, s.person.box.width - 80, s.person.box.height)).setTo(255);
  cv::Mat depth_mm(480, 640, CV_16UC1, cv::Scalar(2500));
  cv::circle(depth_mm, {250, 300}, 20, cv::Scalar(2000), cv::FILLED);  // 0.5 m in front
  const auto model = SkinModel::FromFace(s.image, s.face);
  ASSERT_TRUE(model.has_value());
  DepthProvider depth(Camera640());
  depth.SetDepthImage(depth_mm);

  HandDetector detector;  // front_of_person_m = 0.15 by default
  const HandDetection hands =
      detector.Detect(s.image, *model, s.person, s.face, Camera640(), &depth);
  EXPECT_EQ(hands.blobs, 1);  // the hand at the person's depth outside the mask is not searched
  ASSERT_TRUE(hands.right.has_value());
  EXPECT_NEAR(hands.right->centre_px.x, 250, 1.0);
  EXPECT_TRUE(hands.right->depth_measured);
  EXPECT_NEAR(hands.right->p_camera.z(), 2.0, 1e-3);

  HandDetectorOptions too_small;
  too_small.max_front_blob_area_m2 = too_small.min_blob_area_m2;
  EXPECT_THROW(HandDetector{too_small}, std::invalid_argument);
  HandDetectorOptions off;
  off.front_of_person_m = 0.0;
  HandDetector mask_only(off);
  EXPECT_EQ(mask_only.Detect(s.image, *model, s.person, s.face, Camera640(), &depth).blobs, 0);
}

// A hand raised against a skin-coloured wall: skin colour joins the two in one component far
// larger than a hand, so without the depth split the hand is not searched; scattered false
// matches on the wall are not taken for a hand.
TEST(HandDetector, AHandAgainstASkinColouredWallIsSplitFromItByDepth) {
  Scene s = MakeScene({250, 300}, {390, 280});
  s.person.mask.setTo(0);
  s.person.mask(cv::Rect(40, 0, s.person.box.width - 80, s.person.box.height)).setTo(255);
  // The wall: skin-coloured, 4 m away, touching the hand at (250, 300) (radius 14 px).
  cv::rectangle(s.image, cv::Rect(130, 200, 115, 200), kSkin, cv::FILLED);
  cv::Mat depth_mm(480, 640, CV_16UC1, cv::Scalar(2500));
  depth_mm(cv::Rect(130, 200, 115, 200)).setTo(4000);
  cv::circle(depth_mm, {250, 300}, 14, cv::Scalar(2000), cv::FILLED);  // 0.5 m in front
  // False stereo matches on the wall: a patch without depth but for every 9th pixel, as near
  // as the hand.
  depth_mm(cv::Rect(150, 330, 40, 40)).setTo(0);
  for (int y = 330; y < 370; y += 3)
    for (int x = 150; x < 190; x += 3) depth_mm.at<std::uint16_t>(y, x) = 2000;
  const auto model = SkinModel::FromFace(s.image, s.face);
  ASSERT_TRUE(model.has_value());
  DepthProvider depth(Camera640());
  depth.SetDepthImage(depth_mm);

  HandDetector detector;
  const HandDetection hands =
      detector.Detect(s.image, *model, s.person, s.face, Camera640(), &depth);
  EXPECT_EQ(hands.blobs, 1);  // the scattered matches are not a hand
  ASSERT_TRUE(hands.right.has_value());
  EXPECT_NEAR(hands.right->centre_px.x, 250, 2.0);
  EXPECT_NEAR(hands.right->centre_px.y, 300, 2.0);
  EXPECT_NEAR(hands.right->p_camera.z(), 2.0, 1e-3);
  EXPECT_NEAR(hands.right->area_px, std::numbers::pi * 14 * 14, 0.15 * std::numbers::pi * 14 * 14);

  HandDetectorOptions off;
  off.split_background_by_depth = false;
  HandDetector unsplit(off);
  const HandDetection none = unsplit.Detect(s.image, *model, s.person, s.face, Camera640(), &depth);
  EXPECT_FALSE(none.right.has_value());

  HandDetectorOptions bad_share;
  bad_share.split_min_measured_share = 1.5;
  EXPECT_THROW(HandDetector{bad_share}, std::invalid_argument);
  HandDetectorOptions any_share;
  any_share.split_min_measured_share = 0.0;
  HandDetector credulous(any_share);
  EXPECT_EQ(credulous.Detect(s.image, *model, s.person, s.face, Camera640(), &depth).blobs, 2);
}

}  // namespace
}  // namespace pointing::detect
