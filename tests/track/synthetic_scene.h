// A small stereo scene painter for the tracker tests: frontal textured layers (wall, torso, face
// photo, hands) painted far to near into a rectified pair, each layer shifted by its integer
// disparity in the right image, so depth is exact: z = f b / d. The renderer of src/sim is the
// realistic one; this one makes the geometry of each test explicit.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "detect/camera.h"

namespace pointing::track::testing {

struct Layer {
  Eigen::Vector3d centre;  ///< metres (z snapped to an integer disparity by Snap)
  double width_m = 0.1, height_m = 0.1;
  bool ellipse = false;
  cv::Mat texture;    ///< CV_8UC3, resized to the layer's pixel size
  bool skin = false;  ///< counted in the skin mask
};

inline double SnapDepth(const detect::StereoCamera& camera, double z) {
  return camera.DepthM(std::round(camera.DisparityPx(z)));
}

inline cv::Mat Noise(cv::Size size, cv::Scalar mean, double sd, std::uint64_t seed) {
  cv::Mat t(size, CV_8UC3, mean), n(size, CV_16SC3);
  cv::RNG rng(seed);
  rng.fill(n, cv::RNG::NORMAL, 0, sd);
  cv::Mat t16;
  t.convertTo(t16, CV_16SC3);
  t16 += n;
  t16.convertTo(t, CV_8UC3);
  cv::GaussianBlur(t, t, cv::Size(3, 3), 0);
  return t;
}

/// Paints the layers (any order) into left/right; `skin` gets 255 where a skin layer is visible
/// in the left image.
inline void Paint(const detect::StereoCamera& camera, std::vector<Layer> layers, cv::Mat* left,
                  cv::Mat* right, cv::Mat* skin) {
  std::sort(layers.begin(), layers.end(),
            [](const Layer& a, const Layer& b) { return a.centre.z() > b.centre.z(); });
  *left = cv::Mat(camera.height, camera.width, CV_8UC3, cv::Scalar(90, 90, 90));
  *right = left->clone();
  *skin = cv::Mat(camera.height, camera.width, CV_8UC1, cv::Scalar(0));
  for (const auto& layer : layers) {
    const int d = static_cast<int>(std::lround(camera.DisparityPx(layer.centre.z())));
    const Eigen::Vector2d c = camera.Project(layer.centre);
    const int w =
        std::max(2, static_cast<int>(std::lround(camera.Pixels(layer.width_m, layer.centre.z()))));
    const int h =
        std::max(2, static_cast<int>(std::lround(camera.Pixels(layer.height_m, layer.centre.z()))));
    const int x0 = static_cast<int>(std::lround(c.x() - w / 2.0));
    const int y0 = static_cast<int>(std::lround(c.y() - h / 2.0));
    cv::Mat tex;
    cv::resize(layer.texture, tex, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    cv::Mat mask(h, w, CV_8UC1, cv::Scalar(255));
    if (layer.ellipse) {
      mask.setTo(0);
      cv::ellipse(mask, cv::Point(w / 2, h / 2), cv::Size(w / 2, h / 2), 0, 0, 360, cv::Scalar(255),
                  cv::FILLED);
    }
    for (int pass = 0; pass < 2; ++pass) {
      cv::Mat& image = pass == 0 ? *left : *right;
      const cv::Rect target(x0 - (pass == 0 ? 0 : d), y0, w, h);
      const cv::Rect visible = target & cv::Rect(0, 0, camera.width, camera.height);
      if (visible.empty()) continue;
      const cv::Rect src = visible - target.tl();
      tex(src).copyTo(image(visible), mask(src));
      if (pass == 0) {
        (*skin)(visible).setTo(layer.skin ? 255 : 0, mask(src));
      }
    }
  }
}

/// The astronaut's face (data/faces/astronaut.png, box of OpenCV's frontal cascade enlarged 1.3x)
/// and the mean colour of its skin.
struct FacePhoto {
  cv::Mat face;
  cv::Scalar skin;
};

inline FacePhoto LoadFacePhoto() {
  FacePhoto photo;
  const cv::Mat image =
      cv::imread(POINTING_SOURCE_DIR "/data/faces/astronaut.png", cv::IMREAD_COLOR);
  if (image.empty()) return photo;
  photo.face = image(cv::Rect(163, 52, 123, 123)).clone();
  photo.skin = cv::mean(image(cv::Rect(200, 100, 40, 40)));
  return photo;
}

/// One pose of the test person: face surface centre and hands, metres.
struct Pose {
  Eigen::Vector3d head;
  std::optional<Eigen::Vector3d> left_hand, right_hand;  ///< the person's left / right
};

struct SceneFrame {
  cv::Mat left, right, skin;
  Pose truth;  ///< with depths snapped to the painted disparities
};

/// A person facing the camera in front of a textured wall at 4.5 m.
inline SceneFrame MakeFrame(const detect::StereoCamera& camera, const FacePhoto& photo, Pose pose,
                            std::uint64_t seed = 1) {
  std::vector<Layer> layers;
  pose.head.z() = SnapDepth(camera, pose.head.z());
  Layer wall;
  wall.centre = Eigen::Vector3d(0, 0, SnapDepth(camera, 4.5));
  wall.width_m = 8.0, wall.height_m = 6.0;
  wall.texture = Noise(cv::Size(800, 600), cv::Scalar(150, 160, 140), 40, 11);
  layers.push_back(wall);
  Layer torso;
  torso.centre =
      Eigen::Vector3d(pose.head.x(), pose.head.y() + 0.70, SnapDepth(camera, pose.head.z() + 0.10));
  torso.width_m = 0.46, torso.height_m = 1.2;
  torso.texture = Noise(cv::Size(92, 240), cv::Scalar(150, 70, 40), 30, 12);
  layers.push_back(torso);
  Layer face;
  face.centre = pose.head;
  face.width_m = face.height_m = 0.24;
  face.texture = photo.face;
  layers.push_back(face);
  for (auto* hand : {&pose.left_hand, &pose.right_hand}) {
    if (!*hand) continue;
    (*hand)->z() = SnapDepth(camera, (*hand)->z());
    // The arm: sleeve-coloured discs from the shoulder to the wrist, each at its own depth, so
    // that the hand joins the body in depth as a real arm does.
    const double side = hand == &pose.left_hand ? 1.0 : -1.0;
    const Eigen::Vector3d shoulder = pose.head + Eigen::Vector3d(side * 0.18, 0.25, 0.10);
    const Eigen::Vector3d wrist = **hand + Eigen::Vector3d(0.0, -0.06, 0.02);
    for (int k = 0; k <= 10; ++k) {
      Layer arm;
      arm.centre = shoulder + (wrist - shoulder) * (k / 10.0);
      arm.centre.z() = SnapDepth(camera, arm.centre.z());
      arm.width_m = arm.height_m = 0.08;
      arm.ellipse = true;
      arm.texture = Noise(cv::Size(16, 16), cv::Scalar(150, 70, 40), 30, 20 + k);
      layers.push_back(arm);
    }
    Layer h;
    h.centre = **hand;
    h.width_m = 0.09, h.height_m = 0.11;
    h.ellipse = true;
    h.skin = true;
    h.texture = Noise(cv::Size(30, 36), photo.skin, 14, seed + (hand == &pose.left_hand ? 1 : 2));
    layers.push_back(h);
  }
  SceneFrame frame;
  Paint(camera, layers, &frame.left, &frame.right, &frame.skin);
  frame.truth = pose;
  return frame;
}

}  // namespace pointing::track::testing
