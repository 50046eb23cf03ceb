// ComputeRectification / Rectify: cv::stereoRectify (alpha 0, zero disparity at infinity) and the
// maps of cv::initUndistortRectifyMap.
#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "capture/calibration.h"
#include "common/check.h"

namespace pointing::capture {

Rectification ComputeRectification(const StereoCalibration& c) {
  POINTING_CHECK(c.image_width > 0 && c.image_height > 0,
                 "calibration image_width/image_height must be positive");
  POINTING_CHECK(c.baseline_m() > 0, "calibration baseline |T| must be positive");
  Rectification r;
  if (c.rectified) {
    // Already rectified images: P = K [I | t], Q as cv::stereoRectify builds it.
    const double f = c.K1(0, 0);
    const double cx = c.K1(0, 2), cy = c.K1(1, 2), cx2 = c.K2(0, 2);
    const double tx = c.T[0];  // negative when the right camera is to the right
    POINTING_CHECK(std::abs(tx) > 0, "a rectified calibration needs T along x");
    r.identity = true;
    r.R1 = r.R2 = cv::Matx33d::eye();
    r.P1 = cv::Matx34d(f, 0, cx, 0, 0, c.K1(1, 1), cy, 0, 0, 0, 1, 0);
    r.P2 =
        cv::Matx34d(c.K2(0, 0), 0, cx2, c.K2(0, 0) * tx, 0, c.K2(1, 1), c.K2(1, 2), 0, 0, 0, 1, 0);
    r.Q = cv::Matx44d(1, 0, 0, -cx, 0, 1, 0, -cy, 0, 0, 0, f, 0, 0, -1.0 / tx, (cx - cx2) / tx);
    r.focal_px = f;
    r.baseline_m = std::abs(tx);
    r.principal_point = {cx, cy};
    return r;
  }
  const cv::Size size(c.image_width, c.image_height);
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(cv::Mat(c.K1), c.D1, cv::Mat(c.K2), c.D2, size, cv::Mat(c.R), cv::Mat(c.T), R1,
                    R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0, size);
  r.R1 = cv::Matx33d(R1);
  r.R2 = cv::Matx33d(R2);
  r.P1 = cv::Matx34d(P1);
  r.P2 = cv::Matx34d(P2);
  r.Q = cv::Matx44d(Q);
  // Fixed-point maps: remap is about twice as fast with CV_16SC2 than with float maps.
  cv::initUndistortRectifyMap(cv::Mat(c.K1), c.D1, R1, P1, size, CV_16SC2, r.map1_left,
                              r.map2_left);
  cv::initUndistortRectifyMap(cv::Mat(c.K2), c.D2, R2, P2, size, CV_16SC2, r.map1_right,
                              r.map2_right);
  r.focal_px = r.P1(0, 0);
  r.baseline_m = std::abs(r.P2(0, 3) / r.P2(0, 0));
  r.principal_point = {r.P1(0, 2), r.P1(1, 2)};
  return r;
}

void Rectify(const Rectification& r, const cv::Mat& left, const cv::Mat& right,
             cv::Mat* left_rectified, cv::Mat* right_rectified) {
  POINTING_CHECK(left_rectified != nullptr && right_rectified != nullptr, "null output image");
  POINTING_CHECK(left.size() == right.size(), "left and right images differ in size");
  if (r.identity) {
    left.copyTo(*left_rectified);
    right.copyTo(*right_rectified);
    return;
  }
  POINTING_CHECK(left.size() == r.map1_left.size(),
                 "image size differs from the calibration's image_width x image_height");
  cv::remap(left, *left_rectified, r.map1_left, r.map2_left, cv::INTER_LINEAR);
  cv::remap(right, *right_rectified, r.map1_right, r.map2_right, cv::INTER_LINEAR);
}

}  // namespace pointing::capture
