// Tiny hand-made labelled takes for the runner tests: a person facing the camera at 3 m raises
// the right hand onto the line from the head to a scene object and holds it there, so the
// head-hand ray points exactly at the target (its error is 0 by construction).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "dataset/types.h"

namespace pointing::eval::testing {

inline dataset::Scene TestScene() {
  dataset::Scene scene;  // floor 1.3 m below the camera (the format's default)
  const auto box = [](const char* id, Eigen::Vector3d c) {
    dataset::SceneObject o;
    o.id = id;
    o.center = c;
    o.size = Eigen::Vector3d(0.3, 0.3, 0.3);
    return o;
  };
  scene.objects = {box("shelf", {-1.6, -0.2, 1.2}), box("plant", {1.4, 0.9, 1.5}),
                   box("lamp", {0.9, -0.6, 0.8})};
  return scene;
}

/// A take of `gestures` gestures (rest 2 s, move_to 0.6 s, point_to 1.2 s, return 0.6 s), 10
/// frames/s, with a little seeded tracking jitter (1 cm).
inline dataset::Take MakeTake(const std::string& subject, const std::string& name, unsigned seed,
                              int gestures = 3, double x0 = 0.0) {
  const dataset::Scene scene = TestScene();
  std::mt19937 rng(seed);
  std::normal_distribution<double> jitter(0.0, 0.01);
  auto noisy = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(p.x() + jitter(rng), p.y() + jitter(rng), p.z() + jitter(rng));
  };
  const Eigen::Vector3d head(x0, -0.35, 3.0);
  const Eigen::Vector3d right_shoulder = head + Eigen::Vector3d(-0.17, 0.22, 0.08);
  const Eigen::Vector3d left_shoulder = head + Eigen::Vector3d(0.17, 0.22, 0.08);
  const Eigen::Vector3d right_rest = right_shoulder + Eigen::Vector3d(0, 0.6, -0.05);
  const Eigen::Vector3d left_rest = left_shoulder + Eigen::Vector3d(0, 0.6, -0.05);

  dataset::Take take;
  take.subject = subject;
  take.name = name;
  take.labels.emplace();
  const double fps = 10.0;
  const double rest = 2.0, move = 0.6, hold = 1.2, back = 0.6;
  const double period = rest + move + hold + back;
  const int frames = static_cast<int>(std::lround((gestures * period + rest) * fps));
  for (int i = 0; i < frames; ++i) {
    const double t = i / fps;
    const int g = std::min(static_cast<int>(t / period), gestures - 1);
    const double u = t - g * period;
    const auto& target = scene.objects[(g + seed) % scene.objects.size()];
    const Eigen::Vector3d aim = head + 0.62 * (target.center - head).normalized();
    dataset::LabelRow label;
    label.frame = i;
    Eigen::Vector3d hand = right_rest;
    if (t < gestures * period && u >= rest) {
      label.task = dataset::Task::kTargetSelection;
      label.target = target.id;
      label.target_point = target.center;
      label.hand = dataset::Hand::kRight;
      label.scale = dataset::Scale::kLarge;
      label.gesture = g;
      if (u < rest + move) {
        const double s = (u - rest) / move;
        label.phase = dataset::Phase::kMoveTo;
        hand = right_rest + s * (aim - right_rest);
      } else if (u < rest + move + hold) {
        label.phase = dataset::Phase::kPointTo;
        hand = aim;
      } else {
        const double s = (u - rest - move - hold) / back;
        label.phase = dataset::Phase::kNonGesture;
        hand = aim + s * (right_rest - aim);
        label = dataset::LabelRow{};
        label.frame = i;
      }
    }
    dataset::TrackRow row;
    row.frame = i;
    row.time_s = t;
    row.head = head;  // exact, so the head-hand ray of a held gesture passes the target centre
    // The pointing hand of a held gesture is placed exactly: the head-hand ray hits the target.
    row.right_hand = label.phase == dataset::Phase::kPointTo ? hand : noisy(hand);
    row.left_hand = noisy(left_rest);
    take.tracks.push_back(row);
    take.labels->push_back(label);
  }
  return take;
}

/// A dataset of `subjects` subjects (s1, s2, ...) with `takes` takes each, in memory.
inline dataset::Dataset MakeDataset(int subjects, int takes = 2) {
  dataset::Dataset data;
  data.root = "synthetic";
  data.scene = TestScene();
  for (int s = 1; s <= subjects; ++s) {
    for (int k = 1; k <= takes; ++k) {
      std::string subject = "s", name = "take_";
      subject.append(std::to_string(s));
      name.append(std::to_string(k));
      dataset::Take take =
          MakeTake(subject, name, static_cast<unsigned>(10 * s + k), 3, 0.3 * (s - 2));
      take.dir = std::string("synthetic/") + subject + "/" + take.name;
      data.takes.push_back(std::move(take));
    }
  }
  return data;
}

}  // namespace pointing::eval::testing
