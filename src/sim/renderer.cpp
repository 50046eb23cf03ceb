#include "sim/renderer.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "capture/calibration.h"
#include "common/check.h"
#include "sim/simulator.h"

namespace pointing::sim {
namespace {

using Vec3f = Eigen::Vector3f;

enum class Material : std::uint8_t { kHead, kSkin, kShirt, kTrousers, kShoes };

struct Primitive {
  enum class Kind : std::uint8_t { kEllipsoid, kCapsule } kind = Kind::kCapsule;
  Material material = Material::kSkin;
  std::uint8_t mask = 0;
  std::uint8_t person = 0;                          // index into Impl::people
  Vec3f c = Vec3f::Zero();                          // ellipsoid centre
  Eigen::Matrix3f M = Eigen::Matrix3f::Identity();  // ellipsoid: offset -> unit-sphere coordinates
  Vec3f a = Vec3f::Zero(), b = Vec3f::Zero();       // capsule axis
  float r = 0;                                      // capsule radius
  Vec3f bc = Vec3f::Zero();                         // bounding sphere
  float br = 0;
};

// Lattice value noise in [0, 1] with smooth interpolation (Perlin's fade curve).
float Hash3(int x, int y, int z, std::uint32_t seed) {
  std::uint32_t h = seed ^ (static_cast<std::uint32_t>(x) * 73856093u) ^
                    (static_cast<std::uint32_t>(y) * 19349663u) ^
                    (static_cast<std::uint32_t>(z) * 83492791u);
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return static_cast<float>(h & 0xffffff) / 16777215.0f;
}

float ValueNoise(const Vec3f& p, std::uint32_t seed) {
  const float fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const int ix = static_cast<int>(fx), iy = static_cast<int>(fy), iz = static_cast<int>(fz);
  auto fade = [](float t) { return t * t * t * (t * (t * 6 - 15) + 10); };
  const float u = fade(p.x() - fx), v = fade(p.y() - fy), w = fade(p.z() - fz);
  auto lerp = [](float a, float b, float t) { return a + t * (b - a); };
  const float x00 = lerp(Hash3(ix, iy, iz, seed), Hash3(ix + 1, iy, iz, seed), u);
  const float x10 = lerp(Hash3(ix, iy + 1, iz, seed), Hash3(ix + 1, iy + 1, iz, seed), u);
  const float x01 = lerp(Hash3(ix, iy, iz + 1, seed), Hash3(ix + 1, iy, iz + 1, seed), u);
  const float x11 = lerp(Hash3(ix, iy + 1, iz + 1, seed), Hash3(ix + 1, iy + 1, iz + 1, seed), u);
  return lerp(lerp(x00, x10, v), lerp(x01, x11, v), w);
}

float Fbm(const Vec3f& p, std::uint32_t seed) {
  return 0.5f * ValueNoise(p, seed) + 0.3f * ValueNoise(2.03f * p, seed + 1) +
         0.2f * ValueNoise(4.01f * p, seed + 2);
}

// Ray-capsule intersection (I. Quilez), unit direction; -1 when missed.
float IntersectCapsule(const Vec3f& ro, const Vec3f& rd, const Vec3f& pa, const Vec3f& pb,
                       float r) {
  const Vec3f ba = pb - pa, oa = ro - pa;
  const float baba = ba.dot(ba), bard = ba.dot(rd), baoa = ba.dot(oa), rdoa = rd.dot(oa),
              oaoa = oa.dot(oa);
  const float a = baba - bard * bard;
  float b = baba * rdoa - baoa * bard;
  float c = baba * oaoa - baoa * baoa - r * r * baba;
  float h = b * b - a * c;
  if (h >= 0.0f) {
    const float t = (-b - std::sqrt(h)) / a;
    const float y = baoa + t * bard;
    if (y > 0.0f && y < baba) return t;
    const Vec3f oc = (y <= 0.0f) ? oa : Vec3f(ro - pb);
    b = rd.dot(oc);
    c = oc.dot(oc) - r * r;
    h = b * b - c;
    if (h > 0.0f) return -b - std::sqrt(h);
  }
  return -1.0f;
}

float IntersectEllipsoid(const Vec3f& ro, const Vec3f& rd, const Primitive& e) {
  const Vec3f o = e.M * (ro - e.c), d = e.M * rd;
  const float a = d.dot(d), b = o.dot(d), c = o.dot(o) - 1.0f;
  const float h = b * b - a * c;
  if (h < 0) return -1.0f;
  return (-b - std::sqrt(h)) / a;
}

struct Light {
  Vec3f direction;  // towards the light, unit
  float ambient = 0.35f, diffuse = 0.7f, exposure = 1.0f;
  Vec3f tint{1, 1, 1};  // colour temperature (RGB gains)
};

}  // namespace

struct Renderer::Impl {
  World world;
  StereoCameraModel camera;
  RenderOptions options;
  Rng rng;
  Light light;
  std::uint32_t texture_seed = 0;
  std::vector<Vec3f> ray_dirs;  // per pixel, unit, shared by both rectified cameras
  cv::Mat background[2];        // CV_8UC3 per camera
  cv::Mat background_depth[2];  // CV_32F ray distance
  cv::Mat background_mask;      // zeros
  cv::Mat face_photo_luma;      // CV_32F, face crop, mean skin = 1
  cv::Mat noise_pool;           // CV_16SC3, 2x the image, sensor noise
  // One person's looks: [0] the tracked person, then the bystanders.
  struct Appearance {
    Subject subject;
    Vec3f skin, shirt, trousers, hair;
    cv::Mat face_texture;  // CV_32FC3 RGB, tinted to the subject
  };
  std::vector<Appearance> people;
  const Vec3f shoes{0.06f, 0.05f, 0.05f};
  std::vector<Primitive> prims;
  // Face texture placement on the head (unit-sphere coordinates of the head ellipsoid).
  float face_half_width, face_half_height, face_center_y, hair_line;

  Impl(const World& w, const StereoCameraModel& cam, const RenderOptions& o, std::uint64_t seed)
      : world(w), camera(cam), options(o), rng(seed) {
    face_half_width = static_cast<float>(o.face_half_width);
    face_half_height = static_cast<float>(o.face_half_height);
    face_center_y = static_cast<float>(o.face_center_y);
    hair_line = static_cast<float>(o.hair_line);
    texture_seed = static_cast<std::uint32_t>(DeriveSeed(seed, {1}));
    // Illumination of this take.
    light.direction = Vec3f(static_cast<float>(rng.Uniform(-0.6, 0.6)),
                            static_cast<float>(rng.Uniform(-1.0, -0.5)),
                            static_cast<float>(rng.Uniform(-0.9, -0.3)))
                          .normalized();
    light.ambient = static_cast<float>(rng.Uniform(0.3, 0.45));
    light.diffuse = static_cast<float>(rng.Uniform(0.55, 0.8));
    light.exposure = static_cast<float>(rng.Uniform(o.min_exposure, o.max_exposure));
    const float warm = static_cast<float>(rng.Uniform(-0.08, 0.08));
    light.tint = Vec3f(1 + warm, 1, 1 - warm);
    const int W = cam.width_px, H = cam.height_px;
    ray_dirs.resize(static_cast<std::size_t>(W) * H);
    for (int v = 0; v < H; ++v) {
      for (int u = 0; u < W; ++u) {
        ray_dirs[static_cast<std::size_t>(v) * W + u] =
            Vec3f(static_cast<float>((u - cam.cx_px) / cam.focal_px),
                  static_cast<float>((v - cam.cy_px) / cam.focal_px), 1.0f)
                .normalized();
      }
    }
    LoadFace();
    RenderBackground();
    noise_pool.create(2 * H, 2 * W, CV_16SC3);
    cv::RNG cv_rng(DeriveSeed(seed, {2}));
    cv_rng.fill(noise_pool, cv::RNG::NORMAL, cv::Scalar::all(0),
                cv::Scalar::all(o.sensor_noise_sigma));
    background_mask = cv::Mat::zeros(H, W, CV_8U);
  }

  void LoadFace() {
    const cv::Mat photo = cv::imread(options.face_image.string(), cv::IMREAD_COLOR);
    if (photo.empty())
      throw FileError(options.face_image.string(), "", "cannot read the face image");
    cv::Mat gray;
    cv::cvtColor(photo, gray, cv::COLOR_BGR2GRAY);
    cv::Rect face(photo.cols / 4, photo.rows / 6, photo.cols / 2, photo.cols / 2);
    cv::CascadeClassifier cascade;
    if (cascade.load(options.face_cascade.string())) {
      std::vector<cv::Rect> faces;
      cascade.detectMultiScale(gray, faces, 1.1, 3, 0, cv::Size(40, 40));
      if (!faces.empty()) {
        face = *std::max_element(
            faces.begin(), faces.end(),
            [](const cv::Rect& a, const cv::Rect& b) { return a.area() < b.area(); });
      }
    }
    // The detected face box itself (eyebrows to chin); the head's own skin and hair frame it.
    const int side = static_cast<int>(options.face_crop_scale * face.width);
    cv::Rect crop(face.x + face.width / 2 - side / 2, face.y + face.height / 2 - side / 2, side,
                  side);
    crop &= cv::Rect(0, 0, photo.cols, photo.rows);
    cv::Mat luma;
    gray(crop).convertTo(luma, CV_32F, 1.0 / 255.0);
    cv::resize(luma, luma, cv::Size(128, 128), 0, 0, cv::INTER_AREA);
    // Normalise by the cheeks' brightness so the mean skin equals the subject's tone.
    const double cheeks = 0.5 * (cv::mean(luma(cv::Rect(18, 62, 24, 20)))[0] +
                                 cv::mean(luma(cv::Rect(86, 62, 24, 20)))[0]);
    face_photo_luma = luma / std::max(0.05, cheeks);
  }

  Vec3f SurfaceAlbedo(const Vec3f& p, int surface) const {
    // surface: 0..5 walls/floor/ceiling (x-, x+, ceiling, floor, z-, z+), 6+ decoration boxes.
    const std::uint32_t s = texture_seed;
    if (surface == 3) {  // floor: planks along x, 15 cm wide, with grain
      const int plank = static_cast<int>(std::floor(p.z() / 0.15f));
      const float shade = 0.75f + 0.25f * Hash3(plank, 0, 7, s);
      const float grain = 0.85f + 0.15f * ValueNoise(Vec3f(p.x() * 3.0f, 0, p.z() * 60.0f), s + 3);
      const float gap = std::abs(p.z() / 0.15f - std::round(p.z() / 0.15f)) < 0.03f ? 0.5f : 1.0f;
      return Vec3f(0.55f, 0.38f, 0.22f) * shade * grain * gap;
    }
    if (surface == 2)
      return Vec3f(0.85f, 0.85f, 0.82f) * (0.92f + 0.08f * ValueNoise(p * 4.0f, s + 5));
    if (surface < 6) {  // painted walls with a wallpaper pattern and blotches (stereo texture)
      const Vec3f paint = surface == 5 ? Vec3f(0.78f, 0.72f, 0.6f) : Vec3f(0.7f, 0.75f, 0.72f);
      const float pattern = 0.8f + 0.2f * Fbm(p * 12.0f, s + 7);
      const float blotch = 0.9f + 0.1f * ValueNoise(p * 1.5f, s + 9);
      return paint * pattern * blotch;
    }
    // Boxes: per-box colour with a strong texture.
    const int k = surface - 6;
    const Vec3f base(0.25f + 0.6f * Hash3(k, 1, 0, s), 0.25f + 0.6f * Hash3(k, 2, 0, s),
                     0.25f + 0.6f * Hash3(k, 3, 0, s));
    return base * (0.6f + 0.4f * Fbm(p * 18.0f, s + 11 + k));
  }

  Vec3f Shade(const Vec3f& albedo, const Vec3f& normal) const {
    const float lambert = std::max(0.0f, normal.dot(light.direction));
    return albedo.cwiseProduct(light.tint) *
           ((light.ambient + light.diffuse * lambert) * light.exposure);
  }

  static cv::Vec3b ToBgr(const Vec3f& rgb) {
    auto q = [](float x) {
      return static_cast<std::uint8_t>(std::clamp(x * 255.0f + 0.5f, 0.0f, 255.0f));
    };
    return cv::Vec3b(q(rgb.z()), q(rgb.y()), q(rgb.x()));
  }

  void RenderBackground() {
    const Room& room = world.room;
    // Boxes the camera sees: the scene's objects plus furniture at the far end of the room.
    std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> boxes;
    for (const auto& o : world.scene.objects) boxes.emplace_back(o.center, o.size);
    const double fy = room.floor_y(), fz = room.max_z();
    boxes.push_back({{-1.2, fy - 0.4, fz - 0.45}, {1.8, 0.8, 0.9}});   // sofa
    boxes.push_back({{1.4, fy - 0.9, fz - 0.2}, {0.9, 1.8, 0.4}});     // shelf
    boxes.push_back({{0.3, fy - 1.0, fz - 0.02}, {0.9, 2.0, 0.04}});   // door
    boxes.push_back({{-0.6, fy - 1.5, fz - 0.02}, {0.8, 0.6, 0.03}});  // painting
    boxes.push_back({{1.9, fy - 0.35, fz - 1.5}, {0.5, 0.7, 0.5}});    // chair
    const int W = camera.width_px, H = camera.height_px;
    for (int cam = 0; cam < 2; ++cam) {
      background[cam].create(H, W, CV_8UC3);
      background_depth[cam].create(H, W, CV_32F);
      const Eigen::Vector3d origin(cam == 0 ? 0.0 : camera.baseline_m, 0, 0);
      for (int v = 0; v < H; ++v) {
        for (int u = 0; u < W; ++u) {
          const Eigen::Vector3d d = ray_dirs[static_cast<std::size_t>(v) * W + u].cast<double>();
          const Eigen::Vector3d hit_room = room.Intersect(origin, d);
          double t = (hit_room - origin).norm();
          int surface = 0;
          Eigen::Vector3d normal;
          const double eps = 1e-6;
          if (std::abs(hit_room.x() - room.min_x()) < eps)
            surface = 0, normal = {1, 0, 0};
          else if (std::abs(hit_room.x() - room.max_x()) < eps)
            surface = 1, normal = {-1, 0, 0};
          else if (std::abs(hit_room.y() - room.ceiling_y()) < eps)
            surface = 2, normal = {0, 1, 0};
          else if (std::abs(hit_room.y() - room.floor_y()) < eps)
            surface = 3, normal = {0, -1, 0};
          else if (std::abs(hit_room.z() - room.min_z()) < eps)
            surface = 4, normal = {0, 0, 1};
          else
            surface = 5, normal = {0, 0, -1};
          for (std::size_t k = 0; k < boxes.size(); ++k) {
            const auto tb = IntersectBox(boxes[k].first, boxes[k].second, origin, d);
            if (tb && *tb > 1e-6 && *tb < t) {
              t = *tb;
              surface = 6 + static_cast<int>(k);
              const Eigen::Vector3d p = origin + t * d;
              const Eigen::Vector3d q = (p - boxes[k].first).cwiseQuotient(0.5 * boxes[k].second);
              int axis = 0;
              q.cwiseAbs().maxCoeff(&axis);
              normal = Eigen::Vector3d::Zero();
              normal[axis] = q[axis] > 0 ? 1 : -1;
            }
          }
          const Vec3f p = (origin + t * d).cast<float>();
          background[cam].at<cv::Vec3b>(v, u) =
              ToBgr(Shade(SurfaceAlbedo(p, surface), normal.cast<float>()));
          background_depth[cam].at<float>(v, u) = static_cast<float>(t);
        }
      }
    }
  }

  Appearance MakeAppearance(const Subject& s) const {
    Appearance a;
    a.subject = s;
    a.skin = s.skin_rgb.cast<float>();
    a.shirt = s.shirt_rgb.cast<float>();
    a.trousers = s.trousers_rgb.cast<float>();
    a.hair = s.hair_rgb.cast<float>();
    const Vec3f& skin = a.skin;
    cv::Mat& face_texture = a.face_texture;
    face_texture.create(face_photo_luma.size(), CV_32FC3);
    for (int y = 0; y < face_photo_luma.rows; ++y) {
      for (int x = 0; x < face_photo_luma.cols; ++x) {
        const float l = face_photo_luma.at<float>(y, x);
        face_texture.at<cv::Vec3f>(y, x) =
            cv::Vec3f(std::min(1.0f, l * skin.x()), std::min(1.0f, l * skin.y()),
                      std::min(1.0f, l * skin.z()));
      }
    }
    return a;
  }

  static Vec3f SampleFace(const cv::Mat& face_texture, float tu, float tv) {
    const float x = tu * (face_texture.cols - 1), y = tv * (face_texture.rows - 1);
    const int x0 = std::clamp(static_cast<int>(x), 0, face_texture.cols - 2);
    const int y0 = std::clamp(static_cast<int>(y), 0, face_texture.rows - 2);
    const float fx = x - x0, fy = y - y0;
    auto at = [&](int yy, int xx) {
      const cv::Vec3f& c = face_texture.at<cv::Vec3f>(yy, xx);
      return Vec3f(c[0], c[1], c[2]);
    };
    return (1 - fy) * ((1 - fx) * at(y0, x0) + fx * at(y0, x0 + 1)) +
           fy * ((1 - fx) * at(y0 + 1, x0) + fx * at(y0 + 1, x0 + 1));
  }

  void AddCapsule(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double r, Material m,
                  std::uint8_t mask) {
    Primitive p;
    p.person = building_person;
    p.kind = Primitive::Kind::kCapsule;
    p.material = m;
    p.mask = mask;
    p.a = a.cast<float>();
    p.b = b.cast<float>();
    p.r = static_cast<float>(r);
    p.bc = 0.5f * (p.a + p.b);
    p.br = 0.5f * (p.b - p.a).norm() + p.r;
    prims.push_back(p);
  }

  void AddEllipsoid(const Eigen::Vector3d& c, const Eigen::Matrix3d& axes,
                    const Eigen::Vector3d& radii, Material m, std::uint8_t mask) {
    Primitive p;
    p.person = building_person;
    p.kind = Primitive::Kind::kEllipsoid;
    p.material = m;
    p.mask = mask;
    p.c = c.cast<float>();
    // Rows: axis_i / radius_i, so M (x - c) is in unit-sphere coordinates.
    for (int i = 0; i < 3; ++i)
      p.M.row(i) = (axes.col(i).normalized() / radii[i]).transpose().cast<float>();
    p.bc = p.c;
    p.br = static_cast<float>(radii.maxCoeff());
    prims.push_back(p);
  }

  // Appends the primitives of people[person] in `pose`; a bystander's pixels are all labelled
  // kMaskOtherPerson.
  void BuildPrimitives(const BodyPose& pose, std::uint8_t person) {
    building_person = person;
    const std::size_t first = prims.size();
    const double k = people[person].subject.height_m / 1.75;
    const Eigen::Matrix3d& R = pose.R_body;
    AddEllipsoid(pose.head_center, pose.R_head, pose.head_radii, Material::kHead, kMaskFace);
    AddCapsule(pose.neck, pose.head_center - 0.05 * k * R.col(1), 0.05 * k, Material::kSkin,
               kMaskNeck);
    AddEllipsoid(0.5 * (pose.chest + pose.neck) - 0.03 * k * R.col(1), R,
                 Eigen::Vector3d(0.19, 0.2, 0.11) * k, Material::kShirt, kMaskBody);
    AddEllipsoid(0.5 * (pose.chest + pose.pelvis), R, Eigen::Vector3d(0.16, 0.22, 0.1) * k,
                 Material::kShirt, kMaskBody);
    AddEllipsoid(pose.pelvis, R, Eigen::Vector3d(0.17, 0.12, 0.1) * k, Material::kTrousers,
                 kMaskBody);
    for (const ArmPose* arm : {&pose.left, &pose.right}) {
      const std::uint8_t hand_mask = arm == &pose.left ? kMaskLeftHand : kMaskRightHand;
      AddCapsule(arm->shoulder, arm->elbow, 0.048 * k, Material::kShirt, kMaskBody);
      AddCapsule(arm->elbow, arm->wrist, 0.038 * k, Material::kShirt, kMaskBody);
      // Hand: the fist around the centroid and the index finger out to the fingertip.
      const Eigen::Vector3d dir = (arm->fingertip - arm->wrist).normalized();
      const Eigen::Vector3d palm_end = arm->wrist + 0.55 * (arm->fingertip - arm->wrist);
      const Eigen::Vector3d shift = arm->hand - (arm->wrist + 0.35 * (arm->fingertip - arm->wrist));
      AddCapsule(arm->wrist + 0.3 * shift, palm_end + shift, 0.036 * k, Material::kSkin, hand_mask);
      AddCapsule(palm_end - 0.02 * dir, arm->fingertip - 0.008 * dir, 0.009 * k, Material::kSkin,
                 hand_mask);
    }
    for (const auto& [hip, knee, ankle] :
         {std::tuple{pose.left_hip, pose.left_knee, pose.left_ankle},
          std::tuple{pose.right_hip, pose.right_knee, pose.right_ankle}}) {
      AddCapsule(hip, knee, 0.07 * k, Material::kTrousers, kMaskBody);
      AddCapsule(knee, ankle, 0.052 * k, Material::kTrousers, kMaskBody);
      AddCapsule(ankle, ankle + 0.2 * k * R.col(2) + 0.03 * R.col(1), 0.04 * k, Material::kShoes,
                 kMaskBody);
    }
    // Hair: a cap over the top and back of the head is part of the head shading (Material kHead).
    if (person > 0) {
      for (std::size_t i = first; i < prims.size(); ++i) prims[i].mask = kMaskOtherPerson;
    }
  }

  // *photo_weight: how much of the face photo is used (its own shading is baked in).
  Vec3f HeadAlbedo(const BodyPose& pose, const Appearance& look, const Vec3f& p, bool* is_hair,
                   float* photo_weight) const {
    const Vec3f& hair = look.hair;
    const Vec3f& skin = look.skin;
    *photo_weight = 0.0f;
    const Eigen::Matrix3f Rh = pose.R_head.cast<float>();
    const Vec3f q = Rh.transpose() * (p - pose.head_center.cast<float>());
    const Eigen::Vector3f radii = pose.head_radii.cast<float>();
    const float x = q.x() / radii.x(), y = q.y() / radii.y(), z = q.z() / radii.z();
    // Hair over the top and the back of the head.
    *is_hair = (y > hair_line - 0.25f * std::max(0.0f, -z)) || (z < -0.35f && y > -0.55f);
    if (*is_hair) return hair * (0.8f + 0.2f * ValueNoise(p * 300.0f, texture_seed + 21));
    const float tu = 0.5f - 0.5f * x / face_half_width;  // the person's right is the photo's left
    const float tv = 0.5f - 0.5f * (y - face_center_y) / face_half_height;
    const float ru = 2 * tu - 1, rv = 2 * tv - 1;
    const float r = std::sqrt(ru * ru + rv * rv);
    if (z > 0.2f && r < 1.0f) {
      // Fade the photo into the head's skin towards the edge of the box (hides its corners).
      const float w =
          std::clamp((z - 0.2f) / 0.3f, 0.0f, 1.0f) * std::clamp((1.0f - r) / 0.25f, 0.0f, 1.0f);
      *photo_weight = w;
      return w * SampleFace(look.face_texture, tu, tv) + (1 - w) * skin;
    }
    return skin;
  }

  // poses[i] is people[i]'s pose (nullptr: not in the room); `blanks` are the textureless
  // regions active in this frame.
  void Render(const std::vector<const BodyPose*>& poses, const std::vector<BlankRegion>& blanks,
              RenderedFrame* out) {
    prims.clear();
    for (std::size_t i = 0; i < poses.size() && i < people.size(); ++i) {
      if (poses[i] != nullptr) BuildPrimitives(*poses[i], static_cast<std::uint8_t>(i));
    }
    const int W = camera.width_px, H = camera.height_px;
    const float f = static_cast<float>(camera.focal_px);
    for (int cam = 0; cam < 2; ++cam) {
      cv::Mat image = background[cam].clone();
      cv::Mat depth = background_depth[cam].clone();
      cv::Mat* mask = nullptr;
      if (cam == 0) {
        out->mask = background_mask.clone();
        mask = &out->mask;
      }
      const Vec3f origin(cam == 0 ? 0.0f : static_cast<float>(camera.baseline_m), 0, 0);
      for (const Primitive& prim : prims) {
        const Vec3f c = prim.bc - origin;
        if (c.z() - prim.br < 0.05f) continue;
        const float cu = static_cast<float>(camera.cx_px) + f * c.x() / c.z();
        const float cv_ = static_cast<float>(camera.cy_px) + f * c.y() / c.z();
        const float rad = 1.25f * f * prim.br / (c.z() - prim.br) + 2.0f;
        const int u0 = std::max(0, static_cast<int>(cu - rad)),
                  u1 = std::min(W - 1, static_cast<int>(cu + rad));
        const int v0 = std::max(0, static_cast<int>(cv_ - rad)),
                  v1 = std::min(H - 1, static_cast<int>(cv_ + rad));
        for (int v = v0; v <= v1; ++v) {
          float* drow = depth.ptr<float>(v);
          cv::Vec3b* irow = image.ptr<cv::Vec3b>(v);
          std::uint8_t* mrow = mask ? mask->ptr<std::uint8_t>(v) : nullptr;
          for (int u = u0; u <= u1; ++u) {
            const Vec3f& rd = ray_dirs[static_cast<std::size_t>(v) * W + u];
            const float t = prim.kind == Primitive::Kind::kCapsule
                                ? IntersectCapsule(origin, rd, prim.a, prim.b, prim.r)
                                : IntersectEllipsoid(origin, rd, prim);
            if (t <= 0.0f || t >= drow[u]) continue;
            drow[u] = t;
            const Vec3f p = origin + t * rd;
            Vec3f normal;
            if (prim.kind == Primitive::Kind::kCapsule) {
              const Vec3f ba = prim.b - prim.a;
              const float s = std::clamp((p - prim.a).dot(ba) / ba.dot(ba), 0.0f, 1.0f);
              normal = (p - (prim.a + s * ba)).normalized();
            } else {
              normal = (prim.M.transpose() * (prim.M * (p - prim.c))).normalized();
            }
            Vec3f albedo = Vec3f::Zero();
            std::uint8_t label = prim.mask;
            const Appearance& look = people[prim.person];
            const BodyPose& pose = *poses[prim.person];
            switch (prim.material) {
              case Material::kHead: {
                bool is_hair = false;
                float photo = 0.0f;
                albedo = HeadAlbedo(pose, look, p, &is_hair, &photo);
                if (is_hair && label == kMaskFace) label = kMaskBody;
                // The photo carries the face's own shading: light it as one surface facing
                // the head's forward direction, so shading is not applied twice.
                if (photo > 0) {
                  normal = ((1 - photo) * normal + photo * pose.R_head.col(2).cast<float>())
                               .normalized();
                }
                break;
              }
              case Material::kSkin:
                albedo = look.skin;
                break;
              case Material::kShirt:
                albedo = look.shirt * (0.85f + 0.15f * ValueNoise(p * 80.0f, texture_seed + 31));
                break;
              case Material::kTrousers:
                albedo = look.trousers * (0.85f + 0.15f * ValueNoise(p * 80.0f, texture_seed + 37));
                break;
              case Material::kShoes:
                albedo = shoes;
                break;
            }
            irow[u] = ToBgr(Shade(albedo, normal));
            if (mrow) mrow[u] = label;
          }
        }
      }
      if (cam == 0) {
        // Ray distance -> depth along the optical axis.
        out->depth_m.create(H, W, CV_32F);
        for (int v = 0; v < H; ++v) {
          const float* t = depth.ptr<float>(v);
          float* z = out->depth_m.ptr<float>(v);
          for (int u = 0; u < W; ++u)
            z[u] = t[u] * ray_dirs[static_cast<std::size_t>(v) * W + u].z();
        }
      }
      if (options.blur_sigma_px > 0)
        cv::GaussianBlur(image, image, cv::Size(3, 3), options.blur_sigma_px);
      // Sensor noise: a random window of the take's noise pool.
      const int ox = rng.Int(0, W - 1), oy = rng.Int(0, H - 1);
      cv::Mat noisy;
      cv::add(image, noise_pool(cv::Rect(ox, oy, W, H)), noisy, cv::noArray(), CV_8UC3);
      for (const BlankRegion& b : blanks) Blank(b, cam, depth, &noisy, mask);
      (cam == 0 ? out->left : out->right) = noisy;
    }
  }

  // A flat grey rectangle: all of it, or only where no person was cast (depth of the room).
  void Blank(const BlankRegion& b, int cam, const cv::Mat& depth, cv::Mat* image,
             cv::Mat* mask) const {
    const int W = camera.width_px, H = camera.height_px;
    const int u0 = std::clamp(static_cast<int>(std::lround(b.u0 * W)), 0, W);
    const int u1 = std::clamp(static_cast<int>(std::lround(b.u1 * W)), 0, W);
    const int v0 = std::clamp(static_cast<int>(std::lround(b.v0 * H)), 0, H);
    const int v1 = std::clamp(static_cast<int>(std::lround(b.v1 * H)), 0, H);
    const auto grey = static_cast<std::uint8_t>(std::clamp(b.grey, 0, 255));
    for (int v = v0; v < v1; ++v) {
      const float* d = depth.ptr<float>(v);
      const float* room = background_depth[cam].ptr<float>(v);
      cv::Vec3b* px = image->ptr<cv::Vec3b>(v);
      for (int u = u0; u < u1; ++u) {
        if (b.background_only && d[u] < room[u]) continue;  // a person is in front
        px[u] = cv::Vec3b(grey, grey, grey);
        if (mask != nullptr && !b.background_only) mask->at<std::uint8_t>(v, u) = kMaskNoTexture;
      }
    }
  }

  std::uint8_t building_person = 0;
};

Renderer::Renderer(const World& world, const StereoCameraModel& camera,
                   const RenderOptions& options, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(world, camera, options, seed)),
      camera_(camera),
      options_(options) {}

Renderer::~Renderer() = default;

void Renderer::SetSubject(const Subject& subject) {
  impl_->people.resize(1);
  impl_->people[0] = impl_->MakeAppearance(subject);
}

void Renderer::SetBystanders(const std::vector<Subject>& bystanders) {
  POINTING_CHECK(!impl_->people.empty(),
                 "Renderer::SetSubject must be called before SetBystanders");
  impl_->people.resize(1);
  for (const Subject& s : bystanders) impl_->people.push_back(impl_->MakeAppearance(s));
}

void Renderer::Render(const BodyPose& pose, RenderedFrame* frame) {
  POINTING_CHECK(!impl_->people.empty(), "Renderer::SetSubject must be called before Render");
  impl_->Render({&pose}, {}, frame);
}

void Renderer::RenderScene(const BodyPose* pose, const std::vector<const BodyPose*>& bystanders,
                           const std::vector<BlankRegion>& blanks, RenderedFrame* frame) {
  POINTING_CHECK(!impl_->people.empty(), "Renderer::SetSubject must be called before Render");
  POINTING_CHECK(bystanders.size() + 1 == impl_->people.size(),
                 "one bystander pose per SetBystanders subject");
  std::vector<const BodyPose*> poses = {pose};
  poses.insert(poses.end(), bystanders.begin(), bystanders.end());
  impl_->Render(poses, blanks, frame);
}

void Renderer::WriteTakeImages(const std::filesystem::path& dir, const TakeScript& script,
                               const std::vector<dataset::TrackRow>& tracks,
                               const std::vector<BodyPose>& poses, dataset::FrameIndex* index,
                               const std::vector<std::vector<BodyPose>>& bystander_poses) {
  POINTING_CHECK(tracks.size() == poses.size(), "one pose per track row");
  POINTING_CHECK(bystander_poses.size() == script.bystanders.size(),
                 "one pose sequence per bystander");
  for (const auto& b : bystander_poses)
    POINTING_CHECK(b.size() == poses.size(), "one pose per frame");
  SetSubject(script.subject);
  std::vector<Subject> others;
  for (const TakeScript& b : script.bystanders) others.push_back(b.subject);
  SetBystanders(others);
  for (const char* sub : {"left", "right", "masks"}) std::filesystem::create_directories(dir / sub);
  const std::string ext = options_.image_format == "jpg" ? ".jpg" : ".png";
  std::vector<int> params;
  if (ext == ".jpg")
    params = {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality};
  else
    params = {cv::IMWRITE_PNG_COMPRESSION, options_.png_compression};
  const std::vector<int> mask_params = {cv::IMWRITE_PNG_COMPRESSION, 9};
  index->rgbd = false;
  index->rows.clear();
  RenderedFrame frame;
  std::vector<const BodyPose*> bystanders(bystander_poses.size());
  std::vector<BlankRegion> blanks;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    for (std::size_t b = 0; b < bystanders.size(); ++b) bystanders[b] = &bystander_poses[b][k];
    blanks.clear();
    for (const BlankRegion& b : script.blanks) {
      if (tracks[k].time_s >= b.t0 && tracks[k].time_s < b.t1) blanks.push_back(b);
    }
    RenderScene(script.person_present ? &poses[k] : nullptr, bystanders, blanks, &frame);
    char name[32];
    std::snprintf(name, sizeof(name), "%06lld", static_cast<long long>(tracks[k].frame));
    const std::string left = "left/" + std::string(name) + ext,
                      right = "right/" + std::string(name) + ext;
    if (!cv::imwrite((dir / left).string(), frame.left, params) ||
        !cv::imwrite((dir / right).string(), frame.right, params)) {
      throw FileError((dir / left).string(), "", "cannot write the image");
    }
    if (options_.write_masks) {
      const auto mask_path = dir / ("masks/" + std::string(name) + ".png");
      if (!cv::imwrite(mask_path.string(), frame.mask, mask_params)) {
        throw FileError(mask_path.string(), "", "cannot write the mask");
      }
    }
    index->rows.push_back({tracks[k].frame, tracks[k].time_s, left, right});
  }
}

void Simulator::RenderTake(const std::filesystem::path& dir, const SimulatedTake& simulated,
                           dataset::Take* take) const {
  RenderOptions render_options;
  render_options.image_format = options_.image_format;
  render_options.jpeg_quality = options_.jpeg_quality;
  const std::uint64_t seed =
      DeriveSeed(options_.seed, {0x52454e44ULL /*REND*/,
                                 static_cast<std::uint64_t>(simulated.script.subject.index),
                                 std::hash<std::string>{}(simulated.script.name)});
  Renderer renderer(world_, camera_, render_options, seed);
  dataset::FrameIndex index;
  renderer.WriteTakeImages(dir, simulated.script, simulated.take.tracks, simulated.poses, &index,
                           simulated.bystander_poses);
  take->frames = index;
  capture::SaveCalibration(dir / "calibration.yml", camera_.ToCalibration());
  take->has_calibration = true;
}

}  // namespace pointing::sim
