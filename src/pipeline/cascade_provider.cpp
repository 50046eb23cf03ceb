#include "pipeline/cascade_provider.h"

#include "common/check.h"
#include "hmm/cascade.h"
#include "hmm/model_io.h"

namespace pointing::pipeline {

namespace {

dataset::Phase ToDataset(hmm::Phase p) {
  switch (p) {
    case hmm::Phase::kMoveTo:
      return dataset::Phase::kMoveTo;
    case hmm::Phase::kPointTo:
      return dataset::Phase::kPointTo;
    case hmm::Phase::kNonGesture:
      break;
  }
  return dataset::Phase::kNonGesture;
}

dataset::Hand ToDataset(hmm::Hand h) {
  if (h == hmm::Hand::kLeft) return dataset::Hand::kLeft;
  if (h == hmm::Hand::kRight) return dataset::Hand::kRight;
  return dataset::Hand::kNone;
}

std::optional<Eigen::Vector3d> Finite(const dataset::OptionalPoint& p) {
  if (p && p->allFinite()) return *p;
  return std::nullopt;
}

std::unique_ptr<hmm::Cascade> Load(const std::filesystem::path& dir,
                                   const hmm::CascadeOptions& options) {
  auto stage1 = std::make_shared<const hmm::HemisphereModel>(
      hmm::LoadHemisphereModel(dir / hmm::kHemisphereFile));
  auto stage2 =
      std::make_shared<const hmm::SpottingModel>(hmm::LoadSpottingModel(dir / hmm::kSpottingFile));
  hmm::CascadeOptions online = options;
  online.output_window = false;  // the phase is all we need: no per-frame copy of the window
  return std::make_unique<hmm::Cascade>(std::move(stage1), std::move(stage2), online);
}

}  // namespace

hmm::BodyOptions BodyOptionsFor(const dataset::Scene& scene, hmm::BodyOptions base) {
  base.floor_point_camera = scene.floor_point;
  base.floor_normal_camera = scene.floor_normal.normalized();
  return base;
}

hmm::CascadeOptions CascadeOptionsFor(const dataset::Scene& scene, hmm::CascadeOptions base) {
  base.body = BodyOptionsFor(scene, base.body);
  return base;
}

CascadePhaseProvider::CascadePhaseProvider(const std::filesystem::path& models_dir,
                                           const hmm::CascadeOptions& options)
    : cascade_(Load(models_dir, options)) {}

CascadePhaseProvider::CascadePhaseProvider(const std::filesystem::path& models_dir,
                                           const dataset::Scene& scene,
                                           const hmm::CascadeOptions& options)
    : cascade_(Load(models_dir, CascadeOptionsFor(scene, options))) {}

CascadePhaseProvider::~CascadePhaseProvider() = default;

hmm::BodyFrame ToBodyFrame(const dataset::TrackRow& row) {
  hmm::BodyFrame frame;
  frame.time_s = row.time_s;
  frame.head_camera = Finite(row.head);
  frame.left_hand_camera = Finite(row.left_hand);
  frame.right_hand_camera = Finite(row.right_hand);
  frame.left_shoulder_camera = Finite(row.left_shoulder);
  frame.right_shoulder_camera = Finite(row.right_shoulder);
  frame.left_elbow_camera = Finite(row.left_elbow);
  frame.right_elbow_camera = Finite(row.right_elbow);
  return frame;
}

PhaseEstimate ToPhaseEstimate(const hmm::CascadeOutput& out) {
  PhaseEstimate e;
  e.phase = ToDataset(out.phase);
  e.pointing_hand = ToDataset(out.pointing_hand);
  e.mapped_hand_camera = out.mapped_hand_camera;
  e.mapped_hand_posterior_camera = out.mapped_hand_posterior_camera;
  e.shoulder_columns = out.shoulder_columns;
  if (out.body) {
    e.shoulder_camera = out.body->shoulder_camera;
    e.head_camera = out.body->head_camera;
    e.arm_length_m =
        out.body->arm_length_m > 0.0 ? std::optional(out.body->arm_length_m) : std::nullopt;
  }
  if (out.log_likelihoods) {
    e.log_likelihoods = std::array<double, 3>{(*out.log_likelihoods)[0], (*out.log_likelihoods)[1],
                                              (*out.log_likelihoods)[2]};
  }
  return e;
}

PhaseEstimate CascadePhaseProvider::Step(const dataset::TrackRow& row) {
  return ToPhaseEstimate(cascade_->Process(ToBodyFrame(row)));
}

}  // namespace pointing::pipeline
