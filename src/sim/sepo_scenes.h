// SEPO's experiment set-ups (seed 000, section III.A) as simulator scenes with labelled takes:
//   wall   a poster of 14 x 10 squares of 10 cm on a side wall, the person 80 cm in front of it
//   table  a table top 67 cm high with 5 x 6 squares of 10 cm, the person 0.5 m from its side
//   floor  a plateau of 3 x 3 squares of 50 cm, the person at three places around it
//   moved  the table scene; the selected object is carried away after the selection
// plus big, medium and small household objects in each. Every gesture is SEPO's protocol: point
// (Move_To, Point_To), and while pointing raise the other hand above the shoulder and lower it
// again (the confirmation of Fig. 3). Grid targets are square centres (wall, table) or grid
// intersections (floor); object targets are the objects' box centres.
//
// Frame: the recording format's camera frame (left rectified camera; x right, y down, z
// forward; metres), camera level and 1.3 m above the floor as in the default world.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sim/renderer.h"
#include "sim/script.h"
#include "sim/simulator.h"
#include "sim/world.h"

namespace pointing::sim {

enum class SepoScenario { kWall, kTable, kFloor, kMoved };
std::string_view ToString(SepoScenario scenario);
/// "wall", "table", "floor", "moved"; nullopt otherwise.
std::optional<SepoScenario> ParseSepoScenario(std::string_view name);

/// "all" (wall, table, floor, moved) or a comma-separated list of scenario names.
/// @throws std::invalid_argument naming an unknown name.
std::vector<SepoScenario> ParseSepoScenarios(std::string_view list);

struct SepoSceneOptions {
  int subjects = 9;        ///< SEPO: nine subjects
  std::uint64_t seed = 1;  ///< fixes the people, targets and gestures
  double fps = 10.0;       ///< sampling rate, frames/s
  std::string resolution = "320x240";
  bool render = false;  ///< write images (the moved take is always rendered)
  std::string image_format = "png";
  bool noise = true;  ///< tracks.csv gets the tracker noise (tracks_gt.csv is the truth)
  /// Grid targets per subject and the times each is pointed at. SEPO: table 4 x 2, floor 3 x 4
  /// (one per standing place), wall 3 x 2.
  int table_targets = 4, table_repetitions = 2;
  int floor_repetitions = 4;
  int wall_targets = 3, wall_repetitions = 2;
  int object_repetitions = 1;  ///< each object pointed at this often (per place on the floor)
  /// Confirmation (Fig. 3): the other hand rises this long after Point_To begins, seconds ...
  double min_raise_delay_s = 0.2, max_raise_delay_s = 0.5;
  /// ... takes this long to go up and to come down (minimum jerk), seconds ...
  double min_raise_move_s = 0.5, max_raise_move_s = 0.8;
  /// ... and stays up this long, seconds.
  double min_raised_s = 0.4, max_raised_s = 0.8;
  /// The moved take: after the confirmation the object is carried this fast, m/s, this far
  /// (along +x, out of the view), metres.
  double object_speed_mps = 0.25;
  double object_travel_m = 1.8;
  MotionOptions motion;
  TrackingNoiseOptions tracking;

  bool IsValid(std::string* why = nullptr) const;
};

/// The scenario's world: room, floor, the grid's carrier (poster, table, plateau) and objects.
/// Object ids start with their size class: big_, medium_, small_; the grid's targets are not
/// objects (their points are in the labels). The poster's wall is the object `wall`.
World MakeSepoWorld(SepoScenario scenario);

/// Size class of an object id (the prefix before the first '_': "big", "medium", "small"),
/// empty for other ids.
std::string SepoSizeClass(std::string_view object_id);

/// Where the moved object is at time t (the moved take only; nullopt for other takes).
struct SepoMotion {
  std::string object_id;
  Eigen::Vector3d start_camera = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  double start_s = 0.0;  ///< the object starts moving here
  double end_s = 0.0;    ///< and stops here
  Eigen::Vector3d PositionAt(double time_s) const;
};

/// One SEPO take: its script (person, gestures; script.scene is the scenario's scene) and, for
/// the moved take, the object's motion.
struct SepoTake {
  SepoScenario scenario = SepoScenario::kWall;
  TakeScript script;
  std::optional<SepoMotion> motion;
};

/// The takes of one scenario for one subject (the floor: one take per standing place).
std::vector<SepoTake> MakeSepoTakes(SepoScenario scenario, const Subject& subject,
                                    const SepoSceneOptions& options = {});

/// The truth of the moved object in one rendered frame.
struct SepoObjectTruth {
  Eigen::Vector3d center_camera = Eigen::Vector3d::Zero();  ///< box centre
  /// Centre of the object's visible surface: mean 3D point of its left-image pixels (true
  /// depth); nullopt when no pixel of it is visible.
  std::optional<Eigen::Vector3d> visible_center_camera;
  int visible_pixels = 0;
};

/// SEPO II.C assumes a uniformly coloured object: for the moved take, the first render seed
/// derived from `base_seed` whose paint of the moved object is saturated (mean HSV saturation
/// >= 90 of 255) and rare in the rest of the view (< 2 % of the other pixels coloured within 12
/// hue steps, as the object is carried across the view);
/// base_seed for other takes or when none of 64 qualifies.
std::uint64_t ChooseSepoRenderSeed(const SepoTake& take, const SimulatedTake& simulated,
                                   const StereoCameraModel& camera, const RenderOptions& options,
                                   std::uint64_t base_seed);

/// Renders every frame of a simulated SEPO take (the moved object moved frame by frame) and
/// calls `frame(k, rendered, truth)` in order. `render_seed` fixes illumination and textures.
void RenderSepoTake(
    const SepoTake& take, const SimulatedTake& simulated, const StereoCameraModel& camera,
    const RenderOptions& options, std::uint64_t render_seed,
    const std::function<void(std::size_t, const RenderedFrame&, const SepoObjectTruth&)>& frame);

/// Writes SEPO takes of the scenarios into `root` (created if needed) in the recording format:
/// <subject>/sepo_<scenario>[_<place>]/ with the take's own scene.yml, tracks.csv (with
/// shoulder and elbow columns, as SEPO's skeleton tracker gives), tracks_gt.csv, labels.csv,
/// meta.yml (extra keys session: sepo, sepo_scenario) and, when rendered, images, masks,
/// frames.csv and calibration.yml; the moved take also sepo_object.csv (per frame: the object's
/// centre and visible-surface centre). root/scene.yml is the first scenario's scene.
/// @throws std::invalid_argument for invalid options, pointing::FileError if it cannot write.
SimulationSummary WriteSepoDataset(const std::filesystem::path& root,
                                   const std::vector<SepoScenario>& scenarios,
                                   const SepoSceneOptions& options = {});

}  // namespace pointing::sim
