// What SEPO's interface sees of one recognized frame: used by pointing-robot's
// `--confirm raise-other-hand` mode and by its end-to-end test (tests/sepo), so both feed it alike
// (header-only: the pipeline library does not link src/sepo).
#pragma once

#include "direction/ray.h"
#include "pipeline/recognizer.h"
#include "sepo/interface.h"

namespace pointing::pipeline {

/// Frame, time, tracked parts, cascade phase, pointing hand and ray of `recognized` (made from
/// `row`); the caller adds the images.
inline sepo::SepoFrame ToSepoFrame(const RecognizedFrame& recognized,
                                   const dataset::TrackRow& row) {
  sepo::SepoFrame f;
  f.frame = recognized.frame;
  f.time_s = recognized.time_s;
  f.body.parts = direction::BodyParts::FromTrackRow(row);
  f.body.phase = recognized.estimate.phase;
  f.body.pointing_hand = recognized.pointing_hand;
  f.ray_camera = recognized.ray_camera;
  return f;
}

}  // namespace pointing::pipeline
