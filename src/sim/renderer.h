// Stereo renderer of the simulated world: the articulated person (ellipsoids and capsules), a
// face photo as face texture tinted to the skin tone (face and hands share the colour), clothing,
// textured walls, floor and objects, per-take illumination and per-frame sensor noise.
//
// Per-pixel ray casting: the static room is cast once per take into a background colour and depth
// image per camera; each frame casts only the person's primitives inside their projected
// bounding rectangles. Both images are rectified (the right camera is the left moved by the
// baseline along x), so rendered disparities are exact.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dataset/types.h"
#include "sim/person.h"
#include "sim/random.h"
#include "sim/script.h"
#include "sim/world.h"

namespace pointing::sim {

/// Values of the per-frame skin masks (masks/NNNNNN.png, left image).
enum MaskValue : std::uint8_t {
  kMaskBackground = 0,
  kMaskFace = 1,         ///< skin of the head (the face and its sides)
  kMaskLeftHand = 2,     ///< the person's left hand
  kMaskRightHand = 3,    ///< the person's right hand
  kMaskNeck = 4,         ///< other visible skin (neck)
  kMaskBody = 5,         ///< the rest of the person (clothes, hair, shoes)
  kMaskOtherPerson = 6,  ///< any part of a bystander (fault scenario two_people)
  kMaskNoTexture = 7,    ///< a blanked, textureless region (fault scenario depth_missing)
};

struct RenderOptions {
  std::string image_format = "png";  ///< "png" or "jpg"
  int jpeg_quality = 92;
  int png_compression = 3;
  double sensor_noise_sigma = 2.5;  ///< additive sensor noise, 8-bit grey levels per channel
  double blur_sigma_px = 0.5;       ///< optics: Gaussian blur before the noise (0 = none)
  double min_exposure = 0.75;       ///< illumination changes between takes: light gain range
  double max_exposure = 1.25;
  bool write_masks = true;
  /// Face texture placement: the photo's detected face box, scaled by face_crop_scale, covers
  /// +-face_half_width x +-face_half_height of the head ellipsoid's unit coordinates (right, up),
  /// centred at face_center_y; hair starts at hair_line (unit up coordinate, front).
  double face_crop_scale = 1.0;
  double face_half_width = 0.9;
  double face_half_height = 0.63;
  double face_center_y = -0.15;
  double hair_line = 0.55;
  /// The face texture (public-domain photo, see data/PROVENANCE.md).
  std::filesystem::path face_image =
      std::filesystem::path(POINTING_SOURCE_DIR) / "data/faces/astronaut.png";
  /// The frontal-face cascade used once to find the face in the photo.
  std::filesystem::path face_cascade =
      "/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml";
};

/// One rendered stereo frame.
struct RenderedFrame {
  cv::Mat left, right;  ///< CV_8UC3 BGR
  cv::Mat mask;         ///< CV_8U MaskValue per left pixel
  cv::Mat depth_m;      ///< CV_32F true depth z (metres) per left pixel, room and person
};

class Renderer {
 public:
  /// @throws pointing::FileError if the face image cannot be read.
  Renderer(const World& world, const StereoCameraModel& camera, const RenderOptions& options,
           std::uint64_t seed);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Sets the person (skin tint of the face texture, clothes). Call before Render.
  void SetSubject(const Subject& subject);
  /// Sets the other people of the following frames (after SetSubject, which clears them).
  void SetBystanders(const std::vector<Subject>& bystanders);
  /// Renders one frame of the current subject in `pose` (no bystanders).
  void Render(const BodyPose& pose, RenderedFrame* frame);
  /// Renders one frame: the subject in `pose` (nullptr: nobody), one pose per bystander, and
  /// the textureless regions `blanks` (their times are not checked here).
  void RenderScene(const BodyPose* pose, const std::vector<const BodyPose*>& bystanders,
                   const std::vector<BlankRegion>& blanks, RenderedFrame* frame);
  /// Renders every pose of a take into dir/left, dir/right, dir/masks and fills `index`
  /// (frame, time_s from `tracks`, relative paths), with the script's fault content: no person
  /// when !person_present, its bystanders (one pose sequence each) and its blank regions.
  void WriteTakeImages(const std::filesystem::path& dir, const TakeScript& script,
                       const std::vector<dataset::TrackRow>& tracks,
                       const std::vector<BodyPose>& poses, dataset::FrameIndex* index,
                       const std::vector<std::vector<BodyPose>>& bystander_poses = {});

  const StereoCameraModel& camera() const { return camera_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  StereoCameraModel camera_;
  RenderOptions options_;
};

}  // namespace pointing::sim
