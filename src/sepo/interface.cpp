#include "sepo/interface.h"

#include <cmath>
#include <stdexcept>

#include "capture/depth.h"
#include "common/check.h"

namespace pointing::sepo {

std::string_view ToString(SepoEventType type) {
  switch (type) {
    case SepoEventType::kSelectionConfirmed:
      return "selection_confirmed";
    case SepoEventType::kTracking:
      return "tracking";
    case SepoEventType::kTrackingLost:
      return "tracking_lost";
  }
  return "tracking";
}

bool SepoOptions::IsValid(std::string* why) const {
  std::string sub;
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!selection.IsValid(&sub)) return fail("selection: " + sub);
  if (!tracker.IsValid(&sub)) return fail("tracker: " + sub);
  if (!hit.IsValid(&sub)) return fail("hit: " + sub);
  if (cloud_stride_px < 1) return fail("cloud_stride_px must be >= 1");
  return true;
}

nlohmann::json ToJson(const SepoEvent& e, const std::optional<Eigen::Isometry3d>& X_robot_camera) {
  auto vec = [](const Eigen::Vector3d& v) {
    return nlohmann::json::array({std::round(v.x() * 1e4) / 1e4, std::round(v.y() * 1e4) / 1e4,
                                  std::round(v.z() * 1e4) / 1e4});
  };
  // Points and rays as in docs/events.md: {"camera": ..., "robot": ...} (robot with a pose).
  auto point = [&](const Eigen::Vector3d& p_camera) {
    nlohmann::json j = {{"camera", vec(p_camera)}};
    if (X_robot_camera) j["robot"] = vec(*X_robot_camera * p_camera);
    return j;
  };
  auto ray = [&](const direction::Ray& r) {
    nlohmann::json j = {{"camera", {{"origin", vec(r.origin)}, {"direction", vec(r.direction)}}}};
    if (X_robot_camera) {
      const direction::Ray rr = direction::Transform(*X_robot_camera, r);
      j["robot"] = {{"origin", vec(rr.origin)}, {"direction", vec(rr.direction)}};
    }
    return j;
  };
  nlohmann::json j;
  j["type"] = std::string(ToString(e.type));
  j["frame"] = e.frame;
  j["time_s"] = e.time_s;
  j["selection"] = e.selection;
  const char* key = e.type == SepoEventType::kSelectionConfirmed ? "hit" : "object";
  j[key] = e.p_camera ? point(*e.p_camera) : nlohmann::json(nullptr);
  if (e.type == SepoEventType::kSelectionConfirmed && e.ray_camera) j["ray"] = ray(*e.ray_camera);
  if (e.type == SepoEventType::kTrackingLost) j["reason"] = std::string(ToString(e.status));
  return j;
}

std::optional<direction::HitPoint> HitPointFromDepth(const cv::Mat& depth_m,
                                                     const StereoGeometry& camera,
                                                     const direction::Ray& ray,
                                                     const direction::HitPointOptions& options,
                                                     int stride_px) {
  POINTING_CHECK(depth_m.type() == CV_32FC1, "HitPointFromDepth: depth must be CV_32FC1");
  POINTING_CHECK(stride_px >= 1, "HitPointFromDepth: stride must be >= 1");
  std::vector<Eigen::Vector3f> cloud;
  cloud.reserve(static_cast<std::size_t>(depth_m.rows / stride_px + 1) *
                (depth_m.cols / stride_px + 1));
  for (int v = 0; v < depth_m.rows; v += stride_px) {
    const float* z = depth_m.ptr<float>(v);
    for (int u = 0; u < depth_m.cols; u += stride_px) {
      if (!(std::isfinite(z[u]) && z[u] > 0)) continue;
      cloud.push_back(camera.Backproject(u, v, z[u]).cast<float>());
    }
  }
  const direction::VoxelGrid grid(cloud, options.sphere_radius_m);
  return direction::FindHitPoint(grid, ray, options);
}

struct SepoInterface::Impl {
  StereoGeometry camera;
  SepoOptions options;
  SelectionStateMachine machine;
  ObjectTracker tracker;
  capture::DisparityEstimator stereo;
  std::optional<TrackStatus> failed;  // the tracker failed while the selection was held
  std::optional<Eigen::Vector3d> last_p;
  cv::Mat disparity, depth;

  Impl(const StereoGeometry& c, const SepoOptions& o)
      : camera(c), options(o), machine(o.selection), tracker(c, o.tracker), stereo([&] {
          capture::DisparityOptions d;
          d.num_disparities = o.tracker.num_disparities;
          d.block_size = o.tracker.block_size;
          return d;
        }()) {}

  // Depth for the hit point: the caller's, else SGBM over the whole pair.
  const cv::Mat* DepthOf(const TrackerImages& images) {
    if (!images.depth_m.empty()) return &images.depth_m;
    if (images.right_bgr.empty() || images.left_bgr.empty()) return nullptr;
    stereo.Compute(images.left_bgr, images.right_bgr, &disparity);
    depth.create(disparity.size(), CV_32FC1);
    const float fb = static_cast<float>(camera.focal_px * camera.baseline_m);
    for (int v = 0; v < disparity.rows; ++v) {
      const float* d = disparity.ptr<float>(v);
      float* z = depth.ptr<float>(v);
      for (int u = 0; u < disparity.cols; ++u)
        z[u] = std::isfinite(d[u]) && d[u] > 0.5f ? fb / d[u] : NAN;
    }
    return &depth;
  }

  SepoEvent Make(const SepoFrame& f, SepoEventType type, std::int64_t selection) const {
    SepoEvent e;
    e.type = type;
    e.frame = f.frame;
    e.time_s = f.time_s;
    e.selection = selection;
    return e;
  }

  void Lose(const SepoFrame& f, TrackStatus status, SepoOutput* out) {
    out->selection = machine.TrackingLost();
    SepoEvent e = Make(f, SepoEventType::kTrackingLost, out->selection.selections);
    e.status = status;
    e.p_camera = last_p;
    out->events.push_back(e);
    tracker.Stop();
    failed.reset();
  }

  SepoOutput Step(const SepoFrame& f) {
    SepoOutput out;
    const bool has_images = !f.images.left_bgr.empty();
    out.selection = machine.Step(f.body);
    const SelectionEvent event = out.selection.event;
    if (event == SelectionEvent::kSelectionConfirmed) {
      tracker.Stop();
      failed.reset();
      last_p.reset();
      SepoEvent e = Make(f, SepoEventType::kSelectionConfirmed, out.selection.selections);
      e.ray_camera = f.ray_camera;
      if (f.ray_camera && has_images) {
        if (const cv::Mat* d = DepthOf(f.images)) {
          out.hit =
              HitPointFromDepth(*d, camera, *f.ray_camera, options.hit, options.cloud_stride_px);
        }
      }
      if (out.hit) {
        e.p_camera = out.hit->p;
        // SEPO II.C: the tracker starts around the hit point; CamShift pulls it to the object.
        out.track = tracker.Start(f.images, out.hit->p);
        if (out.track->ok())
          last_p = out.track->p_camera;
        else
          failed = out.track->status;
      } else {
        failed = TrackStatus::kNoDepth;
      }
      out.events.push_back(e);
      return out;
    }
    if (tracker.tracking()) {
      if (has_images) {
        out.track = tracker.Update(f.images);
      } else {
        TrackResult none;
        none.status = TrackStatus::kCollapsed;  // no image: nothing to follow
        out.track = none;
        tracker.Stop();
      }
      if (out.track->ok()) {
        last_p = out.track->p_camera;
      } else {
        failed = out.track->status;
      }
    }
    if (machine.state() == SelectionState::kTracking) {
      if (failed) {
        Lose(f, *failed, &out);
      } else if (out.track && out.track->ok()) {
        SepoEvent e = Make(f, SepoEventType::kTracking, out.selection.selections);
        e.p_camera = out.track->p_camera;
        out.events.push_back(e);
      }
    }
    return out;
  }
};

SepoInterface::SepoInterface(const StereoGeometry& camera, const SepoOptions& options) {
  std::string why;
  POINTING_CHECK(options.IsValid(&why), "SepoOptions: " + why);
  impl_ = std::make_unique<Impl>(camera, options);
}
SepoInterface::~SepoInterface() = default;
SepoInterface::SepoInterface(SepoInterface&&) noexcept = default;
SepoInterface& SepoInterface::operator=(SepoInterface&&) noexcept = default;

SepoOutput SepoInterface::Step(const SepoFrame& frame) { return impl_->Step(frame); }
SelectionState SepoInterface::state() const { return impl_->machine.state(); }

}  // namespace pointing::sepo
