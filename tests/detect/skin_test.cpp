#include "detect/skin.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include <Eigen/LU>
#include <opencv2/imgproc.hpp>

namespace pointing::detect {
namespace {

const cv::Scalar kSkin(120, 150, 205);  // BGR

// A face-like box: skin with noise, hair on top, two dark eyes, blue background in the corners.
cv::Mat FaceImage(cv::Rect* face, const cv::Scalar& skin_bgr = kSkin) {
  cv::Mat image(200, 200, CV_8UC3, cv::Scalar(200, 110, 40));
  *face = cv::Rect(50, 40, 100, 120);
  cv::Mat skin(face->size(), CV_8UC3, skin_bgr);
  cv::Mat noise(face->size(), CV_8UC3);
  cv::RNG rng(5);
  rng.fill(noise, cv::RNG::NORMAL, 0, 6);
  skin += noise;
  skin.copyTo(image(*face));
  cv::rectangle(image, cv::Rect(50, 40, 100, 25), cv::Scalar(30, 30, 40), cv::FILLED);  // hair
  cv::ellipse(image, cv::Point(80, 90), cv::Size(9, 5), 0, 0, 360, cv::Scalar(40, 40, 50),
              cv::FILLED);
  cv::ellipse(image, cv::Point(120, 90), cv::Size(9, 5), 0, 0, 360, cv::Scalar(40, 40, 50),
              cv::FILLED);
  return image;
}

TEST(SkinModel, MeanIsTheSkinChroma) {
  cv::Rect face;
  const cv::Mat image = FaceImage(&face);
  // The constant mean (Jones-Rehg): the face's sensor noise alone gives a luma slope.
  SkinModelOptions constant;
  constant.luma_slope_min_spread = 0.0;
  const auto model = SkinModel::FromFace(image, face, constant);
  ASSERT_TRUE(model.has_value());
  // Independent reference: OpenCV's own BGR -> YCrCb conversion of the skin colour.
  cv::Mat bgr(1, 1, CV_8UC3, kSkin), ycrcb;
  cv::cvtColor(bgr, ycrcb, cv::COLOR_BGR2YCrCb);
  const cv::Vec3b ref = ycrcb.at<cv::Vec3b>(0, 0);
  EXPECT_NEAR(model->mean().x(), ref[1], 2.0);
  EXPECT_NEAR(model->mean().y(), ref[2], 2.0);
  EXPECT_GT(model->covariance().determinant(), 0.0);
}

TEST(SkinModel, RefitEqualsAFreshModelAndKeepsTheModelWhenItFails) {
  // A model fitted to one face and refitted to another equals a model made from the second; a
  // refit to a box without usable pixels fails and leaves the model as it was.
  cv::Rect face;
  const cv::Mat image = FaceImage(&face);
  cv::Mat other = image.clone();
  other(face) += cv::Scalar(-25, 5, 20);  // a redder face
  const auto reference = SkinModel::FromFace(other, face);
  auto model = SkinModel::FromFace(image, face);
  ASSERT_TRUE(reference.has_value());
  ASSERT_TRUE(model.has_value());
  ASSERT_NE(model->mean(), reference->mean());
  const auto expect_equal = [&](const SkinModel& m) {
    EXPECT_EQ(m.mean(), reference->mean());
    EXPECT_EQ(m.covariance(), reference->covariance());
    EXPECT_EQ(m.face_histogram(), reference->face_histogram());
    EXPECT_EQ(m.threshold(), reference->threshold());
    for (int b = 0; b < 256; b += 5)
      for (int r = 0; r < 256; r += 5) EXPECT_EQ(m.Score(b, 140, r), reference->Score(b, 140, r));
  };
  ASSERT_TRUE(model->Refit(other, face));
  expect_equal(*model);
  const cv::Mat dark(200, 200, CV_8UC3, cv::Scalar(5, 5, 5));
  EXPECT_FALSE(model->Refit(dark, face));
  expect_equal(*model);
}

TEST(SkinModel, ClassifiesSkinUnderShadingAndRejectsOtherColours) {
  cv::Rect face;
  const auto model = SkinModel::FromFace(FaceImage(&face), face);
  ASSERT_TRUE(model.has_value());
  EXPECT_TRUE(model->IsSkin(120, 150, 205));
  EXPECT_TRUE(model->IsSkin(96, 120, 164));    // the same skin 20 % darker
  EXPECT_TRUE(model->IsSkin(130, 162, 220));   // lit 8 % brighter
  EXPECT_FALSE(model->IsSkin(200, 110, 40));   // blue shirt
  EXPECT_FALSE(model->IsSkin(60, 160, 60));    // green
  EXPECT_FALSE(model->IsSkin(128, 128, 128));  // grey wall
  EXPECT_FALSE(model->IsSkin(10, 12, 20));     // too dark for chroma
}

// A face lit from one side: the skin colour scaled by k = 0.55..1.0 across the box (no noise, so
// the luma spread is the shading's). Scaling RGB by k scales Y, Cr - 128 and Cb - 128 alike, so
// the chroma of this skin moves along the line C = 128 + (C1 - 128) Y / Y1 through its unshaded
// colour (Y1, C1): slope (C1 - 128) / Y1.
TEST(SkinModel, TheMeanChromaFollowsTheLumaOfAShadedFace) {
  const cv::Rect face(50, 40, 100, 120);
  cv::Mat image(200, 200, CV_8UC3, cv::Scalar(200, 110, 40));
  for (int x = face.x; x < face.br().x; ++x) {
    const double k = 0.55 + 0.45 * (x - face.x) / (face.width - 1.0);
    image(cv::Rect(x, face.y, 1, face.height)).setTo(kSkin * k);
  }
  cv::Mat skin(1, 1, CV_8UC3, kSkin), ycrcb;
  cv::cvtColor(skin, ycrcb, cv::COLOR_BGR2YCrCb);
  const cv::Vec3b unshaded = ycrcb.at<cv::Vec3b>(0, 0);
  SkinModelOptions unlimited;
  unlimited.luma_line_sigmas = 0.0;
  const auto model = SkinModel::FromFace(image, face, unlimited);
  ASSERT_TRUE(model.has_value());
  EXPECT_NEAR(model->luma_slope().x(), (unshaded[1] - 128.0) / unshaded[0], 0.01);
  EXPECT_NEAR(model->luma_slope().y(), (unshaded[2] - 128.0) / unshaded[0], 0.01);
  // The skin at 0.35 of its brightness, darker than any pixel of the face, lies on the line:
  // nearer the luma model than the constant mean.
  const cv::Scalar deep = kSkin * 0.35;
  // By default the line is followed within 2 sd of the face's luma only: there the mean stops.
  const auto limited = SkinModel::FromFace(image, face);
  ASSERT_TRUE(limited.has_value());
  EXPECT_EQ(limited->luma_slope(), model->luma_slope());
  const int y_deep =
      static_cast<int>(std::lround(0.299 * deep[2] + 0.587 * deep[1] + 0.114 * deep[0]));
  EXPECT_LT(limited->LumaOffset(y_deep), 0.0);
  EXPECT_GT(limited->LumaOffset(y_deep), y_deep - limited->luma_centre());
  EXPECT_GT(limited->Distance2(deep[0], deep[1], deep[2]),
            model->Distance2(deep[0], deep[1], deep[2]));
  SkinModelOptions constant;
  constant.luma_slope_min_spread = 0.0;
  const auto flat = SkinModel::FromFace(image, face, constant);
  ASSERT_TRUE(flat.has_value());
  EXPECT_EQ(flat->luma_slope(), Eigen::Vector2d::Zero());
  EXPECT_TRUE(model->IsSkin(deep[0], deep[1], deep[2]));
  EXPECT_LT(model->Distance2(deep[0], deep[1], deep[2]),
            0.5 * flat->Distance2(deep[0], deep[1], deep[2]));
  // Other colours stay out.
  EXPECT_FALSE(model->IsSkin(200, 110, 40));   // blue shirt
  EXPECT_FALSE(model->IsSkin(128, 128, 128));  // grey wall
  EXPECT_FALSE(model->IsSkin(60, 160, 60));    // green
}

TEST(SkinModel, ADarkFaceLowersTheLumaFloor) {
  // The darkest skin tone of pointing-sim, rendered in the room's light: BGR (20, 29, 40), luma
  // 31, wholly below the fixed floor of 35.
  const cv::Scalar dark_skin(20, 29, 40);
  cv::Rect face;
  const cv::Mat image = FaceImage(&face, dark_skin);
  const cv::Rect cheeks(70, 100, 60, 30);
  const auto skin_share = [&](const SkinModel& m) {
    int n = 0;
    for (int y = cheeks.y; y < cheeks.br().y; ++y)
      for (int x = cheeks.x; x < cheeks.br().x; ++x) {
        const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
        n += m.IsSkin(p[0], p[1], p[2]);
      }
    return static_cast<double>(n) / cheeks.area();
  };
  // With the fixed floor only the noise's brightest pixels count: most of the face is not skin.
  SkinModelOptions fixed;
  fixed.face_luma_share = 0.0;
  const auto fixed_model = SkinModel::FromFace(image, face, fixed);
  if (fixed_model) {
    EXPECT_LT(skin_share(*fixed_model), 0.3);
  }
  const auto model = SkinModel::FromFace(image, face);
  ASSERT_TRUE(model.has_value());
  EXPECT_GT(skin_share(*model), 0.9);
  // Half the median luma of the inner box (inner_fraction 0.6), from OpenCV's BT.601 grey.
  cv::Mat grey;
  cv::cvtColor(image(cv::Rect(70, 64, 60, 72)), grey, cv::COLOR_BGR2GRAY);
  std::vector<std::uint8_t> lumas(grey.begin<std::uint8_t>(), grey.end<std::uint8_t>());
  std::nth_element(lumas.begin(), lumas.begin() + lumas.size() / 2, lumas.end());
  EXPECT_NEAR(model->min_luma(), 0.5 * lumas[lumas.size() / 2], 1.0);
  EXPECT_LT(model->min_luma(), 20);
  EXPECT_TRUE(model->IsSkin(20, 29, 40));
  EXPECT_TRUE(model->IsSkin(17, 25, 34));     // the same skin 15 % darker
  EXPECT_FALSE(model->IsSkin(200, 110, 40));  // blue shirt
  EXPECT_FALSE(model->IsSkin(8, 10, 14));     // below the floor
  // Never below dark_face_min_luma.
  SkinModelOptions high;
  high.dark_face_min_luma = 25;
  const auto clamped = SkinModel::FromFace(image, face, high);
  ASSERT_TRUE(clamped.has_value());
  EXPECT_EQ(clamped->min_luma(), 25);
  // A darker face of which at most dark_face_fraction lies below min_luma keeps min_luma too.
  const auto darker = SkinModel::FromFace(FaceImage(&face, cv::Scalar(30, 45, 62)), face);
  ASSERT_TRUE(darker.has_value());
  EXPECT_EQ(darker->min_luma(), 35);
  SkinModelOptions any;
  any.dark_face_fraction = 0.0;
  const auto lowered = SkinModel::FromFace(FaceImage(&face, cv::Scalar(30, 45, 62)), face, any);
  ASSERT_TRUE(lowered.has_value());
  EXPECT_LT(lowered->min_luma(), 35);
  // A light face keeps min_luma: BGR (0, 17, 77), luma 33, has nearly its chroma but is not skin
  // (its chroma near the constant mean: the luma slope would move the mean away at luma 33).
  SkinModelOptions constant;
  constant.luma_slope_min_spread = 0.0;
  const auto light = SkinModel::FromFace(FaceImage(&face), face, constant);
  ASSERT_TRUE(light.has_value());
  EXPECT_EQ(light->min_luma(), 35);
  ASSERT_LE(light->Distance2(0, 17, 77), 9.0);
  EXPECT_EQ(light->Score(0, 17, 77), 0);
}

TEST(SkinModel, AShadedPartOfAFaceKeepsTheFixedFloor) {
  // A medium-dark face, BGR (30, 45, 62) (luma 48), whose lower 40 % of the inner box is in
  // shadow, BGR (15, 22, 30) (luma 23): under half the box is below min_luma, so the default
  // keeps 35, and only a gate below 0.4 lowers the floor, to half the box's median luma.
  cv::Rect face;
  cv::Mat image = FaceImage(&face, cv::Scalar(30, 45, 62));
  const cv::Rect inner(70, 64, 60, 72);  // inner_fraction 0.6 of (50, 40, 100, 120)
  const cv::Rect shade(inner.x, inner.br().y - 29, inner.width, 29);  // 29 of 72 rows
  image(shade).setTo(cv::Scalar(15, 22, 30));
  const auto model = SkinModel::FromFace(image, face);
  ASSERT_TRUE(model.has_value());
  EXPECT_EQ(model->min_luma(), 35);
  SkinModelOptions quarter;
  quarter.dark_face_fraction = 0.25;
  const auto lowered = SkinModel::FromFace(image, face, quarter);
  ASSERT_TRUE(lowered.has_value());
  EXPECT_NEAR(lowered->min_luma(), 0.5 * 48, 2.0);
}

TEST(SkinModel, ClassifyMatchesPerPixelScore) {
  cv::Rect face;
  const cv::Mat image = FaceImage(&face);
  const auto model = SkinModel::FromFace(image, face);
  ASSERT_TRUE(model.has_value());
  cv::Mat scores;
  const cv::Rect r = model->Classify(image, cv::Rect(-10, 30, 150, 300), &scores);
  EXPECT_EQ(r, cv::Rect(0, 30, 140, 170));
  for (int y = 0; y < r.height; y += 7) {
    for (int x = 0; x < r.width; x += 5) {
      const cv::Vec3b p = image.at<cv::Vec3b>(r.y + y, r.x + x);
      EXPECT_EQ(scores.at<std::uint8_t>(y, x), model->Score(p[0], p[1], p[2]));
    }
  }
}

TEST(SkinModel, TooFewPixelsGiveNoModel) {
  cv::Mat dark(100, 100, CV_8UC3, cv::Scalar(5, 5, 5));
  EXPECT_FALSE(SkinModel::FromFace(dark, cv::Rect(10, 10, 50, 50)).has_value());
  EXPECT_FALSE(SkinModel::FromFace(dark, cv::Rect(500, 500, 50, 50)).has_value());
}

TEST(SkinModel, HistogramIsADistribution) {
  cv::Rect face;
  const cv::Mat image = FaceImage(&face);
  const auto model = SkinModel::FromFace(image, face);
  ASSERT_TRUE(model.has_value());
  const ChromaHistogram skin = model->Histogram(image, cv::Rect(70, 100, 60, 50));
  const ChromaHistogram shirt = model->Histogram(image, cv::Rect(0, 0, 40, 40));
  float sum = 0.f;
  for (float v : skin) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-5);
  EXPECT_NEAR(Bhattacharyya(skin, skin), 1.0, 1e-6);
  EXPECT_NEAR(shirt[49], 1.0, 1e-6);  // all non-skin
  EXPECT_LT(Bhattacharyya(skin, shirt), 0.05);
}

}  // namespace
// Chai and Ngan's box: BGR (120, 150, 200) has Y 161.5, Cr 155.4, Cb 104.6 (ITU-R BT.601, as
// cv::COLOR_BGR2YCrCb), inside Cr [133, 173] x Cb [77, 127]; grey has Cr = Cb = 128, outside.
TEST(GenericSkinShare, CountsThePixelsInTheChaiNganBox) {
  cv::Mat image(10, 20, CV_8UC3, cv::Scalar(128, 128, 128));
  image(cv::Rect(0, 0, 10, 10)).setTo(cv::Scalar(120, 150, 200));
  EXPECT_DOUBLE_EQ(GenericSkinShare(image, cv::Rect(0, 0, 20, 10)), 0.5);
  EXPECT_DOUBLE_EQ(GenericSkinShare(image, cv::Rect(0, 0, 10, 10)), 1.0);
  EXPECT_DOUBLE_EQ(GenericSkinShare(image, cv::Rect(10, 0, 10, 10)), 0.0);
  EXPECT_DOUBLE_EQ(GenericSkinShare(image, cv::Rect(100, 100, 5, 5)), 0.0);  // off the image
}

TEST(GenericSkinShare, EqualsTheShareOfAWholeRegionConversion) {
  // Random colours in a region wider than GenericSkinShare's conversion pieces: the same share as
  // counting over one cv::cvtColor of the whole region.
  cv::Mat image(40, 700, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(image, cv::RNG::UNIFORM, 60, 230);
  for (const cv::Rect& roi : {cv::Rect(0, 0, 700, 40), cv::Rect(13, 5, 611, 30)}) {
    cv::Mat ycrcb;
    cv::cvtColor(image(roi), ycrcb, cv::COLOR_BGR2YCrCb);
    int n = 0;
    for (int r = 0; r < ycrcb.rows; ++r) {
      for (int c = 0; c < ycrcb.cols; ++c) {
        const cv::Vec3b p = ycrcb.at<cv::Vec3b>(r, c);
        n += p[1] >= 133 && p[1] <= 173 && p[2] >= 77 && p[2] <= 127;
      }
    }
    ASSERT_GT(n, 0);
    EXPECT_DOUBLE_EQ(GenericSkinShare(image, roi), static_cast<double>(n) / roi.area());
  }
}

}  // namespace pointing::detect
