// Synthetic track-level takes for the pipeline tests.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "dataset/types.h"

namespace pointing::pipeline {

using dataset::Hand;
using dataset::Phase;
using dataset::Task;

inline dataset::Scene ExampleScene() {
  dataset::Scene s;  // the recording format's example (issue 2), floor 1.3 m below the lens
  s.camera_pose = dataset::CameraPose{1.3, 0.0};
  dataset::SceneObject tv;
  tv.id = "tv";
  tv.kind = dataset::SceneObject::Kind::kScreen;
  tv.center = {1.6, 0.0, 0.8};
  tv.size = {0.9, 0.55, 0.05};
  s.objects.push_back(tv);
  dataset::SceneObject frame;
  frame.id = "picture_frame";
  frame.center = {-2.2, -0.5, 2.0};
  frame.size = {0.03, 0.3, 0.4};
  s.objects.push_back(frame);
  return s;
}

// A person at z = 3 m facing the camera points with the right hand (camera -x side) at `target`,
// with the hand's centroid on the eye-target line (so head_hand is exact) at 0.6 m from the
// shoulder: 10 rest frames, 5 move_to, 10 point_to, 5 rest, at 10 frames/s.
struct SyntheticTake {
  std::vector<dataset::TrackRow> tracks;
  std::vector<dataset::LabelRow> labels;
};

inline SyntheticTake Take(const Eigen::Vector3d& target, Task task, const std::string& id,
                          std::int64_t first_frame = 0) {
  SyntheticTake t;
  const Eigen::Vector3d head(0.1, -0.35, 3.0), shoulder = head + Eigen::Vector3d(-0.17, 0.22, 0.08);
  const Eigen::Vector3d rest = shoulder + Eigen::Vector3d(-0.05, 0.6, 0.0);
  // The point on the head->target line at 0.6 m from the shoulder.
  const Eigen::Vector3d d = (target - head).normalized();
  const double b = d.dot(head - shoulder), c = (head - shoulder).squaredNorm() - 0.36;
  const Eigen::Vector3d pointing = head + (-b + std::sqrt(b * b - c)) * d;
  for (int i = 0; i < 30; ++i) {
    const std::int64_t f = first_frame + i;
    dataset::TrackRow row;
    row.frame = f;
    row.time_s = f * 0.1;
    row.head = head;
    row.left_hand = head + Eigen::Vector3d(0.2, 0.8, 0.0);
    Phase phase = Phase::kNonGesture;
    double s = 0.0;
    if (i >= 10 && i < 15) {
      phase = Phase::kMoveTo;
      s = (i - 9) / 5.0;
    } else if (i >= 15 && i < 25) {
      phase = Phase::kPointTo;
      s = 1.0;
    }
    row.right_hand = rest + s * (pointing - rest);
    t.tracks.push_back(row);
    dataset::LabelRow l;
    l.frame = f;
    l.phase = phase;
    if (phase != Phase::kNonGesture) {
      l.task = task;
      l.target = id;
      l.target_point = target;
      l.hand = Hand::kRight;
      l.scale = dataset::Scale::kLarge;
    }
    t.labels.push_back(l);
  }
  return t;
}

}  // namespace pointing::pipeline
