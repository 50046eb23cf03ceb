// The simulator: draws people and their takes from one seed and writes a dataset in the
// recording format (scene.yml + <subject>/<take>/ with tracks.csv, tracks_gt.csv, labels.csv,
// meta.yml; rendered takes add left/, right/, masks/, frames.csv and calibration.yml).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dataset/types.h"
#include "sim/noise.h"
#include "sim/person.h"
#include "sim/script.h"
#include "sim/world.h"

namespace pointing::sim {

struct SimulatorOptions {
  int subjects = 12;       ///< paper: twelve people
  std::uint64_t seed = 1;  ///< fixes people and gestures
  /// Tracker noise drawn from this seed instead of `seed`: the same people and gestures seen
  /// through another realisation of the noise (nullopt = derived from `seed`).
  std::optional<std::uint64_t> noise_seed;
  double fps = 10.0;                   ///< sampling rate, frames/s (paper: ~10 frames/s)
  std::string resolution = "320x240";  ///< camera: 320x240 (f = 400 px) or 640x480 (f = 800 px)
  bool markers = true;         ///< stage-1 marker sessions (paper: 2,004 gestures for 12 people)
  int cascade_takes = 2;       ///< stage-2 takes per subject
  int gestures_per_take = 10;  ///< gestures per stage-2 take (12 x 2 x 10 = the paper's 240)
  std::string take_prefix = "cascade_";  ///< stage-2 take folders: <prefix>01, <prefix>02, ...
  /// Runtime-fault takes (issue 9): every stage-2 take becomes a MakeFaultTake of this scenario.
  Scenario scenario = Scenario::kNone;
  bool joints = false;  ///< tracks.csv also gets noisy shoulders and elbows (skeleton tracker)
  bool noise = true;    ///< false: tracks.csv is the truth
  bool render = false;  ///< write images, masks, frames.csv, calibration.yml
  std::string image_format = "png";  ///< "png" or "jpg" for rendered images
  int jpeg_quality = 92;
  SubjectOptions subject;
  MotionOptions motion;
  TrackingNoiseOptions tracking;

  /// False with a reason when an option is out of range.
  bool IsValid(std::string* why) const;
};

struct SimulationSummary {
  int subjects = 0;
  int takes = 0;
  std::int64_t frames = 0;
  std::int64_t rendered_frames = 0;
  std::int64_t gestures = 0;
  std::int64_t stage1_gestures = 0;  ///< marker sessions
  std::int64_t stage2_gestures = 0;  ///< cascade takes
  std::map<std::string, std::int64_t> frames_per_phase;
  std::map<std::string, std::int64_t> gestures_per_scale;
  std::map<std::string, std::int64_t> gestures_per_task;
  double seconds = 0;  ///< wall time
  /// One JSON object (what pointing-sim prints on stdout).
  std::string ToJson() const;
  std::string BriefReport() const;
};

/// One simulated take in memory.
struct SimulatedTake {
  TakeScript script;
  dataset::Take take;                                  ///< tracks = tracker output; labels; meta
  std::vector<dataset::TrackRow> truth;                ///< tracks_gt.csv (all columns)
  std::vector<BodyPose> poses;                         ///< per frame, for the renderer
  std::vector<std::vector<BodyPose>> bystander_poses;  ///< [bystander][frame]
};

class Simulator {
 public:
  /// @throws std::invalid_argument if the options are invalid.
  explicit Simulator(SimulatorOptions options);

  const World& world() const { return world_; }
  const std::vector<Subject>& subjects() const { return subjects_; }
  const StereoCameraModel& camera() const { return camera_; }
  /// The scripts of every take, in writing order (deterministic in the seed).
  std::vector<TakeScript> Scripts() const;
  /// Samples one script at the frame rate and applies the tracker noise.
  SimulatedTake Simulate(const TakeScript& script) const;
  /// Writes the whole dataset to `root` (created if needed).
  /// @throws pointing::FileError if it cannot be written.
  SimulationSummary Write(const std::filesystem::path& root) const;
  /// Writes one simulated take into root/<subject>/<take>/ (rendered if options say so), with
  /// faults.csv (kind,start_s,end_s) when the script has fault episodes.
  void WriteTake(const std::filesystem::path& root, const SimulatedTake& take) const;

 private:
  /// Images, masks, frames.csv and calibration.yml of a take (sim/renderer.h).
  void RenderTake(const std::filesystem::path& dir, const SimulatedTake& simulated,
                  dataset::Take* take) const;
  /// Parts inside a full blank region (kDepthMissing) are not observed in tracks.csv.
  void HideBlanked(const TakeScript& script, double time_s, dataset::TrackRow* row) const;

  SimulatorOptions options_;
  World world_;
  StereoCameraModel camera_;
  std::vector<Subject> subjects_;
};

}  // namespace pointing::sim
