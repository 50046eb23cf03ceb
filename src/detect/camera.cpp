#include "detect/camera.h"

#include <cmath>

namespace pointing::detect {

StereoCamera StereoCamera::Scaled(double factor) const {
  StereoCamera scaled = *this;
  scaled.focal_px = focal_px * factor;
  // Pixel centres: u' + 0.5 = (u + 0.5) * factor.
  scaled.cx = (cx + 0.5) * factor - 0.5;
  scaled.cy = (cy + 0.5) * factor - 0.5;
  scaled.width = static_cast<int>(std::lround(width * factor));
  scaled.height = static_cast<int>(std::lround(height * factor));
  return scaled;
}

}  // namespace pointing::detect
