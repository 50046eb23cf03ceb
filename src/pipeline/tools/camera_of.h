// The tracker's camera model of a rectified calibrated pair (header-only: the onboard tools and
// their tests link capture and detect, the pipeline library does not).
#pragma once

#include "capture/calibration.h"
#include "detect/camera.h"

namespace pointing::pipeline {

inline detect::StereoCamera CameraOf(const capture::StereoCalibration& calibration,
                                     const capture::Rectification& rectification) {
  detect::StereoCamera camera;
  camera.focal_px = rectification.focal_px;
  camera.cx = rectification.principal_point.x;
  camera.cy = rectification.principal_point.y;
  camera.baseline_m = rectification.baseline_m;
  camera.width = calibration.image_width;
  camera.height = calibration.image_height;
  return camera;
}

}  // namespace pointing::pipeline
